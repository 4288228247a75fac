#version 450
// PhysicalStorageBuffer pointers (tests/compiler/physical_test.cpp): a table of
// node pointers in binding 0, each node a struct holding a pointer to the next
// and a u64vec2; results through a pointer from the push constants; bogus
// addresses read 0 and drop their writes.
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8) in;
layout(buffer_reference) buffer Node;
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Node {
  u64vec2 pair;
  Node next;
  uint value;
};
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Words { uint w[]; };
layout(std430, set = 0, binding = 0) readonly buffer Table { Node heads[]; };
layout(push_constant) uniform P { Words results; uint64_t bogus; } pc;

void main() {
  uint i = gl_GlobalInvocationID.x;
  Node n = heads[i];
  uint sum = 0u, steps = 0u;
  uint64_t mix = 0ul;
  while (uint64_t(n) != 0ul && steps < 64u) {
    sum += n.value;
    mix = mix * 3ul + (n.pair.x ^ n.pair.y);
    steps++;
    n = n.next;
  }
  Words bad = Words(pc.bogus + uint64_t(i) * 4096ul);
  bad.w[i] = 99u;
  atomicAdd(bad.w[0], 1u);
  uint base = i * 5u;
  pc.results.w[base + 0u] = sum;
  pc.results.w[base + 1u] = steps;
  pc.results.w[base + 2u] = uint(mix);
  pc.results.w[base + 3u] = uint(mix >> 32);
  pc.results.w[base + 4u] = bad.w[i] + atomicAdd(bad.w[1], 5u);
}
