// Small floats against known bit patterns (IEEE 754 binary16, the spec's
// unsigned 11/10-bit floats and E5B9G9R9).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <algorithm>
#include <limits>
#include <random>

#include "raster/half.h"

using namespace mosaic::raster;

TEST(Half, KnownValues) {
  EXPECT_EQ(float_to_half(1.0f), 0x3C00);
  EXPECT_EQ(float_to_half(-2.0f), 0xC000);
  EXPECT_EQ(float_to_half(0.5f), 0x3800);
  EXPECT_EQ(float_to_half(65504.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(0.0f), 0x0000);
  EXPECT_EQ(float_to_half(-0.0f), 0x8000);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -24)), 0x0001);  // smallest denormal
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::ldexp(1023.0f, -24)), 0x03FF);  // largest denormal
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_EQ(float_to_half(1e10f), 0x7C00);
  const uint16_t nan = float_to_half(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7C00, 0x7C00);
  EXPECT_NE(nan & 0x3FF, 0);
}

TEST(Half, RoundsToNearestEven) {
  // 1 + 2^-11 is halfway between 0x3C00 and 0x3C01: ties to the even 0x3C00.
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3C00);
  // 1 + 3*2^-11 is halfway between 0x3C01 and 0x3C02: ties to 0x3C02.
  EXPECT_EQ(float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3C02);
  // Just above the halfway point rounds up.
  EXPECT_EQ(float_to_half(1.0f + std::ldexp(1.0f, -11) + std::ldexp(1.0f, -20)), 0x3C01);
  // 65520 is halfway between 65504 and 65536 (= inf): ties to even -> inf.
  EXPECT_EQ(float_to_half(65519.0f), 0x7BFF);
  EXPECT_EQ(float_to_half(65520.0f), 0x7C00);
  // Half of the smallest denormal ties to even zero; a bit more rounds up.
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);
  EXPECT_EQ(float_to_half(std::ldexp(1.5f, -25)), 0x0001);
  EXPECT_EQ(float_to_half(std::ldexp(3.0f, -25)), 0x0002);  // 1.5 ulp -> even 2
  // Rounding the largest denormal up carries into the smallest normal.
  EXPECT_EQ(float_to_half(std::ldexp(1023.5f, -24)), 0x0400);
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -140)), 0x0000);  // float denormal
}

TEST(Half, DecodeAllBitPatterns) {
  for (uint32_t h = 0; h < 0x10000; ++h) {
    const float f = half_to_float(uint16_t(h));
    const uint32_t e = (h >> 10) & 0x1F, m = h & 0x3FF;
    const double sign = (h & 0x8000) ? -1.0 : 1.0;
    if (e == 31) {
      if (m == 0) {
        EXPECT_EQ(f, float(sign * INFINITY)) << h;
      } else {
        EXPECT_TRUE(std::isnan(f)) << h;
      }
      continue;
    }
    const double expect = e == 0 ? sign * m * std::ldexp(1.0, -24) : sign * (1.0 + m / 1024.0) * std::ldexp(1.0, int(e) - 15);
    ASSERT_EQ(double(f), expect) << h;
    ASSERT_EQ(float_to_half(f), h) << h;  // exact round trip
  }
  EXPECT_EQ(float_to_half(half_to_float(0x8000)), 0x8000);
}

