// 8- and 16-bit integers (shaderInt16 / shaderInt8) against uint16_t /
// int16_t / int8_t arithmetic done here: wrap-around at 8 and 16 bits, sign
// extension in conversions, signed division and modulo, arithmetic shifts,
// compares of both signednesses, float conversions, the GLSL built-ins,
// packing through bitcasts (pack32/unpack16/unpack8), vectors, dynamic
// indexing, private arrays, loops, 64-bit conversions and bitcasts
// between 64-bit integers and 16-bit vectors (pack64/unpack16).
#include <bit>
#include <cmath>
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class SmallInt : public testing::TestWithParam<Config> {};

struct In {
  uint32_t a, b, s;
  float f;
  int32_t i;
  uint32_t pad[3];
};
static_assert(sizeof(In) == 32);

constexpr uint32_t kResults = 50;

uint32_t fbits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }
// Widening to 32 bits, as uint(int(x)) and uint(x) do in the shader.
uint32_t sx(int32_t v) { return uint32_t(int32_t(int16_t(v))); }  // int16 result, sign-extended
uint32_t sx8(int32_t v) { return uint32_t(int32_t(int8_t(v))); }  // int8 result, sign-extended
uint32_t zx(uint32_t v) { return v & 0xffffu; }                      // uint16 result
uint32_t zx8(uint32_t v) { return v & 0xffu; }                       // uint8 result

// GLSL's % on signed integers is OpSMod: the result has the divisor's sign.
int32_t smod(int32_t a, int32_t d) {
  int32_t r = a % d;
  if (r != 0 && ((r < 0) != (d < 0))) r += d;
  return r;
}
int32_t find_msb_u(uint32_t v) { return v ? 31 - std::countl_zero(v) : -1; }
uint32_t reverse32(uint32_t v) {
  uint32_t r = 0;
  for (int k = 0; k < 32; ++k) r |= ((v >> k) & 1u) << (31 - k);
  return r;
}

