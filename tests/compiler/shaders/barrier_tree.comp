#version 450
// Barriers in a loop and in a uniform if, for any workgroup size (up to 1024,
// not a multiple of the SIMD width): a tree sum in shared memory and a
// reversal that reads other SIMD groups' writes.
layout(local_size_x_id = 0) in;
layout(push_constant) uniform P { uint reverse; } p;
layout(std430, set = 0, binding = 0) readonly buffer A { uint a[]; };
layout(std430, set = 0, binding = 1) writeonly buffer S { uint sums[]; };
layout(std430, set = 0, binding = 2) writeonly buffer R { uint reversed[]; };
shared uint tmp[1024];
shared uint mirror[1024];
void main() {
  uint lid = gl_LocalInvocationIndex;
  uint n = gl_WorkGroupSize.x;
  uint gid = gl_GlobalInvocationID.x;
  uint x = a[gid];
  tmp[lid] = x;
  uint out_value = x;
  if (p.reverse != 0u) {  // uniform: a push constant
    mirror[lid] = x * 3u + 1u;
    barrier();
    out_value = mirror[n - 1u - lid];
  }
  barrier();
  // live words 0..live-1 fold into the first ceil(live/2)
  for (uint live = n; live > 1u; live = (live + 1u) / 2u) {
    uint half_count = (live + 1u) / 2u;
    if (lid < live - half_count) tmp[lid] += tmp[lid + half_count];
    barrier();
  }
  if (lid == 0u) sums[gl_WorkGroupID.x] = tmp[0];
  reversed[gid] = out_value;
}