TEST(UFloat, ElevenAndTenBit) {
  // 11-bit: 5-bit exponent, 6-bit mantissa, bias 15. 1.0 = exponent 15.
  EXPECT_EQ(float_to_ufloat(1.0f, 6), 15u << 6);
  EXPECT_EQ(float_to_ufloat(1.0f, 5), 15u << 5);
  EXPECT_EQ(float_to_ufloat(65024.0f, 6), 0x7BFu);     // largest finite 11-bit
  EXPECT_EQ(float_to_ufloat(1e9f, 6), 0x7BFu);         // finite overflow -> max finite
  EXPECT_EQ(float_to_ufloat(64512.0f, 5), 0x3DFu);     // largest finite 10-bit
  EXPECT_EQ(float_to_ufloat(INFINITY, 6), 0x7C0u);
  EXPECT_EQ(float_to_ufloat(-INFINITY, 6), 0u);
  EXPECT_EQ(float_to_ufloat(-3.0f, 5), 0u);
  EXPECT_EQ(float_to_ufloat(NAN, 6) & 0x7C0u, 0x7C0u);
  EXPECT_NE(float_to_ufloat(NAN, 6) & 0x3Fu, 0u);
  EXPECT_EQ(float_to_ufloat(std::ldexp(1.0f, -20), 6), 1u);  // smallest 11-bit denormal
  EXPECT_EQ(float_to_ufloat(std::ldexp(1.0f, -19), 5), 1u);  // smallest 10-bit denormal
  // 1 + 2^-7 ties between 1 and 1 + 2^-6 -> even (1.0); 1 + 3*2^-7 -> 1 + 2^-5.
  EXPECT_EQ(float_to_ufloat(1.0f + std::ldexp(1.0f, -7), 6), 15u << 6);
  EXPECT_EQ(float_to_ufloat(1.0f + 3 * std::ldexp(1.0f, -7), 6), (15u << 6) | 2);
  EXPECT_EQ(ufloat_to_float(0x7BF, 6), 65024.0f);
  EXPECT_EQ(ufloat_to_float(1, 6), std::ldexp(1.0f, -20));
  EXPECT_EQ(ufloat_to_float((16u << 6) | 32, 6), 3.0f);
  EXPECT_TRUE(std::isinf(ufloat_to_float(0x7C0, 6)));
  EXPECT_TRUE(std::isnan(ufloat_to_float(0x7C1, 6)));
  for (uint32_t v = 0; v < 0x7C0; ++v) ASSERT_EQ(float_to_ufloat(ufloat_to_float(v, 6), 6), v);
  for (uint32_t v = 0; v < 0x3E0; ++v) ASSERT_EQ(float_to_ufloat(ufloat_to_float(v, 5), 5), v);
}

TEST(Rgb9e5, HandComputed) {
  // 1.0: max_c = 1, exp' = 0 + 16 = 16, max_s = 1 / 2^(16-24) = 256 -> (16, 256).
  EXPECT_EQ(encode_rgb9e5(1.0f, 0.0f, 0.0f), (16u << 27) | 256u);
  // (0.5, 0.25, 2.0): max_c = 2, exp' = 17, scale 2^-7: r=64, g=32, b=256.
  EXPECT_EQ(encode_rgb9e5(0.5f, 0.25f, 2.0f), (17u << 27) | (256u << 18) | (32u << 9) | 64u);
  // 511/512 rounds up to 512 at exp' = 15 -> the exponent is bumped to 16 and max_s = 256.
  EXPECT_EQ(encode_rgb9e5(511.75f / 512.0f, 0.0f, 0.0f), (16u << 27) | 256u);
  // Largest value: 65408 = 511 * 2^7 (exponent 31); larger and inf clamp to it.
  EXPECT_EQ(encode_rgb9e5(65408.0f, 0, 0), (31u << 27) | 511u);
  EXPECT_EQ(encode_rgb9e5(1e20f, INFINITY, 0), (31u << 27) | (511u << 9) | 511u);
  // Negative and NaN are 0; all zero gives exponent 0.
  EXPECT_EQ(encode_rgb9e5(-1.0f, NAN, 0.0f), 0u);
  // Tiny values: exp' = 0 for max_c <= 2^-16, scale 2^-24: 2^-20 -> 16.
  EXPECT_EQ(encode_rgb9e5(std::ldexp(1.0f, -20), 0, 0), 16u);
  float out[3];
  decode_rgb9e5((17u << 27) | (256u << 18) | (32u << 9) | 64u, out);
  EXPECT_EQ(out[0], 0.5f);
  EXPECT_EQ(out[1], 0.25f);
  EXPECT_EQ(out[2], 2.0f);
  decode_rgb9e5((31u << 27) | 511u, out);
  EXPECT_EQ(out[0], 65408.0f);
  decode_rgb9e5(1u, out);
  EXPECT_EQ(out[0], std::ldexp(1.0f, -24));
}

