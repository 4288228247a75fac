// NaN and Inf where they can enter the pipeline: vertex positions (garbage
// triangles next to a valid one must not crash, hang or damage it) and
// fragment outputs written to normalized, float and half-float attachments
// (the spec's conversions: clamp for normalized formats, Inf kept by float
// formats, NaN stays NaN in float formats; NaN to a normalized format gives 0,
// as lavapipe and D3D do).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "raster/draw_harness.h"
#include "stress/seeds.h"

namespace mosaic::raster::test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

float garbage(std::mt19937_64& rng) {
  static const float kValues[] = {kNaN, kInf, -kInf, 1e30f, -1e30f, 0.0f, -0.0f, 1e-38f, 1e-45f, 3.4e38f};
  return kValues[rng() % (sizeof(kValues) / sizeof(kValues[0]))];
}

TEST(Stress, NonFiniteVerticesLeaveValidTrianglesIntact) {
  ThreadPool pool(2);
  int failures = 0;
  for (uint64_t seed : stress::seeds(4, 200)) {
    std::mt19937_64 rng(seed);
    TestTarget t(fmt::R32_SFLOAT, 64, 64);
    t.rt.color[0].load = LoadOp::Clear;
    TestDraw d(64, 64);
    d.fs.kind = TestStage::kConstant;
    d.fs.color[0] = fbits(1.0f);
    d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One,
                                       BlendFactor::One, BlendOp::Add, 0xf};
    // The valid triangle covers pixels 8..39 of the left half (x < 40 - y/2 + 4 roughly); garbage
    // triangles have one to three components of some vertex replaced by NaN, Inf, huge or zero values.
    d.add(8, 8, 0.5f, 1);
    d.add(40, 8, 0.5f, 1);
    d.add(8, 56, 0.5f, 1);
    for (int k = 0; k < 30; ++k) {
      float v[3][4];
      for (auto& p : v) {
        p[0] = float(stress::uniform(rng, -2, 2));
        p[1] = float(stress::uniform(rng, -2, 2));
        p[2] = float(stress::uniform(rng, 0, 1));
        p[3] = 1;
      }
      const int n = 1 + int(rng() % 3);
      for (int j = 0; j < n; ++j) v[rng() % 3][rng() % 4] = garbage(rng);
      for (auto& p : v) d.add_clip(p[0], p[1], p[2], p[3]);
    }
    render(pool, t, {&d});
    // Pixels well inside the valid triangle were hit at least once.
    int bad = 0;
    for (uint32_t y = 10; y < 50; ++y)
      for (uint32_t x = 10; x < 40; ++x) {
        const bool inside = (double(x) + 0.5 - 8) / 32 + (double(y) + 0.5 - 8) / 48 < 0.95;
        if (inside && !(t.f32(x, y) >= 1.0f)) ++bad;
      }
    if (bad && ++failures <= 5)
      ADD_FAILURE() << "seed " << seed << " (replay: MOSAIC_STRESS_SEED=" << seed << "): " << bad
                    << " pixels of the valid triangle missing";
  }
  EXPECT_EQ(failures, 0);
}

// One full-screen flat-shaded triangle whose colour is (NaN, +Inf, -Inf, 0.5).
TexelValue draw_special_colour(ThreadPool& pool, FormatId format, bool blend) {
  TestTarget t(format, 16, 16);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw d(16, 16);
  for (int c = 0; c < 4; ++c) d.state.interface.varyings[c].interpolation = Interpolation::Flat;
  if (blend)
    d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::Zero, BlendOp::Add, BlendFactor::One,
                                       BlendFactor::Zero, BlendOp::Add, 0xf};
  for (auto [x, y] : {std::pair{-8.0, -8.0}, {40.0, -8.0}, {-8.0, 40.0}}) d.add(x, y, 0.5f, 1, kNaN, kInf, -kInf, 0.5f);
  render(pool, t, {&d});
  return t.texel(5, 5);
}

TEST(Stress, NonFiniteFragmentOutputsConvertAsTheSpecSays) {
  ThreadPool pool(2);
  for (bool blend : {false, true}) {
    SCOPED_TRACE(blend ? "blending" : "no blending");
    TexelValue u = draw_special_colour(pool, fmt::R8G8B8A8_UNORM, blend);
    if (!blend) {
      EXPECT_EQ(u.f[0], 0.0f);  // NaN (with blending, NaN enters the clamp: unspecified)
    }
    EXPECT_EQ(u.f[1], 1.0f);              // +Inf clamps to 1
    EXPECT_EQ(u.f[2], 0.0f);              // -Inf clamps to 0
    EXPECT_NEAR(u.f[3], 0.5f, 1.0f / 255);
    TexelValue s = draw_special_colour(pool, fmt::R8G8B8A8_SNORM, blend);
    if (!blend) {
      EXPECT_EQ(s.f[0], 0.0f);
    }
    EXPECT_EQ(s.f[1], 1.0f);
    EXPECT_EQ(s.f[2], -1.0f);
    for (FormatId f : {fmt::R16G16B16A16_SFLOAT, fmt::R32G32B32A32_SFLOAT}) {
      TexelValue v = draw_special_colour(pool, f, blend);
      EXPECT_TRUE(std::isnan(v.f[0])) << v.f[0];
      EXPECT_EQ(v.f[1], kInf);
      EXPECT_EQ(v.f[2], -kInf);
      EXPECT_EQ(v.f[3], 0.5f);
    }
  }
}

}  // namespace
}  // namespace mosaic::raster::test
