#version 450
// Buffer atomics contended across workgroups (no barrier, so every backend
// runs it, the JIT included): 8 counters, each hit by every 8th invocation.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) buffer Counters { uint c[8]; uint maxv; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  atomicAdd(c[i & 7u], 1u);
  atomicMax(maxv, i);
}
