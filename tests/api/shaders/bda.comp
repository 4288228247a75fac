#version 450
// bufferDeviceAddress: PhysicalStorageBuffer pointers from push constants, a
// uniform buffer, a uvec2 and integer arithmetic; a linked list whose nodes
// hold pointers; writes and atomics through a pointer; bogus addresses (reads
// give 0, writes are dropped). Expected values: tests/api/buffer_device_address_test.cpp.
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_buffer_reference_uvec2 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 16) in;
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Data {
  uint count;
  uint pad;
  uint values[];
};
layout(buffer_reference) buffer Node;
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Node {
  Node next;
  uint value;
};
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Word { uint v; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Out { uint r[]; };
layout(push_constant) uniform P {
  Data data;
  Out outp;
  Node head;
  uint64_t bogus[3];
  uvec2 data2;
} pc;
layout(set = 0, binding = 0) uniform U { Data data; Node head; } ubo;

void main() {
  uint i = gl_GlobalInvocationID.x;
  Out o = pc.outp;
  o.r[i] = pc.data.values[i] * 3u + ubo.data.values[i + 1u];
  // The list from the push constant, and from the UBO starting at node i % 4.
  Node n = pc.head;
  uint sum = 0u, len = 0u;
  while (uint64_t(n) != 0ul) {
    sum += n.value * (len + 1u);
    len++;
    n = n.next;
  }
  o.r[16u + i] = sum + len * 1000u;
  Node m = ubo.head;
  for (uint k = 0u; k < i % 4u; ++k) m = m.next;
  o.r[32u + i] = m.value;
  Data d2 = Data(pc.data2);
  o.r[48u + i] = d2.values[15u - i] + d2.count;
  Data bad = Data(pc.bogus[i % 3u]);
  bad.values[i] = 7u;
  bad.count = 9u;
  o.r[64u + i] = bad.values[i] + bad.count + 1u;
  atomicAdd(o.r[80], i + 1u);
  uint64_t addr = uint64_t(pc.data) + 8ul + uint64_t(i) * 4ul;
  o.r[81u + i] = Word(addr).v;
  uvec2 back = uvec2(pc.data);
  o.r[97u + i] = (back.x == uint(uint64_t(pc.data)) && back.y == uint(uint64_t(pc.data) >> 32)) ? 1u : 0u;
}
