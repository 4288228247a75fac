#version 450
// Sum of each workgroup's 256 inputs through shared memory and barriers.
layout(local_size_x = 256) in;
layout(set = 0, binding = 0) readonly buffer In { uint v[]; };
layout(set = 0, binding = 1) buffer Out { uint sums[]; };
shared uint partial[256];
void main() {
  uint l = gl_LocalInvocationIndex;
  partial[l] = v[gl_GlobalInvocationID.x];
  barrier();
  for (uint s = 128; s > 0; s >>= 1) {
    if (l < s) partial[l] += partial[l + s];
    barrier();
  }
  if (l == 0) sums[gl_WorkGroupID.x] = partial[0];
}
