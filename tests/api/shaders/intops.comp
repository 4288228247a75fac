#version 450
// Integer and bit operations, divergent control flow and loops.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) readonly buffer In { uint a[]; };
layout(set = 0, binding = 1) buffer Out { uvec4 r[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  uint v = a[i];
  int s = int(v);
  uint acc = 0u;
  for (uint k = 0u; k < (v & 15u); ++k) {
    if ((k & 1u) == 0u) acc += k * 3u; else acc ^= v >> k;
    if (acc > 1000u) break;
  }
  r[i * 2 + 0] = uvec4(bitCount(v), uint(findMSB(v)), bitfieldReverse(v), acc);
  r[i * 2 + 1] = uvec4(v / (i + 1u), uint((s & 0x7fffffff) % 7), (v << (i & 31u)) | (v >> 3), uint(min(s, -5) * 3));
}
