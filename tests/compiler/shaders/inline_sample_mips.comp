#version 450
// The JIT's inline sampler on mipmapped views: textureLod at each
// invocation's LOD and textureGrad with its derivatives.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) buffer Out { vec4 v[]; } o;
layout(set = 0, binding = 1) readonly buffer In { vec4 c[]; } req;  // s, t, lod, -
layout(set = 0, binding = 2) readonly buffer Grad { vec4 g[]; } grad;  // dP/dx, dP/dy
layout(set = 0, binding = 3) uniform sampler2D tex;
void main() {
  uint i = gl_GlobalInvocationID.x;
  uint n = gl_NumWorkGroups.x * 64u;
  vec4 c = req.c[i];
  o.v[i] = textureLod(tex, c.xy, c.z);
  if (i % 3u != 1u) o.v[n + i] = textureGrad(tex, c.xy, grad.g[i].xy, grad.g[i].zw);
}