std::vector<uint32_t> reference(const In& x) {
  const uint32_t ua = x.a & 0xffff, ub = x.b & 0xffff, ud = ub | 1;
  const int32_t sa = int16_t(x.a), sb = int16_t(x.b), sd = int16_t(sb | 1);
  const int32_t ca = int8_t(x.a), cb = int8_t(x.b);
  const uint32_t ua8 = x.a & 0xff, ub8 = x.b & 0xff;
  const uint32_t s = x.s;
  std::vector<uint32_t> r(kResults);
  r[0] = zx(ua + ub);
  r[1] = zx(ua - ub);
  r[2] = zx(ua * ub);
  r[3] = ua / ud;
  r[4] = ua % ud;
  r[5] = sx(sa / sd);  // -32768 / -1 wraps to -32768
  r[6] = sx(smod(sa, sd));
  r[7] = zx(ua << s);
  r[8] = ua >> s;
  r[9] = sx(sa >> s);
  r[10] = (ua ^ ub) | ((ua & ub) << 16);
  r[11] = zx(~ua);
  r[12] = sx(-sa);
  r[13] = (ua < ub ? 1u : 0u) | (ua <= ub ? 2u : 0u) | (ua > ub ? 4u : 0u) | (ua >= ub ? 8u : 0u) |
          (sa < sb ? 16u : 0u) | (sa <= sb ? 32u : 0u) | (sa > sb ? 64u : 0u) | (sa >= sb ? 128u : 0u) |
          (ua == ub ? 256u : 0u) | (ua != ub ? 512u : 0u) | (ca < cb ? 1024u : 0u) | (ua8 < ub8 ? 2048u : 0u);
  r[14] = uint32_t(sa);
  r[15] = zx(uint32_t(x.i));
  r[16] = sx8(sa);
  r[17] = zx(uint32_t(ca));
  r[18] = sx8(int8_t(ca * cb) + ca);
  r[19] = zx8(ua8 + ub8 * 3);
  r[20] = fbits(float(sa));
  r[21] = fbits(float(ua));
  r[22] = sx(int32_t(x.f));
  r[23] = zx(uint32_t(std::fabs(x.f)));
  r[24] = sx(std::abs(sa));
  r[25] = sx(sa > 0 ? 1 : sa < 0 ? -1 : 0);
  r[26] = sx(std::min(sa, sb));
  r[27] = std::max(ua, ub);
  r[28] = sx(std::clamp(sa, -100, 1000));
  const int32_t lsb = ua ? std::countr_zero(ua) : -1;
  const int32_t smsb = find_msb_u(uint32_t(sa < 0 ? ~sa : sa) & 0xffff);
  r[29] = uint32_t(lsb) ^ (uint32_t(smsb) << 8) ^ (uint32_t(find_msb_u(ua)) << 16);
  r[30] = uint32_t(std::popcount(ua)) | (uint32_t(std::popcount(uint32_t(ca) & 0xff)) << 8);
  r[31] = sx8(ca >> (s & 7)) ^ (ua8 >> (s & 7));
  r[32] = zx8(ua8 << (s & 7)) | (zx8(~ub8) << 8) | (sx8(-ca) << 16);
  r[33] = ua | (ub << 16);
  r[34] = zx((x.a >> 16) + (x.a & 0xffff) * 2);
  r[35] = zx8(uint32_t(ca)) | (zx8(uint32_t(cb)) << 8) | (ua8 << 16) | (zx8(ub8 + 1) << 24);
  const uint32_t q[4] = {x.b & 0xff, (x.b >> 8) & 0xff, (x.b >> 16) & 0xff, x.b >> 24};
  r[36] = zx8(q[0] * q[1]) | (zx8(q[2] - q[3]) << 8) | ((q[3] | (q[2] << 8)) << 16);
  r[37] = sx(sa < sb ? sa : sb) ^ (ua > ub ? ua8 : ub8);
  r[38] = sx((sa * 3 - 1) + (sb * -2 - 1) + (ca * 7 - 1) + (cb * sa - 1));
  int32_t arr[4] = {sa, sb, ca, -7};
  arr[s & 3] = int16_t(arr[s & 3] + 30000);
  r[39] = sx(arr[(s + 1) & 3] ^ arr[s & 3]);
  int32_t acc = 0;
  for (uint32_t k = 0; k < (s & 7); ++k) acc = int16_t(acc * 31 + sa);
  r[40] = sx(acc);
  const int32_t field = int32_t(uint32_t(sa) << (32 - 9)) >> (32 - 6);  // bits 3..8, sign-extended
  const uint32_t ins = (ua & ~(0x1ffu << 4)) | ((ub << 4) & (0x1ffu << 4));
  r[41] = uint32_t(field) ^ ins ^ (reverse32(ua) << 16);
  r[42] = (sa < 0 ? 0xffffffffu : 0u) ^ (ua << 20);
  r[43] = sx(int32_t(uint64_t(x.a) * 3));
  const uint32_t u8v[3] = {ua8, ub8, 5};
  r[44] = uint32_t((s & 1) ? sb : sa) ^ u8v[s % 3];
  r[45] = (zx(uint32_t(sa)) / 3) ^ sx8(ca / 3);
  r[46] = sx(sa * sb) ^ sx8(smod(int8_t(x.i), -7));
  r[47] = sx(int16_t(x.a >> 16) + int32_t(ub8));
  const uint64_t p64 = uint64_t(ua) | (uint64_t(ub) << 16) | (uint64_t(zx(ua + 1)) << 32) | (uint64_t(ub ^ 0x8001) << 48);
  r[48] = uint32_t(p64 >> 16) ^ uint32_t(p64 >> 48);
  const uint64_t w64 = (uint64_t(x.a) << 32) | x.b;
  const uint32_t q64[4] = {uint32_t(w64 & 0xffff), uint32_t((w64 >> 16) & 0xffff), uint32_t((w64 >> 32) & 0xffff), uint32_t(w64 >> 48)};
  r[49] = q64[0] | (zx(q64[3] + q64[1] - q64[2]) << 16);
  return r;
}

