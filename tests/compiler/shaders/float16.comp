#version 450
// float16 arithmetic (shaderFloat16): 24 results per invocation as float16
// bit patterns (or float32 bits), compared in tests/compiler/float16_test.cpp
// with double arithmetic rounded once to _Float16: ties to even, overflow to
// infinity, denormals, conversions, bitcasts, built-ins.
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int16 : require
layout(local_size_x = 8) in;
struct In {
  uint a;  // float16 bits in the low half
  uint b;
  float x;
  int i;
};
layout(std430, set = 0, binding = 0) readonly buffer A { In v[]; } inp;
layout(std430, set = 0, binding = 1) writeonly buffer B { uint r[]; } outp;

uint hb(float16_t h) { return uint(float16BitsToUint16(h)); }

void main() {
  uint g = gl_GlobalInvocationID.x;
  In x = inp.v[g];
  float16_t a = uint16BitsToFloat16(uint16_t(x.a)), b = uint16BitsToFloat16(uint16_t(x.b));
  uint o = g * 24u;
  outp.r[o + 0] = hb(a + b);
  outp.r[o + 1] = hb(a - b);
  outp.r[o + 2] = hb(a * b);
  outp.r[o + 3] = hb(a / b);
  outp.r[o + 4] = hb(sqrt(a));
  outp.r[o + 5] = hb(float16_t(x.x));
  outp.r[o + 6] = floatBitsToUint(float(a * b));
  outp.r[o + 7] = hb(a * b + b);
  outp.r[o + 8] = hb(abs(a)) | (hb(-a) << 16);
  outp.r[o + 9] = (a < b ? 1u : 0u) | (a == b ? 2u : 0u) | (isnan(a) ? 4u : 0u) | (isinf(a) ? 8u : 0u) | (a >= b ? 16u : 0u);
  outp.r[o + 10] = hb(min(a, b)) | (hb(max(a, b)) << 16);
  outp.r[o + 11] = hb(clamp(a, float16_t(-1.0), float16_t(1.0)));
  outp.r[o + 12] = uint(int(a));
  outp.r[o + 13] = hb(float16_t(x.i));
  outp.r[o + 14] = hb(float16_t(uint16_t(x.i)));
  outp.r[o + 15] = packHalf2x16(vec2(x.x, -x.x));
  outp.r[o + 16] = packFloat2x16(f16vec2(a, b));
  f16vec2 u = unpackFloat2x16(x.a | (x.b << 16));
  outp.r[o + 17] = hb(u.x + u.y);
  outp.r[o + 18] = hb(exp2(a));
  outp.r[o + 19] = hb(sin(a));
  outp.r[o + 20] = hb(a * float16_t(0.00146484375));
  outp.r[o + 21] = hb(dot(f16vec3(a, b, 1.0), f16vec3(b, a, 0.5)));
  f16vec2 w = f16vec2(a, b) * b;
  outp.r[o + 22] = packFloat2x16(w);
  outp.r[o + 23] = hb(floor(a)) | (hb(float16_t(float(a) * 3.0)) << 16);
}