namespace {

// Value of a small-float code by the spec's formula (exponent ebits, mantissa mbits, bias 15).
double small_value(uint32_t code, int mbits) {
  const uint32_t e = code >> mbits, m = code & ((1u << mbits) - 1);
  return e == 0 ? std::ldexp(double(m), 1 - 15 - mbits) : std::ldexp(1.0 + double(m) / (1 << mbits), int(e) - 15);
}

// Nearest finite code by brute force, ties to the even code.
uint32_t nearest_code(double x, int mbits, uint32_t finite_codes) {
  uint32_t best = 0;
  double best_d = INFINITY;
  for (uint32_t c = 0; c < finite_codes; ++c) {
    const double d = std::fabs(small_value(c, mbits) - x);
    if (d < best_d || (d == best_d && (c & 1) == 0)) { best = c; best_d = d; }
  }
  return best;
}

float random_magnitude(std::mt19937& rng, int emin, int emax) {
  std::uniform_real_distribution<float> m(1.0f, 2.0f);
  std::uniform_int_distribution<int> e(emin, emax);
  return std::ldexp(m(rng), e(rng));
}

}  // namespace

TEST(Half, MatchesBruteForceNearest) {
  std::mt19937 rng(7);
  for (int i = 0; i < 300; ++i) {
    const float x = random_magnitude(rng, -26, 15);
    uint32_t expect = nearest_code(x, 10, 0x7C00);
    // Past the largest finite value by half an ulp or more, IEEE rounds to infinity.
    if (double(x) >= 65520.0) expect = 0x7C00;
    ASSERT_EQ(float_to_half(x), expect) << x;
    ASSERT_EQ(float_to_half(-x), expect | 0x8000) << x;
  }
}

TEST(UFloat, MatchesBruteForceNearest) {
  std::mt19937 rng(8);
  for (int i = 0; i < 2000; ++i) {
    const float x = random_magnitude(rng, -22, 16);
    ASSERT_EQ(float_to_ufloat(x, 6), nearest_code(x, 6, 0x7C0)) << x;
    ASSERT_EQ(float_to_ufloat(x, 5), nearest_code(x, 5, 0x3E0)) << x;
  }
}

TEST(Rgb9e5, MatchesSpecFormulaInDouble) {
  // The spec's algorithm written directly with log2 / pow in double.
  auto reference = [](float r, float g, float b) {
    const double smax = 511.0 / 512.0 * 65536.0;
    auto cl = [&](float x) { return std::isnan(x) ? 0.0 : std::max(0.0, std::min(smax, double(x))); };
    const double rc = cl(r), gc = cl(g), bc = cl(b);
    const double mc = std::max(rc, std::max(gc, bc));
    const int expp = (mc > std::pow(2.0, -16) ? int(std::floor(std::log2(mc))) : -16) + 1 + 15;
    int es = expp;
    if (std::floor(mc / std::pow(2.0, expp - 24) + 0.5) == 512.0) es = expp + 1;
    auto s = [&](double c) { return uint32_t(std::floor(c / std::pow(2.0, es - 24) + 0.5)); };
    return (uint32_t(es) << 27) | (s(bc) << 18) | (s(gc) << 9) | s(rc);
  };
  std::mt19937 rng(9);
  for (int i = 0; i < 5000; ++i) {
    const float r = random_magnitude(rng, -20, 16), g = random_magnitude(rng, -20, 16) * (i % 3 ? 1.0f : -1.0f);
    const float b = random_magnitude(rng, -20, 3);
    ASSERT_EQ(encode_rgb9e5(r, g, b), reference(r, g, b)) << r << " " << g << " " << b;
  }
}
