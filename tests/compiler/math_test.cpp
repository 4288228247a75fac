// Mosaic's own transcendental functions against double-precision libm, with
// the Vulkan spec's precision requirements (Precision and Operation of SPIR-V
// Instructions): sweeps of thousands of points, a few milliseconds each.
#include <cmath>

#include <gtest/gtest-spi.h>

#include "compiler/glsl_math.h"
#include "harness.h"

namespace mosaic::test {
namespace {

// ULP error of `got` against the exact value `ref` (in units of the float ULP at ref).
double ulps(float got, double ref) {
  if (std::isinf(ref)) return std::isinf(got) && (got > 0) == (ref > 0) ? 0 : 1e9;
  double a = std::fabs(ref);
  int e;
  std::frexp(a < 1.17549435e-38 ? 1.17549435e-38 : a, &e);
  double ulp = std::ldexp(1.0, e - 24);
  return std::fabs(double(got) - ref) / ulp;
}

template <class F, class G, class B>
void sweep(float lo, float hi, int n, F mine, G ref, B bound, const char* name) {
  double worst = 0;
  float worst_x = 0;
  for (int i = 0; i <= n; ++i) {
    float x = lo + (hi - lo) * float(i) / float(n);
    double err = bound(x, mine(x), ref(double(x)));
    if (err > worst) { worst = err; worst_x = x; }
  }
  EXPECT_LE(worst, 1.0) << name << ": worst at x=" << worst_x << " (error/bound " << worst << ")";
}

TEST(Math, ExpFamily) {
  auto exp_bound = [](float x, float got, double ref) { return ulps(got, ref) / (3.0 + 2.0 * std::fabs(x)); };
  sweep(-87.0f, 88.0f, 20000, math::exp, [](double x) { return std::exp(x); }, exp_bound, "exp");
  sweep(-125.0f, 127.0f, 20000, math::exp2, [](double x) { return std::exp2(x); }, exp_bound, "exp2");
  EXPECT_EQ(math::exp2(3.0f), 8.0f);
  EXPECT_EQ(math::exp(0.0f), 1.0f);
  EXPECT_TRUE(std::isinf(math::exp(100.0f)));
  EXPECT_EQ(math::exp(-200.0f), 0.0f);
}

TEST(Math, LogFamily) {
  // 3 ULP outside [0.5, 2], absolute 2^-21 inside.
  auto log_bound = [](float x, float got, double ref) {
    if (x >= 0.5f && x <= 2.0f) return std::fabs(double(got) - ref) / std::ldexp(1.0, -21);
    return ulps(got, ref) / 3.0;
  };
  sweep(1e-30f, 1e-20f, 5000, math::log, [](double x) { return std::log(x); }, log_bound, "log tiny");
  sweep(0.01f, 100.0f, 40000, math::log, [](double x) { return std::log(x); }, log_bound, "log");
  sweep(0.01f, 100.0f, 40000, math::log2, [](double x) { return std::log2(x); }, log_bound, "log2");
  sweep(1.0f, 3e38f, 40000, math::log2, [](double x) { return std::log2(x); }, log_bound, "log2 large");
  EXPECT_EQ(math::log2(8.0f), 3.0f);
  EXPECT_TRUE(std::isinf(math::log(0.0f)));
  EXPECT_TRUE(std::isnan(math::log(-1.0f)));
}

TEST(Math, Trigonometry) {
  auto abs_bound = [](float, float got, double ref) { return std::fabs(double(got) - ref) / std::ldexp(1.0, -11); };
  const float pi = 3.14159265f;
  sweep(-pi, pi, 40000, math::sin, [](double x) { return std::sin(x); }, abs_bound, "sin");
  sweep(-pi, pi, 40000, math::cos, [](double x) { return std::cos(x); }, abs_bound, "cos");
  // Outside [-pi, pi] the spec sets no bound; Mosaic stays close anyway.
  sweep(-1000.0f, 1000.0f, 40000, math::sin, [](double x) { return std::sin(x); }, abs_bound, "sin wide");
  auto tan_bound = [](float, float got, double ref) { return std::fabs(double(got) - ref) / (1e-5 * (1 + std::fabs(ref))); };
  sweep(-1.4f, 1.4f, 20000, math::tan, [](double x) { return std::tan(x); }, tan_bound, "tan");
  auto ulp4096 = [](float, float got, double ref) { return ulps(got, ref) / 4096.0; };
  sweep(-1.0f, 1.0f, 20000, math::asin, [](double x) { return std::asin(x); }, ulp4096, "asin");
  sweep(-1.0f, 1.0f, 20000, math::acos, [](double x) { return std::acos(x); }, ulp4096, "acos");
  sweep(-100.0f, 100.0f, 40000, math::atan, [](double x) { return std::atan(x); }, ulp4096, "atan");
  for (float y = -3.0f; y <= 3.0f; y += 0.37f)
    for (float x = -3.0f; x <= 3.0f; x += 0.41f)
      EXPECT_LE(ulps(math::atan2(y, x), std::atan2(double(y), double(x))), 4096.0) << y << "," << x;
}

TEST(Math, HyperbolicAndPow) {
  auto rel = [](float, float got, double ref) { return std::fabs(double(got) - ref) / (4e-6 * std::fabs(ref) + 1e-6); };
  sweep(-10.0f, 10.0f, 20000, math::sinh, [](double x) { return std::sinh(x); }, rel, "sinh");
  sweep(-10.0f, 10.0f, 20000, math::cosh, [](double x) { return std::cosh(x); }, rel, "cosh");
  sweep(-10.0f, 10.0f, 20000, math::tanh, [](double x) { return std::tanh(x); }, rel, "tanh");
  sweep(-10.0f, 10.0f, 20000, math::asinh, [](double x) { return std::asinh(x); }, rel, "asinh");
  sweep(1.0f, 100.0f, 20000, math::acosh, [](double x) { return std::acosh(x); }, rel, "acosh");
  sweep(-0.99f, 0.99f, 20000, math::atanh, [](double x) { return std::atanh(x); }, rel, "atanh");
  auto pow_rel = [](float x, float got, double ref) {
    // Inherited from exp2(y * log2(x)) with y = 2.5: exp2's bound at that argument.
    double t = 2.5 * std::log2(double(x));
    return ulps(got, ref) / (3.0 + 2.0 * std::fabs(t) + 8.0);
  };
  sweep(0.01f, 1000.0f, 20000, [](float x) { return math::pow(x, 2.5f); }, [](double x) { return std::pow(x, 2.5); }, pow_rel, "pow");
}

TEST(Math, SweepsDetectInaccurateFunctions) {
  // The checks above can fail: an error of 1e-3 breaks sin's bound, 8 ULP breaks log's.
  auto abs_bound = [](float, float got, double ref) { return std::fabs(double(got) - ref) / std::ldexp(1.0, -11); };
  EXPECT_NONFATAL_FAILURE(sweep(-3.0f, 3.0f, 1000, [](float x) { return math::sin(x) + 1e-3f; },
                                [](double x) { return std::sin(x); }, abs_bound, "bad sin"),
                          "bad sin");
  auto log_bound = [](float, float got, double ref) { return ulps(got, ref) / 3.0; };
  EXPECT_NONFATAL_FAILURE(sweep(3.0f, 100.0f, 1000, [](float x) { return math::log(x) * (1.0f + 1e-6f); },
                                [](double x) { return std::log(x); }, log_bound, "bad log"),
                          "bad log");
}

TEST(Math, RoundingAndHalf) {
  for (float x = -10.0f; x <= 10.0f; x += 0.125f) {
    EXPECT_EQ(math::floor(x), std::floor(x));
    EXPECT_EQ(math::ceil(x), std::ceil(x));
    EXPECT_EQ(math::trunc(x), std::trunc(x));
    EXPECT_EQ(math::round_even(x), std::nearbyint(x));
    EXPECT_EQ(math::round_away(x), std::round(x));
  }
  EXPECT_EQ(bits(math::ceil(-0.5f)), bits(-0.0f));
  for (uint32_t h = 0; h < 0x10000; ++h) {
    float f = math::half_to_float(static_cast<uint16_t>(h));
    if (std::isnan(f)) continue;
    EXPECT_EQ(math::float_to_half(f), h) << h;  // exact round trip for every half
  }
  EXPECT_EQ(math::float_to_half(1.0f + 1.0f / 4096.0f), 0x3c00);  // tie rounds to even
  EXPECT_EQ(math::float_to_half(70000.0f), 0x7c00);
  EXPECT_EQ(math::frexp_exponent(8.0f), 4);
  EXPECT_EQ(math::frexp_mantissa(8.0f), 0.5f);
  EXPECT_EQ(math::ldexp(0.75f, 3), 6.0f);
}

}  // namespace
}  // namespace mosaic::test
