#version 450
// GLSL.std.450 through the whole pipeline: 24 results per invocation.
layout(local_size_x = 32) in;
layout(std430, set = 0, binding = 0) readonly buffer A { float a[]; };
layout(std430, set = 0, binding = 1) writeonly buffer O { float o[]; };
layout(std430, set = 0, binding = 2) writeonly buffer P { uint p[]; };
void main() {
  uint i = gl_GlobalInvocationID.x;
  float x = a[i];
  float ax = abs(x);
  uint b = i * 24u;
  o[b + 0] = sin(x);
  o[b + 1] = cos(x);
  o[b + 2] = exp(x);
  o[b + 3] = exp2(x);
  o[b + 4] = log(ax + 0.5);
  o[b + 5] = log2(ax + 0.5);
  o[b + 6] = sqrt(ax);
  o[b + 7] = inversesqrt(ax + 1.0);
  o[b + 8] = pow(ax + 0.5, 1.5);
  o[b + 9] = atan(x, 1.5);
  o[b + 10] = atan(x);
  o[b + 11] = asin(x / 4.0);
  o[b + 12] = acos(x / 4.0);
  o[b + 13] = tanh(x);
  o[b + 14] = clamp(x, -1.0, 2.0);
  o[b + 15] = smoothstep(-1.0, 3.0, x);
  o[b + 16] = step(0.5, x);
  o[b + 17] = fma(x, 2.0, 1.0);
  o[b + 18] = mod(x, 1.5);
  o[b + 19] = radians(x);
  o[b + 20] = round(x);
  float f; int e;
  f = frexp(x, e);
  o[b + 21] = f + float(e) * 100.0;
  float w;
  o[b + 22] = modf(x, w) + w * 10.0;
  o[b + 23] = ldexp(x, 3);
  // integer/bit built-ins
  uint u = floatBitsToUint(x);
  uint c, lo, hi;
  uint s = uaddCarry(u, 0x80000000u, c);
  umulExtended(u, 0x10001u, hi, lo);
  p[i * 12u + 0] = bitCount(u);
  p[i * 12u + 1] = uint(findLSB(u));
  p[i * 12u + 2] = uint(findMSB(u));
  p[i * 12u + 3] = bitfieldReverse(u);
  p[i * 12u + 4] = bitfieldExtract(u, 3, 9);
  p[i * 12u + 5] = uint(bitfieldExtract(int(u), 20, 8));
  p[i * 12u + 6] = bitfieldInsert(u, 0x5u, 4, 3);
  p[i * 12u + 7] = s ^ c;
  p[i * 12u + 8] = hi ^ lo;
  p[i * 12u + 9] = packHalf2x16(vec2(x, -x * 0.5));
  p[i * 12u + 10] = packUnorm4x8(vec4(x * 0.1, 0.5, 0.25, 1.0));
  p[i * 12u + 11] = floatBitsToUint(unpackHalf2x16(u).y);
}
