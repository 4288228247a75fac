// GLSL.std.450 instructions end to end, within the Vulkan precision table.
#include <cmath>

#include "compiler/glsl_math.h"
#include "harness.h"

namespace mosaic::test {
namespace {

class Glsl : public testing::TestWithParam<Config> {};

double ulp_err(float got, double ref) {
  double a = std::fabs(ref);
  int e;
  std::frexp(a < 1.17549435e-38 ? 1.17549435e-38 : a, &e);
  return std::fabs(double(got) - ref) / std::ldexp(1.0, e - 24);
}

TEST_P(Glsl, Std450) {
  const uint32_t n = 64;
  std::vector<float> a(n);
  for (uint32_t i = 0; i < n; ++i) a[i] = -3.1f + 6.2f * float(i) / float(n - 1);
  a[7] = 0.0f;
  a[8] = 1.5f;
  std::vector<Buffer> bufs = {Buffer::of(a), Buffer::zeros(n * 24 * 4), Buffer::zeros(n * 12 * 4)};
  RunSpec rs;
  rs.shader = "glsl_std450";
  rs.config = GetParam();
  rs.buffers = &bufs;
  rs.groups[0] = n / 32;
  ASSERT_OK(run(rs));
  std::vector<float> o = bufs[1].as<float>();
  std::vector<uint32_t> p = bufs[2].as<uint32_t>();
  for (uint32_t i = 0; i < n; ++i) {
    float x = a[i];
    double dx = x, ax = std::fabs(dx);
    const float* r = &o[i * 24];
    EXPECT_LE(std::fabs(r[0] - std::sin(dx)), std::ldexp(1.0, -11)) << x;
    EXPECT_LE(std::fabs(r[1] - std::cos(dx)), std::ldexp(1.0, -11)) << x;
    EXPECT_LE(ulp_err(r[2], std::exp(dx)), 3 + 2 * ax) << x;
    EXPECT_LE(ulp_err(r[3], std::exp2(dx)), 3 + 2 * ax) << x;
    float l = float(ax) + 0.5f;  // the shader's rounded argument
    if (l <= 2.0f) {
      EXPECT_LE(std::fabs(r[4] - std::log(double(l))), std::ldexp(1.0, -21)) << x;
      EXPECT_LE(std::fabs(r[5] - std::log2(double(l))), std::ldexp(1.0, -21)) << x;
    } else {
      EXPECT_LE(ulp_err(r[4], std::log(double(l))), 3) << x;
      EXPECT_LE(ulp_err(r[5], std::log2(double(l))), 3) << x;
    }
    EXPECT_EQ(r[6], std::sqrt(float(ax)));  // correctly rounded
    EXPECT_LE(ulp_err(r[7], 1.0 / std::sqrt(double(float(ax) + 1.0f))), 2) << x;
    double pw = std::pow(double(l), 1.5);
    EXPECT_LE(ulp_err(r[8], pw), 3 + 2 * std::fabs(1.5 * std::log2(double(l))) + 8) << x;
    EXPECT_LE(ulp_err(r[9], std::atan2(dx, 1.5)), 4096) << x;
    EXPECT_LE(ulp_err(r[10], std::atan(dx)), 4096) << x;
    EXPECT_LE(ulp_err(r[11], std::asin(double(x / 4.0f))), 4096) << x;
    EXPECT_LE(ulp_err(r[12], std::acos(double(x / 4.0f))), 4096) << x;
    EXPECT_LE(std::fabs(r[13] - std::tanh(dx)), 1e-5) << x;
    EXPECT_EQ(r[14], std::min(std::max(x, -1.0f), 2.0f));
    float t = std::min(std::max((x + 1.0f) / 4.0f, 0.0f), 1.0f);
    EXPECT_EQ(r[15], t * t * (3.0f - 2.0f * t));
    EXPECT_EQ(r[16], x < 0.5f ? 0.0f : 1.0f);
    EXPECT_EQ(r[17], x * 2.0f + 1.0f);  // Mosaic never fuses
    EXPECT_NEAR(r[18], x - 1.5f * std::floor(x / 1.5f), 1e-6) << x;
    EXPECT_EQ(r[19], x * 0.017453292519943295f);
    EXPECT_EQ(r[20], std::round(x));
    int e;
    float f = std::frexp(x, &e);
    EXPECT_EQ(r[21], f + float(e) * 100.0f);
    float w = std::trunc(x);
    EXPECT_EQ(r[22], (x - w) + w * 10.0f);
    EXPECT_EQ(r[23], x * 8.0f);
    uint32_t u = bits(x);
    const uint32_t* q = &p[i * 12];
    EXPECT_EQ(q[0], uint32_t(__builtin_popcount(u)));
    EXPECT_EQ(q[1], u ? uint32_t(__builtin_ctz(u)) : 0xffffffffu);
    EXPECT_EQ(q[2], u ? 31u - uint32_t(__builtin_clz(u)) : 0xffffffffu);
    uint32_t rev = 0;
    for (int k = 0; k < 32; ++k) rev |= ((u >> k) & 1u) << (31 - k);
    EXPECT_EQ(q[3], rev);
    EXPECT_EQ(q[4], (u >> 3) & 0x1ffu);
    EXPECT_EQ(q[5], uint32_t(int32_t(u << 4) >> 24));
    EXPECT_EQ(q[6], (u & ~0x70u) | (0x5u << 4));
    uint64_t sum = uint64_t(u) + 0x80000000u;
    EXPECT_EQ(q[7], uint32_t(sum) ^ uint32_t(sum >> 32));
    uint64_t prod = uint64_t(u) * 0x10001u;
    EXPECT_EQ(q[8], uint32_t(prod >> 32) ^ uint32_t(prod));
    EXPECT_EQ(q[9], uint32_t(math::float_to_half(x)) | (uint32_t(math::float_to_half(-x * 0.5f)) << 16));
    auto un8 = [](float v) { return uint32_t(std::nearbyint(std::min(std::max(v, 0.0f), 1.0f) * 255.0f)); };
    EXPECT_EQ(q[10], un8(x * 0.1f) | (un8(0.5f) << 8) | (un8(0.25f) << 16) | (un8(1.0f) << 24));
    EXPECT_EQ(q[11], bits(math::half_to_float(uint16_t(u >> 16))));
  }
}

INSTANTIATE_TEST_SUITE_P(All, Glsl, testing::ValuesIn(kConfigs), config_name);

}  // namespace
}  // namespace mosaic::test
