#version 450
// Integer arithmetic, bit operations and comparisons: 24 results per invocation.
layout(local_size_x = 32) in;
layout(std430, set = 0, binding = 0) readonly buffer A { int a[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { int b[]; };
layout(std430, set = 0, binding = 2) writeonly buffer O { int o[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  int x = a[i], y = b[i];
  uint ux = uint(x), uy = uint(y);
  uint base = i * 24u;
  o[base + 0] = x + y;
  o[base + 1] = x - y;
  o[base + 2] = x * y;
  o[base + 3] = y != 0 ? x / y : 0;
  o[base + 4] = int(uy != 0u ? ux / uy : 0u);
  o[base + 5] = y != 0 ? x % y : 0;         // glslang emits OpSMod: sign of y
  o[base + 6] = int(uy != 0u ? ux % uy : 0u);
  o[base + 7] = -x;
  o[base + 8] = ~x;
  o[base + 9] = x & y;
  o[base + 10] = x | y;
  o[base + 11] = x ^ y;
  o[base + 12] = x << (y & 31);
  o[base + 13] = x >> (y & 31);            // arithmetic
  o[base + 14] = int(ux >> (uy & 31u));    // logical
  o[base + 15] = int(x < y) | (int(x <= y) << 1) | (int(x > y) << 2) | (int(x >= y) << 3) | (int(x == y) << 4) | (int(x != y) << 5);
  o[base + 16] = int(ux < uy) | (int(ux <= uy) << 1) | (int(ux > uy) << 2) | (int(ux >= uy) << 3);
  o[base + 17] = min(x, y);
  o[base + 18] = max(x, y);
  o[base + 19] = int(min(ux, uy));
  o[base + 20] = int(max(ux, uy));
  o[base + 21] = clamp(x, -100, 100);
  o[base + 22] = abs(x) + sign(y);
  o[base + 23] = (x > 0 && y > 0) || !(x != y) ? 1 : 0;
}
