#version 450
// 64-bit integer arithmetic, shifts, compares, conversions and built-ins
// (shaderInt64): 40 results per invocation, compared with uint64_t math in
// tests/compiler/int64_test.cpp.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8) in;
struct In {
  uint64_t a;
  uint64_t b;
  uint s;  // shift amount 0..63
  float f;
  int i;
  uint pad;
};
layout(std430, set = 0, binding = 0) readonly buffer A { In v[]; } inp;
layout(std430, set = 0, binding = 1) writeonly buffer B { uint64_t r[]; } outp;
layout(push_constant) uniform P { uint64_t k; } pc;

void main() {
  uint g = gl_GlobalInvocationID.x;
  In x = inp.v[g];
  uint64_t a = x.a, b = x.b, d = x.b | 1ul;
  int64_t sa = int64_t(a), sb = int64_t(b), sd = int64_t(d);
  uint s = x.s;
  uint o = g * 40u;
  outp.r[o + 0] = a + b;
  outp.r[o + 1] = a - b;
  outp.r[o + 2] = a * b;
  outp.r[o + 3] = a / d;
  outp.r[o + 4] = a % d;
  outp.r[o + 5] = uint64_t(sa / sd);
  outp.r[o + 6] = uint64_t(sa % sd);  // glslang: OpSMod (sign of the divisor)
  outp.r[o + 7] = a << s;
  outp.r[o + 8] = a >> s;
  outp.r[o + 9] = uint64_t(sa >> s);
  outp.r[o + 10] = a & b;
  outp.r[o + 11] = a | b;
  outp.r[o + 12] = a ^ b;
  outp.r[o + 13] = ~a;
  outp.r[o + 14] = uint64_t(-sa);
  outp.r[o + 15] = uint64_t((a < b ? 1 : 0) | (a <= b ? 2 : 0) | (a > b ? 4 : 0) | (a >= b ? 8 : 0) |
                            (sa < sb ? 16 : 0) | (sa <= sb ? 32 : 0) | (sa > sb ? 64 : 0) | (sa >= sb ? 128 : 0) |
                            (a == b ? 256 : 0) | (a != b ? 512 : 0));
  outp.r[o + 16] = uint64_t(int64_t(x.i));   // OpSConvert
  outp.r[o + 17] = uint64_t(uint(x.i));      // OpUConvert
  outp.r[o + 18] = uint64_t(uint(a));        // 64 -> 32
  outp.r[o + 19] = uint64_t(floatBitsToUint(float(a)));
  outp.r[o + 20] = uint64_t(floatBitsToUint(float(sa)));
  outp.r[o + 21] = uint64_t(abs(x.f));
  outp.r[o + 22] = uint64_t(int64_t(x.f));
  uvec2 halves = unpackUint2x32(a);
  outp.r[o + 23] = uint64_t(halves.y) | (uint64_t(halves.x) << 32);
  outp.r[o + 24] = packUint2x32(uvec2(uint(b), uint(a >> 32)));
  outp.r[o + 25] = min(a, b);
  outp.r[o + 26] = uint64_t(max(sa, sb));
  outp.r[o + 27] = uint64_t(abs(sa));
  outp.r[o + 28] = uint64_t(clamp(sa, -1000000000000l, 1000000000000l));
  outp.r[o + 29] = uint64_t(sign(sa));
  outp.r[o + 30] = sa < sb ? a : b;
  u64vec2 v = u64vec2(a, b) + u64vec2(b, 1ul);
  outp.r[o + 31] = v.x ^ v.y;
  u64vec3 w = u64vec3(a, b, a * 3ul);
  outp.r[o + 32] = w[s % 3u];
  uint64_t acc = 0ul;
  for (uint k = 0u; k < (s & 7u); ++k) acc = acc * 31ul + a;
  outp.r[o + 33] = acc;
  outp.r[o + 34] = a + 0x123456789abcdef0ul;
  uint64_t arr[4] = uint64_t[4](a, b, ~a, ~b);
  arr[s & 3u] += 5ul;
  outp.r[o + 35] = arr[(s + 1u) & 3u] ^ arr[s & 3u];
  outp.r[o + 36] = a + pc.k;
  outp.r[o + 37] = uint64_t(uint(a) << (b & 31ul));  // 32-bit value, 64-bit shift amount
  outp.r[o + 38] = clamp(a, 1000ul, 0xffffffff00000000ul);
  outp.r[o + 39] = uint64_t(sa * sb);
}
