#version 450
// Tree reduction in shared memory with barrier(): needs every invocation of
// the workgroup (up to 1024, far more than one SIMD group) to meet at each barrier.
layout(local_size_x_id = 0) in;
layout(constant_id = 1) const uint kScale = 1u;
layout(std430, set = 0, binding = 0) readonly buffer A { uint a[]; };
layout(std430, set = 0, binding = 1) writeonly buffer S { uint sums[]; };
layout(std430, set = 0, binding = 2) writeonly buffer R { uint reversed[]; };
shared uint tmp[1024];
void main() {
  uint lid = gl_LocalInvocationIndex;
  uint n = gl_WorkGroupSize.x;
  uint gid = gl_GlobalInvocationID.x;
  tmp[lid] = a[gid] * kScale;
  barrier();
  // reversal through shared memory: reads another SIMD group's write
  uint mirrored = tmp[n - 1u - lid];
  barrier();
  for (uint stride = n / 2u; stride > 0u; stride /= 2u) {
    if (lid < stride) tmp[lid] += tmp[lid + stride];
    barrier();
  }
  if (lid == 0u) sums[gl_WorkGroupID.x] = tmp[0];
  reversed[gid] = mirrored;
}
