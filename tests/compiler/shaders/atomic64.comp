#version 450
// 64-bit integer atomics (shaderBufferInt64Atomics, shaderSharedInt64Atomics)
// under contention: tests/compiler/atomic64_test.cpp dispatches this from
// several threads at once on the same buffers and checks the final values and
// the old values each invocation got back.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
#extension GL_KHR_memory_scope_semantics : require
layout(local_size_x = 32) in;
layout(std430, set = 0, binding = 0) buffer Acc {
  uint64_t sum;
  int64_t smin;
  int64_t smax;
  uint64_t umin;
  uint64_t umax;
  uint64_t and_bits;
  uint64_t or_bits;
  uint64_t xor_bits;
  uint64_t counter;
  uint64_t xchg;
  uint64_t stored;
} acc;
layout(std430, set = 0, binding = 1) writeonly buffer Old { uint64_t v[]; } old;  // 4 per invocation
layout(push_constant) uniform P { uint thread; uint per_thread; } pc;
shared uint64_t ssum;

void main() {
  uint g = pc.thread * pc.per_thread + gl_GlobalInvocationID.x;  // unique over the threads
  uint o = g * 4u;
  uint64_t v = 0xf0000001ul + uint64_t(g) * 0x10001ul;  // the sum crosses 2^32 at the second add
  old.v[o] = atomicAdd(acc.sum, v);
  atomicMin(acc.smin, (int64_t(g) - 2000l) * 0x100000000l + 5l);  // only the high words differ
  atomicMax(acc.smax, (int64_t(g) - 2000l) * 0x100000000l + 5l);
  uint64_t u = (uint64_t(g * 2654435761u) << 32) | 0xfffffffful;
  atomicMin(acc.umin, u);
  atomicMax(acc.umax, u);
  atomicAnd(acc.and_bits, ~(1ul << (g % 61u)));
  atomicOr(acc.or_bits, 1ul << ((g * 7u) % 64u));
  atomicXor(acc.xor_bits, (uint64_t(g) << 32) | uint64_t(g * 3u));
  // A compare-exchange loop adding 2^32 + 1.
  uint64_t cur = atomicLoad(acc.counter, gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
  while (true) {
    uint64_t seen = atomicCompSwap(acc.counter, cur, cur + 0x100000001ul);
    if (seen == cur) break;
    cur = seen;
  }
  old.v[o + 1] = atomicExchange(acc.xchg, uint64_t(g) + 0x500000000ul);
  atomicStore(acc.stored, 0x123456789abcdef0ul, gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
  old.v[o + 3] = atomicLoad(acc.stored, gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelaxed);
  // Workgroup memory: its start value is not known without a barrier, so the
  // test checks that the old values form one chain of additions.
  old.v[o + 2] = atomicAdd(ssum, v);
}
