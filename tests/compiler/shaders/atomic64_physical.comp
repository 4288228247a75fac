#version 450
// 64-bit atomics through PhysicalStorageBuffer pointers
// (tests/compiler/atomic64_test.cpp): an add, a signed max and a
// compare-exchange at a pointer from the push constants, and one at a bogus
// address, which reads 0 and writes nothing.
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require
layout(local_size_x = 8) in;
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Cells { uint64_t sum; int64_t smax; uint64_t cas; };
layout(std430, set = 0, binding = 0) writeonly buffer Old { uint64_t v[]; } old;  // 2 per invocation
layout(push_constant) uniform P { Cells cells; Cells bogus; } pc;

void main() {
  uint g = gl_GlobalInvocationID.x;
  old.v[2u * g] = atomicAdd(pc.cells.sum, 0x100000003ul * uint64_t(g + 1u));
  atomicMax(pc.cells.smax, int64_t(g) * 0x100000000l - 0x700000000l);
  atomicCompSwap(pc.cells.cas, uint64_t(g) * 0x100000000ul, uint64_t(g + 1u) * 0x100000000ul);
  old.v[2u * g + 1u] = atomicAdd(pc.bogus.sum, 1ul);
}
