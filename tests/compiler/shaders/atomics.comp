#version 450
// Atomics on a storage buffer and on shared memory.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) buffer C {
  uint counter; int smin; int smax; uint umax; uint bits_or; uint bits_and; uint xchg; uint cas; uint slots[];
};
shared uint local_count;
void main() {
  uint i = gl_GlobalInvocationID.x;
  if (gl_LocalInvocationIndex == 0u) local_count = 0u;
  barrier();
  uint old = atomicAdd(counter, i + 1u);
  atomicMin(smin, int(i) - 40);
  atomicMax(smax, int(i) * 3);
  atomicMax(umax, i ^ 0x55u);
  atomicOr(bits_or, 1u << (i & 31u));
  atomicAnd(bits_and, ~(1u << (i & 15u)));
  atomicExchange(xchg, i);
  atomicCompSwap(cas, i, i + 1u);   // only the lane whose i equals the current value succeeds
  uint mine = atomicAdd(local_count, 1u);
  barrier();
  slots[i] = (mine < local_count ? 1u : 0u) + (old == 0u ? 0u : 2u);
}
