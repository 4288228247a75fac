#version 450
// texelFetch from an array of combined image samplers indexed with dynamically
// uniform values (shaderSampledImageArrayDynamicIndexing), with coordinates,
// levels and layers running out of range (robustImageAccess: zero texels).
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform usampler2DArray tex[3];
layout(set = 0, binding = 1) buffer O { uvec4 o[]; };
layout(push_constant) uniform P { uint perm[3]; } p;
void main() {
  uint i = gl_LocalInvocationID.x;
  // x, y in -1..6 over a 4x4 level 0 (2x2 level 1), level 0..2 of 2, layer 0..2 of 2.
  ivec3 c = ivec3(int(i % 8) - 1, int(i / 8) - 1, int(i % 3));
  int level = int((i / 3) % 3);
  for (uint k = 0; k < 3; ++k) o[k * 64 + i] = texelFetch(tex[p.perm[k]], c, level);
}
