#version 450
// Reads every texel of both levels of a BC1 and a BC4 image, then a gather and
// a linear sample between four texels of level 0.
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) uniform sampler2D bc1;
layout(set = 0, binding = 1) uniform sampler2D bc4;
layout(set = 0, binding = 2) buffer Out { vec4 v[]; } o;
void main() {
  uint n = 0u;
  for (int level = 0; level < 2; ++level) {
    ivec2 size = textureSize(bc1, level);
    for (int y = 0; y < size.y; ++y)
      for (int x = 0; x < size.x; ++x) {
        o.v[n] = texelFetch(bc1, ivec2(x, y), level);
        o.v[n + 1u] = texelFetch(bc4, ivec2(x, y), level);
        n += 2u;
      }
  }
  o.v[n] = textureGather(bc4, vec2(0.5, 0.5), 0);
  o.v[n + 1u] = textureLod(bc1, vec2(0.5, 0.5), 0.0);
}
