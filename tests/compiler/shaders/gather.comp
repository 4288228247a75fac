#version 450
// textureGather in all its forms (components, offsets, textureGatherOffsets,
// arrays, cubes, depth compare); lane i reads its coordinates from c[i] (s, t,
// layer, dref) and its cube direction from d[i] (x, y, z, cube).
layout(local_size_x = 16) in;
layout(set = 0, binding = 0) buffer Out { vec4 v[]; } o;
layout(set = 0, binding = 1) buffer In { vec4 c[16]; vec4 d[16]; } inp;
layout(set = 0, binding = 2) uniform sampler2D tex;
layout(set = 0, binding = 3) uniform sampler2DArray arr;
layout(set = 0, binding = 4) uniform samplerCube cube;
layout(set = 0, binding = 5) uniform samplerCubeArray cubes;
layout(set = 0, binding = 6) uniform sampler2DShadow shadow;
layout(set = 0, binding = 7) uniform isampler2D itex;
void main() {
  uint i = gl_LocalInvocationID.x;
  vec4 c = inp.c[i], d = inp.d[i];
  o.v[i] = textureGather(tex, c.xy, 0);
  o.v[16u + i] = textureGather(tex, c.xy, 1);
  o.v[32u + i] = textureGather(tex, c.xy, 2);
  o.v[48u + i] = textureGather(tex, c.xy, 3);
  o.v[64u + i] = textureGatherOffset(tex, c.xy, ivec2(-1, 2), 0);
  o.v[80u + i] = textureGatherOffset(tex, c.xy, ivec2(int(i % 3u) - 1, -32 + int(i % 2u) * 63), 1);
  o.v[96u + i] = textureGatherOffsets(tex, c.xy, ivec2[4](ivec2(0, 0), ivec2(1, -1), ivec2(-2, 3), ivec2(31, -32)), 3);
  o.v[112u + i] = textureGather(arr, c.xyz, 2);
  o.v[128u + i] = textureGather(cube, d.xyz, 0);
  o.v[144u + i] = textureGather(cubes, d, 1);
  o.v[160u + i] = textureGather(shadow, c.xy, c.w);
  o.v[176u + i] = textureGatherOffset(shadow, c.xy, c.w, ivec2(1, 0));
  o.v[192u + i] = vec4(textureGather(itex, c.xy, 2));
}
