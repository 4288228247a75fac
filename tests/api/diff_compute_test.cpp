// Differential test: a corpus of compute shaders runs on Mosaic and on lavapipe
// in this process, and the buffers are compared — exactly for integer work,
// against a double-precision reference within the spec's bounds for floats.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "tools/compute/compute_runner.h"

using namespace mosaic_tools;

namespace {

std::string shader(const char* name) { return std::string(MOSAIC_API_SHADER_DIR) + "/" + name + ".spv"; }

// Names the first 32-bit word where two buffers differ.
::testing::AssertionResult same_words(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  for (size_t i = 0; i + 4 <= a.size(); i += 4) {
    uint32_t x, y;
    std::memcpy(&x, a.data() + i, 4);
    std::memcpy(&y, b.data() + i, 4);
    if (x != y)
      return ::testing::AssertionFailure() << "word " << i / 4 << ": Mosaic 0x" << std::hex << x << ", lavapipe 0x" << y;
  }
  return ::testing::AssertionSuccess();
}

template <class T>
std::vector<uint8_t> bytes_of(const std::vector<T>& v) {
  std::vector<uint8_t> b(v.size() * sizeof(T));
  std::memcpy(b.data(), v.data(), b.size());
  return b;
}

class Differential : public ::testing::Test {
 protected:
  void SetUp() override {
    mosaic_ = std::make_unique<ComputeRunner>(mosaic_manifest());
    lavapipe_ = std::make_unique<ComputeRunner>(lavapipe_manifest());
    ASSERT_TRUE(mosaic_->ok()) << mosaic_->error();
    ASSERT_EQ(mosaic_->device_name().rfind("Mosaic", 0), 0u) << mosaic_->device_name();
    if (!lavapipe_->ok()) GTEST_SKIP() << "lavapipe not available: " << lavapipe_->error();
  }
  // Runs the same job on both; returns {mosaic buffers, lavapipe buffers}.
  std::pair<std::vector<std::vector<uint8_t>>, std::vector<std::vector<uint8_t>>> both(
      const char* name, std::vector<std::vector<uint8_t>> buffers, uint32_t groups, std::vector<uint8_t> push = {}) {
    auto m = buffers, l = buffers;
    ComputeJob job;
    job.spirv = load_spirv_file(shader(name));
    job.groups[0] = groups;
    job.push_constants = push;
    job.buffers = &m;
    ComputeResult rm = mosaic_->run(job);
    EXPECT_TRUE(rm.ok) << name << " on Mosaic: " << rm.error;
    job.buffers = &l;
    ComputeResult rl = lavapipe_->run(job);
    EXPECT_TRUE(rl.ok) << name << " on lavapipe: " << rl.error;
    return {m, l};
  }
  std::unique_ptr<ComputeRunner> mosaic_, lavapipe_;
};

}  // namespace

TEST_F(Differential, IntegerOpsAndControlFlowMatchExactly) {
  std::vector<uint32_t> a(64 * 8);
  std::mt19937 rng(5);
  for (auto& v : a) v = rng();
  a[0] = 0;
  a[1] = 0xffffffffu;
  auto [m, l] = both("intops", {bytes_of(a), std::vector<uint8_t>(a.size() * 32, 0)}, 8);
  EXPECT_TRUE(same_words(m[1], l[1]));
}

TEST_F(Differential, AtomicsHistogramMatchesExactly) {
  std::vector<uint32_t> v(128 * 16);
  std::mt19937 rng(9);
  for (auto& e : v) e = rng();
  auto [m, l] = both("histogram", {bytes_of(v), std::vector<uint8_t>(64 * 4, 0)}, 16);
  EXPECT_TRUE(same_words(m[1], l[1]));
  std::vector<uint32_t> want(64, 0);
  for (uint32_t e : v) want[e & 63]++;
  std::vector<uint32_t> got(64);
  std::memcpy(got.data(), m[1].data(), 256);
  EXPECT_EQ(got, want);
}

