#version 450
// Per-workgroup sums of 256 floats through shared memory.
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) readonly buffer In { float v[]; };
layout(set = 0, binding = 1) buffer Out { float sums[]; };
shared float partial[256];
void main() {
  uint l = gl_LocalInvocationIndex;
  partial[l] = v[gl_GlobalInvocationID.x];
  barrier();
  for (uint s = 128u; s > 0u; s >>= 1) {
    if (l < s) partial[l] += partial[l + s];
    barrier();
  }
  if (l == 0u) sums[gl_WorkGroupID.x] = partial[0];
}
