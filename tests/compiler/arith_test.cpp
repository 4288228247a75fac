// Integer and float arithmetic, comparisons and conversions against C++.
#include <cmath>
#include <random>

#include "harness.h"

namespace mosaic::test {
namespace {

class Arith : public testing::TestWithParam<Config> {};

std::vector<int32_t> random_ints(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<int32_t> v(n);
  const int32_t specials[] = {0, 1, -1, 2, -2, 31, 32, INT32_MAX, INT32_MIN, 7, -7, 100, -100, 1000};
  for (size_t i = 0; i < n; ++i) v[i] = i < 14 ? specials[i] : static_cast<int32_t>(rng()) >> (rng() % 24);
  return v;
}

TEST_P(Arith, Integer) {
  const size_t n = 64;
  std::vector<int32_t> a = random_ints(n, 1), b = random_ints(n, 2);
  std::rotate(b.begin(), b.begin() + 3, b.end());
  std::vector<Buffer> bufs = {Buffer::of(a), Buffer::of(b), Buffer::zeros(n * 24 * 4)};
  RunSpec rs;
  rs.shader = "arith_int";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 32;
  ASSERT_OK(run(rs));
  std::vector<int32_t> o = bufs[2].as<int32_t>();
  for (size_t i = 0; i < n; ++i) {
    int32_t x = a[i], y = b[i];
    uint32_t ux = uint32_t(x), uy = uint32_t(y);
    auto div = [](int32_t p, int32_t q) { return (p == INT32_MIN && q == -1) ? p : p / q; };
    auto rem = [](int32_t p, int32_t q) {  // OpSMod: the result takes the sign of q
      int32_t r = (p == INT32_MIN && q == -1) ? 0 : p % q;
      return (r != 0 && ((r < 0) != (q < 0))) ? int32_t(uint32_t(r) + uint32_t(q)) : r;
    };
    int32_t e[24] = {
        int32_t(ux + uy), int32_t(ux - uy), int32_t(ux * uy), y ? div(x, y) : 0, int32_t(uy ? ux / uy : 0),
        y ? rem(x, y) : 0, int32_t(uy ? ux % uy : 0), int32_t(0u - ux), ~x, x & y, x | y, x ^ y,
        int32_t(ux << (y & 31)), x >> (y & 31), int32_t(ux >> (uy & 31)),
        (x < y) | ((x <= y) << 1) | ((x > y) << 2) | ((x >= y) << 3) | ((x == y) << 4) | ((x != y) << 5),
        (ux < uy) | ((ux <= uy) << 1) | ((ux > uy) << 2) | ((ux >= uy) << 3), std::min(x, y), std::max(x, y),
        int32_t(std::min(ux, uy)), int32_t(std::max(ux, uy)), std::clamp(x, -100, 100),
        int32_t(uint32_t(x < 0 ? 0u - ux : ux) + uint32_t((y > 0) - (y < 0))), ((x > 0 && y > 0) || x == y) ? 1 : 0};
    for (int k = 0; k < 24; ++k) ASSERT_EQ(o[i * 24 + k], e[k]) << "invocation " << i << " op " << k << " x=" << x << " y=" << y;
  }
}

TEST_P(Arith, Float) {
  const size_t n = 64;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-100.0f, 100.0f);
  std::vector<float> a(n), b(n);
  for (size_t i = 0; i < n; ++i) { a[i] = d(rng); b[i] = d(rng); }
  a[0] = 0.0f; b[0] = 0.0f; a[1] = 2.5f; b[1] = -1.5f; a[2] = -3.5f; b[2] = 2.0f; a[3] = 1e30f; b[3] = 1e-30f;
  std::vector<Buffer> bufs = {Buffer::of(a), Buffer::of(b), Buffer::zeros(n * 20 * 4)};
  RunSpec rs;
  rs.shader = "arith_float";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 32;
  ASSERT_OK(run(rs));
  std::vector<float> o = bufs[2].as<float>();
  std::vector<int32_t> oi = bufs[2].as<int32_t>();
  // Arithmetic NaN results are the canonical quiet NaN 0x7fc00000 (ir_eval.h),
  // where x86 makes 0/0 the negative default NaN.
  auto canon = [](float f) { return f != f ? 0x7fc00000u : bits(f); };
  for (size_t i = 0; i < n; ++i) {
    float x = a[i], y = b[i];
    auto at = [&](int k) { return o[i * 20 + k]; };
    EXPECT_EQ(bits(at(0)), canon(x + y));
    EXPECT_EQ(bits(at(1)), canon(x - y));
    EXPECT_EQ(bits(at(2)), canon(x * y));
    EXPECT_EQ(bits(at(3)), canon(x / y)) << x << "/" << y;
    EXPECT_EQ(bits(at(4)), bits(-x));
    EXPECT_EQ(oi[i * 20 + 5], (x < y) | ((x <= y) << 1) | ((x > y) << 2) | ((x >= y) << 3) | ((x == y) << 4) | ((x != y) << 5));
    auto ftos = [](float f) { return f >= 2147483647.0f ? INT32_MAX : f <= -2147483648.0f ? INT32_MIN : static_cast<int32_t>(f); };
    auto ftou = [](float f) { return !(f > 0) ? 0u : f >= 4294967295.0f ? 0xffffffffu : static_cast<uint32_t>(f); };
    EXPECT_EQ(oi[i * 20 + 6], ftos(x));
    EXPECT_EQ(bits(at(7)), bits(static_cast<float>(ftos(y))));
    EXPECT_EQ(static_cast<uint32_t>(oi[i * 20 + 8]), ftou(std::max(x, 0.0f)));
    EXPECT_EQ(bits(at(9)), bits(static_cast<float>(static_cast<uint32_t>(i * 1000003u))));
    EXPECT_EQ(oi[i * 20 + 10], static_cast<int32_t>(bits(x)));
    EXPECT_EQ(bits(at(11)), bits(std::floor(x)));
    EXPECT_EQ(bits(at(12)), bits(std::ceil(x)));
    EXPECT_EQ(bits(at(13)), bits(std::trunc(x)));
    EXPECT_EQ(bits(at(14)), bits(std::nearbyint(x)));  // roundEven under the default rounding mode
    EXPECT_EQ(bits(at(15)), bits(x - std::floor(x)));
    EXPECT_EQ(bits(at(16)), bits(std::fabs(x)));
    EXPECT_EQ(bits(at(17)), bits(y < x ? y : x));
    EXPECT_EQ(bits(at(18)), bits(x > 0 ? 1.0f : (x < 0 ? -1.0f : x)));
    EXPECT_EQ(bits(at(19)), bits(x * (1.0f - 0.25f) + y * 0.25f));
  }
}

INSTANTIATE_TEST_SUITE_P(All, Arith, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