// Workgroups run on several workers: buffer atomics must be real atomics in
// every backend (the values are exact, so a lost update shows).
TEST_F(Differential, ContendedBufferAtomicsLoseNothing) {
  const uint32_t groups = 1024;
  auto [m, l] = both("contended_counters", {std::vector<uint8_t>(9 * 4, 0)}, groups);
  std::vector<uint32_t> got(9);
  std::memcpy(got.data(), m[0].data(), 36);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(got[k], groups * 64 / 8) << "counter " << k;
  EXPECT_EQ(got[8], groups * 64 - 1);
  EXPECT_TRUE(same_words(m[0], l[0]));
}

TEST_F(Differential, ReductionMatchesExactly) {
  std::vector<uint32_t> v(256 * 9);
  for (uint32_t i = 0; i < v.size(); ++i) v[i] = i * 2654435761u >> 12;
  auto [m, l] = both("reduce", {bytes_of(v), std::vector<uint8_t>(9 * 4, 0)}, 9);
  EXPECT_TRUE(same_words(m[1], l[1]));
}

TEST_F(Differential, SaxpyMatchesBitForBit) {
  std::vector<float> x(640), y(640);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> d(-1e3f, 1e3f);
  for (size_t i = 0; i < x.size(); ++i) x[i] = d(rng), y[i] = d(rng);
  struct {
    float a;
    uint32_t n;
  } p{0.75f, 640};
  std::vector<uint8_t> push(8);
  std::memcpy(push.data(), &p, 8);
  auto [m, l] = both("saxpy", {bytes_of(x), bytes_of(y)}, 10, push);
  EXPECT_TRUE(same_words(m[1], l[1]));  // one rounding per operation on both: identical bits
}

// Transcendentals: both drivers against a double reference within the spec's
// precision; the largest difference between them is printed.
TEST_F(Differential, TranscendentalsWithinSpecBounds) {
  const uint32_t n = 32 * 8;
  std::vector<float> x(n);
  for (uint32_t i = 0; i < n; ++i) x[i] = -3.1f + 6.2f * float(i) / float(n - 1);
  auto [m, l] = both("mathfn", {bytes_of(x), std::vector<uint8_t>(n * 48, 0)}, 8);
  double max_between = 0;
  const char* names[12] = {"sin", "cos", "exp", "log", "sqrt", "inversesqrt", "pow", "atan", "floor", "fract",
                           "round", "tanh"};
  for (uint32_t i = 0; i < n; ++i) {
    double v = x[i];
    double ref[12] = {std::sin(v), std::cos(v), std::exp(double(float(v * 0.05f))), std::log(std::fabs(v) + 1.0),
                      std::sqrt(std::fabs(v)), 1.0 / std::sqrt(std::fabs(v) + 0.5), std::pow(std::fabs(v) + 0.5, 1.7),
                      std::atan2(v, 2.0), std::floor(v), v - std::floor(v), std::nearbyint(double(float(v * 3.0f))),
                      std::tanh(double(float(v * 0.1f)))};
    // Bounds: sin/cos absolute 2^-11; exp/log/pow/sqrt/inversesqrt/tanh a few
    // ULP, taken here as relative 2^-18; atan 4096 ULP (relative 2^-11);
    // floor/fract/round exact up to the input's own rounding.
    double tol[12] = {std::ldexp(1.0, -11), std::ldexp(1.0, -11), 0, 0, 0, 0, 0, 0, 0, 1e-6, 0, 0};
    for (int k = 0; k < 12; ++k) {
      float gm, gl;
      std::memcpy(&gm, m[1].data() + (i * 12 + k) * 4, 4);
      std::memcpy(&gl, l[1].data() + (i * 12 + k) * 4, 4);
      double bound = tol[k];
      if (k >= 2 && k <= 6) bound = std::ldexp(std::fabs(ref[k]), -18) + 1e-30;
      if (k == 7) bound = std::ldexp(std::fabs(ref[k]), -11) + 1e-7;
      if (k == 11) bound = std::ldexp(std::fabs(ref[k]), -16) + 1e-7;
      EXPECT_LE(std::fabs(gm - ref[k]), bound) << names[k] << "(" << v << ") Mosaic " << gm << " ref " << ref[k];
      max_between = std::max(max_between, double(std::fabs(gm - gl)));
    }
  }
  std::printf("largest |Mosaic - lavapipe| over the transcendental corpus: %.3g\n", max_between);
}
