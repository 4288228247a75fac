#version 450
// saxpy.comp with x passed through shared memory across SIMD groups: each
// invocation stores the element of its mirror invocation, and after a barrier
// reads its own element from the slot the mirror wrote.
layout(local_size_x = 64) in;
layout(push_constant) uniform Params { float a; uint n; } p;
layout(set = 0, binding = 0) readonly buffer X { float x[]; };
layout(set = 0, binding = 1) buffer Y { float y[]; };
shared float s[64];
void main() {
  uint lid = gl_LocalInvocationIndex;
  uint i = gl_GlobalInvocationID.x;
  uint src = gl_WorkGroupID.x * 64u + 63u - lid;
  s[63u - lid] = src < p.n ? x[src] : 0.0;
  barrier();
  if (i < p.n) y[i] = p.a * s[lid] + y[i];
}
