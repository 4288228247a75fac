#version 450
// The JIT's inline sampler against raster's sampler: textureLod of a combined
// image sampler at each invocation's coordinates, and in odd invocations only
// (a partial execution mask) of the same image through a separate sampler.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) buffer Out { vec4 v[]; } o;
layout(set = 0, binding = 1) readonly buffer In { vec2 c[]; } coords;
layout(set = 0, binding = 2) uniform sampler2D tex;
layout(set = 0, binding = 3) uniform texture2D timg;
layout(set = 0, binding = 4) uniform sampler smp;
void main() {
  uint i = gl_GlobalInvocationID.x;
  uint n = gl_NumWorkGroups.x * 64u;
  o.v[i] = textureLod(tex, coords.c[i], 0.0);
  if ((i & 1u) == 1u) o.v[n + i] = textureLod(sampler2D(timg, smp), coords.c[i].yx, 2.5);
}
