#version 450
// Float arithmetic, comparisons, conversions and rounding: 20 results per invocation.
layout(local_size_x = 32) in;
layout(std430, set = 0, binding = 0) readonly buffer A { float a[]; };
layout(std430, set = 0, binding = 1) readonly buffer B { float b[]; };
layout(std430, set = 0, binding = 2) writeonly buffer O { float o[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  float x = a[i], y = b[i];
  uint base = i * 20u;
  o[base + 0] = x + y;
  o[base + 1] = x - y;
  o[base + 2] = x * y;
  o[base + 3] = x / y;
  o[base + 4] = -x;
  o[base + 5] = intBitsToFloat(int(x < y) | (int(x <= y) << 1) | (int(x > y) << 2) | (int(x >= y) << 3) | (int(x == y) << 4) | (int(x != y) << 5));
  o[base + 6] = intBitsToFloat(int(x));
  o[base + 7] = float(int(y));
  o[base + 8] = uintBitsToFloat(uint(max(x, 0.0)));
  o[base + 9] = float(i * 1000003u);
  o[base + 10] = intBitsToFloat(floatBitsToInt(x));
  o[base + 11] = floor(x);
  o[base + 12] = ceil(x);
  o[base + 13] = trunc(x);
  o[base + 14] = roundEven(x);
  o[base + 15] = fract(x);
  o[base + 16] = abs(x);
  o[base + 17] = min(x, y);
  o[base + 18] = sign(x);
  o[base + 19] = mix(x, y, 0.25);
}
