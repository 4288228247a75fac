#version 450
// Misuse that must neither hang nor crash: mode 1 reaches a barrier in
// non-uniform control flow (only some SIMD groups get there); mode 2 loops
// around a barrier forever (the instruction budget stops it).
layout(local_size_x = 40) in;
layout(push_constant) uniform P { uint mode; } p;
layout(std430, set = 0, binding = 0) buffer O { uint o[]; };
shared uint tmp[40];
void main() {
  uint lid = gl_LocalInvocationIndex;
  tmp[lid] = lid;
  if (p.mode == 1u && lid < 20u) barrier();
  if (p.mode == 2u)
    for (uint i = 0u; o[40] != 12345u; ++i) barrier();
  o[lid] = lid + 1u;
}
