#version 450
// Buffer and shared-memory atomics: a 64-bin histogram.
layout(local_size_x = 128) in;
layout(set = 0, binding = 0) readonly buffer In { uint v[]; };
layout(set = 0, binding = 1) buffer Out { uint bins[64]; };
shared uint local_bins[64];
void main() {
  uint l = gl_LocalInvocationIndex;
  if (l < 64u) local_bins[l] = 0u;
  barrier();
  atomicAdd(local_bins[v[gl_GlobalInvocationID.x] & 63u], 1u);
  barrier();
  if (l < 64u) atomicAdd(bins[l], local_bins[l]);
}