std::vector<In> inputs() {
  const uint32_t edge[] = {0, 1, 2, 0x7f, 0x80, 0xff, 0x100, 0x7fff, 0x8000, 0xffff, 0x10000, 0xffff8000u,
                           0xfffffffe, 0xffffffff, 0x12345678, 0x0000fff9, 0x10007};
  const float floats[] = {0.0f, 1.5f, -1.5f, 32767.0f, -32768.0f, 127.75f, -0.99f, 65535.0f};
  std::mt19937 rng(16);
  std::vector<In> v;
  for (uint32_t a : edge)
    for (uint32_t b : edge) {
      In x{};
      x.a = a;
      x.b = b;
      x.s = uint32_t(v.size() % 16);
      x.f = floats[(v.size() / 16) % 8];
      if (x.f > 32767.0f) x.f = 1000.25f;  // int16(x.f) stays defined; uint16(abs) uses the rest
      x.i = int32_t(a ^ (b << 3));
      v.push_back(x);
    }
  while (v.size() < 512) {
    In x{};
    x.a = rng();
    x.b = rng();
    x.s = rng() & 15;
    x.f = float(int32_t(rng() % 65535) - 32767) * 0.999f;
    x.i = int32_t(rng());
    v.push_back(x);
  }
  return v;
}

TEST_P(SmallInt, ArithmeticConversionsAndBuiltinsAgainstC) {
  const std::vector<In> in = inputs();
  const uint32_t n = uint32_t(in.size());
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(size_t(n) * kResults * 4)};
  RunSpec rs;
  rs.shader = "small_int";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  int failures = 0;
  for (uint32_t g = 0; g < n && failures < 40; ++g) {
    const std::vector<uint32_t> want = reference(in[g]);
    for (uint32_t k = 0; k < kResults; ++k) {
      if (o[g * kResults + k] == want[k]) continue;
      ++failures;
      ADD_FAILURE() << "invocation " << g << " result " << k << std::hex << ": a=0x" << in[g].a << " b=0x" << in[g].b
                    << std::dec << " s=" << in[g].s << " f=" << in[g].f << " i=" << in[g].i << std::hex << " got 0x"
                    << o[g * kResults + k] << " want 0x" << want[k];
    }
  }
}

// 16-bit OpIAddCarry / OpISubBorrow / OpU/SMulExtended and a switch on a
// signed 16-bit selector with negative case literals (SPIR-V assembly).
TEST_P(SmallInt, ExtendedArithmeticAndSwitchOn16Bits) {
  const std::vector<In> in = inputs();
  const uint32_t n = uint32_t(in.size());
  std::vector<uint32_t> words;
  for (const In& x : in) words.insert(words.end(), {x.a, x.b});
  std::vector<Buffer> bufs = {Buffer::of(words), Buffer::zeros(size_t(n) * 9 * 4)};
  RunSpec rs;
  rs.shader = "small_int_extended";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint32_t> o = bufs[1].as<uint32_t>();
  for (uint32_t g = 0; g < n; ++g) {
    const uint32_t a = in[g].a & 0xffff, b = in[g].b & 0xffff;
    const int32_t sa = int16_t(a), sb = int16_t(b);
    const int32_t sp = sa * sb;
    const uint32_t want[9] = {zx(a + b), (a + b) >> 16, zx(a - b), a < b ? 1u : 0u, zx(a * b), (a * b) >> 16,
                              sx(sp), sx(sp >> 16), sa == -1 ? 11u : sa == -32768 ? 22u : sa == 7 ? 33u : 44u};
    for (uint32_t k = 0; k < 9; ++k)
      ASSERT_EQ(o[g * 9 + k], want[k]) << "invocation " << g << " word " << k << std::hex << " a=0x" << a << " b=0x" << b;
  }
}

INSTANTIATE_TEST_SUITE_P(All, SmallInt, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
