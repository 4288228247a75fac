// 64-bit integers (shaderInt64) against uint64_t / int64_t arithmetic done
// here: carries and borrows across the 32-bit halves, wrapping overflow,
// negative numbers, shifts by 0..63 (both sides of 32), division and the
// modulo signs, conversions to and from 32-bit integers and float (the float
// reference rounds once, through the 64-bit mantissa of long double), the
// GLSL built-ins, vectors, dynamic indexing, loops and push constants.
#include <cmath>
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class Int64 : public testing::TestWithParam<Config> {};

struct In {
  uint64_t a, b;
  uint32_t s;
  float f;
  int32_t i;
  uint32_t pad;
};
static_assert(sizeof(In) == 32);

constexpr uint32_t kResults = 40;
constexpr uint64_t kPush = 0xfedcba9876543210ull;

uint32_t fbits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }

// GLSL's % on signed integers is OpSMod: the result has the divisor's sign.
int64_t smod(int64_t a, int64_t d) {
  if (d == -1) return 0;  // also INT64_MIN % -1, which C++ leaves undefined
  int64_t r = a % d;
  if (r != 0 && ((r < 0) != (d < 0))) r += d;
  return r;
}
int64_t sdiv(int64_t a, int64_t d) {
  if (d == -1) return int64_t(0 - uint64_t(a));  // wraps for INT64_MIN
  return a / d;
}

std::vector<uint64_t> reference(const In& x) {
  const uint64_t a = x.a, b = x.b, d = x.b | 1;
  const int64_t sa = int64_t(a), sb = int64_t(b), sd = int64_t(d);
  const uint32_t s = x.s;
  std::vector<uint64_t> r(kResults);
  r[0] = a + b;
  r[1] = a - b;
  r[2] = a * b;
  r[3] = a / d;
  r[4] = a % d;
  r[5] = uint64_t(sdiv(sa, sd));
  r[6] = uint64_t(smod(sa, sd));
  r[7] = a << s;
  r[8] = a >> s;
  r[9] = uint64_t(sa >> s);
  r[10] = a & b;
  r[11] = a | b;
  r[12] = a ^ b;
  r[13] = ~a;
  r[14] = 0 - a;
  r[15] = (a < b ? 1 : 0) | (a <= b ? 2 : 0) | (a > b ? 4 : 0) | (a >= b ? 8 : 0) | (sa < sb ? 16 : 0) |
          (sa <= sb ? 32 : 0) | (sa > sb ? 64 : 0) | (sa >= sb ? 128 : 0) | (a == b ? 256 : 0) | (a != b ? 512 : 0);
  r[16] = uint64_t(int64_t(x.i));
  r[17] = uint64_t(uint32_t(x.i));
  r[18] = uint32_t(a);
  r[19] = fbits(float(static_cast<long double>(a)));   // exact in long double, one rounding to float
  r[20] = fbits(float(static_cast<long double>(sa)));
  r[21] = uint64_t(std::fabs(x.f));
  r[22] = uint64_t(int64_t(x.f));
  r[23] = (a >> 32) | (a << 32);
  r[24] = uint32_t(b) | ((a >> 32) << 32);
  r[25] = std::min(a, b);
  r[26] = uint64_t(std::max(sa, sb));
  r[27] = sa < 0 ? 0 - a : a;
  r[28] = uint64_t(std::clamp<int64_t>(sa, -1000000000000ll, 1000000000000ll));
  r[29] = uint64_t(int64_t(sa > 0 ? 1 : sa < 0 ? -1 : 0));
  r[30] = sa < sb ? a : b;
  r[31] = (a + b) ^ (b + 1);
  const uint64_t w[3] = {a, b, a * 3};
  r[32] = w[s % 3];
  uint64_t acc = 0;
  for (uint32_t k = 0; k < (s & 7); ++k) acc = acc * 31 + a;
  r[33] = acc;
  r[34] = a + 0x123456789abcdef0ull;
  uint64_t arr[4] = {a, b, ~a, ~b};
  arr[s & 3] += 5;
  r[35] = arr[(s + 1) & 3] ^ arr[s & 3];
  r[36] = a + kPush;
  r[37] = uint32_t(uint32_t(a) << (b & 31));
  r[38] = std::min<uint64_t>(std::max<uint64_t>(a, 1000), 0xffffffff00000000ull);
  r[39] = uint64_t(sa) * uint64_t(sb);
  return r;
}

std::vector<In> inputs() {
  const uint64_t edge[] = {0, 1, 2, 0xffffffffull, 0x100000000ull, 0x7fffffffffffffffull, 0x8000000000000000ull,
                           0xffffffffffffffffull, 0xfffffffeull, 0x00000001ffffffffull, 0xffffffff00000000ull,
                           uint64_t(-5), 12345678901234ull, uint64_t(-98765432109876ll), 1000, 1000000000000ull};
  const uint32_t shifts[] = {0, 1, 31, 32, 33, 63, 17, 48};
  const float floats[] = {0.0f, 1.5f, -1.5f, 4294967296.0f, 1e18f, -9.0e18f, 123456.75f, -7.0f};
  std::mt19937_64 rng(64);
  std::vector<In> v;
  for (uint64_t a : edge)
    for (uint64_t b : edge) {
      In x{};
      x.a = a;
      x.b = b;
      x.s = shifts[v.size() % 8];
      x.f = floats[(v.size() / 8) % 8];
      x.i = int32_t(uint32_t(a ^ (b >> 7)));
      v.push_back(x);
    }
  while (v.size() < 512) {
    In x{};
    uint64_t r = rng();
    x.a = rng() >> (r & 63);  // values of every magnitude
    x.b = (r & 64) ? rng() : rng() >> ((r >> 8) & 63);
    if (r & 128) x.b = 0 - x.b;
    x.s = uint32_t(r >> 20) & 63;
    x.f = float(int64_t(rng()) >> ((r >> 30) & 63)) * ((r & 256) ? 1.0f : 0.25f);
    x.i = int32_t(rng());
    v.push_back(x);
  }
  return v;
}

TEST_P(Int64, ArithmeticConversionsAndBuiltinsAgainstUint64) {
  const std::vector<In> in = inputs();
  const uint32_t n = uint32_t(in.size());
  std::vector<Buffer> bufs = {Buffer::of(in), Buffer::zeros(size_t(n) * kResults * 8)};
  RunSpec rs;
  rs.shader = "int64";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.push.resize(8);
  std::memcpy(rs.push.data(), &kPush, 8);
  rs.groups[0] = n / 8;
  ASSERT_OK(run(rs));
  const std::vector<uint64_t> o = bufs[1].as<uint64_t>();
  int failures = 0;
  for (uint32_t g = 0; g < n && failures < 40; ++g) {
    const std::vector<uint64_t> want = reference(in[g]);
    for (uint32_t k = 0; k < kResults; ++k) {
      if (o[g * kResults + k] == want[k]) continue;
      ++failures;
      ADD_FAILURE() << "invocation " << g << " result " << k << std::hex << ": a=0x" << in[g].a << " b=0x" << in[g].b
                    << std::dec << " s=" << in[g].s << " f=" << in[g].f << std::hex << " got 0x" << o[g * kResults + k]
                    << " want 0x" << want[k];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, Int64, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
