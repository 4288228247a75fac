#version 450
// The JIT's inline sampler with texel offsets, borders and the depth compare:
// a shadow sampler with and without an offset, a colour view with an offset.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) buffer Out { vec4 v[]; } o;
layout(set = 0, binding = 1) readonly buffer In { vec4 c[]; } req;  // s, t, dref, -
layout(set = 0, binding = 2) uniform sampler2DShadow shadow;
layout(set = 0, binding = 3) uniform sampler2D tex;
void main() {
  uint i = gl_GlobalInvocationID.x;
  uint n = gl_NumWorkGroups.x * 64u;
  vec4 c = req.c[i];
  o.v[i] = vec4(textureLodOffset(shadow, c.xyz, 0.0, ivec2(-1, 2)), textureLod(shadow, c.xyz, 0.0), 0.0, 0.0);
  o.v[n + i] = textureLodOffset(tex, c.xy, 0.0, ivec2(3, -2));
}
