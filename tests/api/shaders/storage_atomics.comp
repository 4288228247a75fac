#version 450
// Image atomics from 256 invocations in 4 workgroups (several threads) on the
// same texels: r32ui texel k gets operation k, r32i texels signed min / max.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0, r32ui) uniform uimage2D u;  // 8x1
layout(set = 0, binding = 1, r32i) uniform iimage2D s;   // 2x1
layout(set = 0, binding = 2) buffer Out { uint exchanged[256]; uint swapped[256]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  imageAtomicAdd(u, ivec2(0, 0), i);
  imageAtomicMin(u, ivec2(1, 0), (i * 37u) % 256u + 10u);
  imageAtomicMax(u, ivec2(2, 0), (i * 101u) % 256u);
  imageAtomicAnd(u, ivec2(3, 0), ~(1u << (i % 32u)) | (i < 128u ? 0xffffffffu : 0u));
  imageAtomicOr(u, ivec2(4, 0), 1u << (i % 29u));
  imageAtomicXor(u, ivec2(5, 0), i * 2654435761u);
  exchanged[i] = imageAtomicExchange(u, ivec2(6, 0), i + 1000u);
  swapped[i] = imageAtomicCompSwap(u, ivec2(7, 0), 77u, i + 5000u);
  imageAtomicMin(s, ivec2(0, 0), int(i) - 100);  // both signs: signed, not unsigned, order
  imageAtomicMax(s, ivec2(1, 0), int(i * 7u % 256u) - 100);
}
