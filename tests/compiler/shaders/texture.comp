#version 450
#extension GL_EXT_nonuniform_qualifier : require
// Image instructions in a compute shader: texelFetch, textureLod (incl. an
// offset), textureSize, textureQueryLevels, and a separate texture + sampler.
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) buffer Out { vec4 v[]; } o;
layout(set = 0, binding = 1) uniform sampler2D tex;
layout(set = 0, binding = 2) uniform texture2D timg;
layout(set = 0, binding = 3) uniform sampler smp;
layout(set = 0, binding = 4) uniform sampler2D texs[3];
void main() {
  uint i = gl_LocalInvocationID.x;
  ivec2 p = ivec2(i % 4u, i / 4u);
  o.v[i] = texelFetch(tex, p, 0);
  o.v[16u + i] = textureLod(tex, (vec2(p) + 0.5) / 4.0, 0.0);
  o.v[32u + i] = textureLod(tex, vec2(0.25, 0.75), 1.0);
  o.v[48u + i] = vec4(textureSize(tex, 0), textureSize(tex, 1));
  o.v[64u + i] = vec4(float(textureQueryLevels(tex)), 0.0, 0.0, 0.0);
  o.v[80u + i] = textureLodOffset(sampler2D(timg, smp), vec2(0.125, 0.125), 0.0, ivec2(1, 2));
  // Non-uniform descriptor index: one callback per distinct descriptor.
  o.v[96u + i] = textureLod(texs[nonuniformEXT(i % 3u)], vec2(0.125, 0.125), float(i % 3u));
}
