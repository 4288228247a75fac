#version 450
// 8- and 16-bit integer arithmetic (shaderInt16 / shaderInt8) on values made
// from 32-bit inputs: 50 results per invocation, each widened to 32 bits,
// compared with uint16_t / int8_t math in tests/compiler/small_int_test.cpp.
#extension GL_EXT_shader_explicit_arithmetic_types_int16 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int8 : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
layout(local_size_x = 8) in;
struct In {
  uint a;
  uint b;
  uint s;  // shift amount 0..15
  float f;
  int i;
  uint pad[3];
};
layout(std430, set = 0, binding = 0) readonly buffer A { In v[]; } inp;
layout(std430, set = 0, binding = 1) writeonly buffer B { uint r[]; } outp;

void main() {
  uint g = gl_GlobalInvocationID.x;
  In x = inp.v[g];
  uint16_t ua = uint16_t(x.a), ub = uint16_t(x.b), ud = ub | uint16_t(1);
  int16_t sa = int16_t(x.a), sb = int16_t(x.b), sd = sb | int16_t(1);
  int8_t ca = int8_t(x.a), cb = int8_t(x.b);
  uint8_t ua8 = uint8_t(x.a), ub8 = uint8_t(x.b);
  uint s = x.s;
  uint o = g * 50u;
  outp.r[o + 0] = uint(ua + ub);
  outp.r[o + 1] = uint(ua - ub);
  outp.r[o + 2] = uint(ua * ub);
  outp.r[o + 3] = uint(ua / ud);
  outp.r[o + 4] = uint(ua % ud);
  outp.r[o + 5] = uint(int(sa / sd));
  outp.r[o + 6] = uint(int(sa % sd));
  outp.r[o + 7] = uint(ua << s);
  outp.r[o + 8] = uint(ua >> s);
  outp.r[o + 9] = uint(int(sa >> s));
  outp.r[o + 10] = uint(ua ^ ub) | (uint(ua & ub) << 16);
  outp.r[o + 11] = uint(~ua);
  outp.r[o + 12] = uint(int(-sa));
  outp.r[o + 13] = (ua < ub ? 1u : 0u) | (ua <= ub ? 2u : 0u) | (ua > ub ? 4u : 0u) | (ua >= ub ? 8u : 0u) |
                   (sa < sb ? 16u : 0u) | (sa <= sb ? 32u : 0u) | (sa > sb ? 64u : 0u) | (sa >= sb ? 128u : 0u) |
                   (ua == ub ? 256u : 0u) | (ua != ub ? 512u : 0u) | (ca < cb ? 1024u : 0u) | (ua8 < ub8 ? 2048u : 0u);
  outp.r[o + 14] = uint(int(sa));
  outp.r[o + 15] = uint(uint16_t(x.i));
  outp.r[o + 16] = uint(int(int8_t(sa)));
  outp.r[o + 17] = uint(uint16_t(int16_t(ca)));
  outp.r[o + 18] = uint(int(ca * cb + ca));
  outp.r[o + 19] = uint(ua8 + ub8 * uint8_t(3));
  outp.r[o + 20] = floatBitsToUint(float(sa));
  outp.r[o + 21] = floatBitsToUint(float(ua));
  outp.r[o + 22] = uint(int(int16_t(x.f)));
  outp.r[o + 23] = uint(uint16_t(abs(x.f)));
  outp.r[o + 24] = uint(int(abs(sa)));
  outp.r[o + 25] = uint(int(sign(sa)));
  outp.r[o + 26] = uint(int(min(sa, sb)));
  outp.r[o + 27] = uint(max(ua, ub));
  outp.r[o + 28] = uint(int(clamp(sa, int16_t(-100), int16_t(1000))));
  // Vulkan limits the bit instructions to 32 bits: on the widened values
  outp.r[o + 29] = uint(findLSB(uint(ua))) ^ (uint(findMSB(int(sa))) << 8) ^ (uint(findMSB(uint(ua))) << 16);
  outp.r[o + 30] = uint(bitCount(uint(ua))) | (uint(bitCount(uint(uint8_t(ca)))) << 8);
  outp.r[o + 31] = uint(int(ca >> (s & 7u))) ^ uint(ua8 >> (s & 7u));
  outp.r[o + 32] = uint(uint8_t(ua8 << (s & 7u))) | (uint(uint8_t(~ub8)) << 8) | (uint(int(-ca)) << 16);
  outp.r[o + 33] = pack32(u16vec2(ua, ub));
  u16vec2 h = unpack16(x.a);
  outp.r[o + 34] = uint(h.y + h.x * uint16_t(2));
  outp.r[o + 35] = pack32(u8vec4(ca, cb, ua8, ub8 + uint8_t(1)));
  u8vec4 q = unpack8(x.b);
  outp.r[o + 36] = uint(q.x * q.y) | (uint(q.z - q.w) << 8) | (uint(pack16(u8vec2(q.w, q.z))) << 16);
  outp.r[o + 37] = uint(int(sa < sb ? sa : sb)) ^ uint(ua > ub ? ua8 : ub8);
  i16vec4 v = i16vec4(sa, sb, ca, cb) * i16vec4(3, -2, 7, sa) - i16vec4(1);
  outp.r[o + 38] = uint(int(v.x + v.y + v.z + v.w));
  int16_t arr[4] = int16_t[4](sa, sb, int16_t(ca), int16_t(-7));
  arr[s & 3u] += int16_t(30000);
  outp.r[o + 39] = uint(int(arr[(s + 1u) & 3u] ^ arr[s & 3u]));
  int16_t acc = int16_t(0);
  for (uint k = 0u; k < (s & 7u); ++k) acc = acc * int16_t(31) + sa;
  outp.r[o + 40] = uint(int(acc));
  outp.r[o + 41] = uint(int(bitfieldExtract(sa, 3, 6))) ^ uint(bitfieldInsert(ua, ub, 4, 9)) ^ (uint(bitfieldReverse(ua)) << 16);
  int64_t wide = int64_t(sa);
  outp.r[o + 42] = uint(wide >> 32) ^ uint(uint64_t(ua) << 20);
  outp.r[o + 43] = uint(int(int16_t(int64_t(x.a) * 3l)));
  outp.r[o + 44] = uint(int(i16vec2(sa, sb)[s & 1u])) ^ uint(u8vec3(ua8, ub8, 5)[s % 3u]);
  outp.r[o + 45] = uint(uint16_t(sa) / uint16_t(3)) ^ uint(int(int8_t(ca / int8_t(3))));
  outp.r[o + 46] = uint(int(sa * sb)) ^ uint(int(int8_t(x.i) % int8_t(-7)));
  outp.r[o + 47] = uint(int(int16_t(x.a >> 16) + int16_t(ub8)));
  uint64_t p64 = pack64(u16vec4(ua, ub, ua + uint16_t(1), ub ^ uint16_t(0x8001)));
  outp.r[o + 48] = uint(p64 >> 16u) ^ uint(p64 >> 48u);
  u16vec4 q64 = unpack16((uint64_t(x.a) << 32u) | uint64_t(x.b));
  outp.r[o + 49] = uint(q64.x) | (uint(q64.w + q64.y - q64.z) << 16);
}
