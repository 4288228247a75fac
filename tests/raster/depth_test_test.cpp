// The depth test of the tile back end (raster/depth_quad.h, the hierarchical
// depth of raster/rasterize.cpp) against a per-sample model written here:
// random triangles over random stored depths, every compare op, D16 / X8D24 /
// D32F, 1 and 4 samples, early and late tests (also one sample per shading
// round) and depth-only draws. The model evaluates each sample on its own:
// exact edge functions with the top-left rule, depth z0 + l1 * dz1 + l2 * dz2 from the edge values (Mosaic's
// documented depth formula), the key as the attachment stores it, the compare.
// Depth buffers and colours must match bit for bit, so neither the 4-sample
// vector test nor block rejection may change a single sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

constexpr uint32_t kWidth = 80, kHeight = 72;  // partial tiles on the right and bottom
constexpr int kViewport = 128;                 // a power of two: positions stay exact

struct Tri {
  int32_t x[3], y[3];  // sub-pixels (1/256)
  float z[3];
};

// The standard sample locations (Vulkan "Multisampling"), in 1/256 pixel.
void sample_position(uint32_t samples, uint32_t s, int32_t& dx, int32_t& dy) {
  static const int32_t k4[4][2] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};
  dx = samples == 1 ? 128 : k4[s][0];
  dy = samples == 1 ? 128 : k4[s][1];
}

double key_scale(FormatId f) { return f == fmt::D16_UNORM ? 65535.0 : 16777215.0; }

// The stored value of depth z (clamped to the viewport's [0, 1]).
uint32_t depth_bits(FormatId f, float z) {
  if (f == fmt::D32_SFLOAT) {
    uint32_t u;
    std::memcpy(&u, &z, 4);
    return u;
  }
  if (!(z > 0.0f)) return 0;
  if (z >= 1.0f) return uint32_t(key_scale(f));
  return uint32_t(std::floor(double(z) * key_scale(f) + 0.5));
}
double depth_order(FormatId f, uint32_t bits) {  // comparable value of stored bits
  if (f != fmt::D32_SFLOAT) return double(bits);
  float z;
  std::memcpy(&z, &bits, 4);
  return z;
}
uint32_t load_bits(FormatId f, const uint8_t* p) {
  uint32_t v = 0;
  std::memcpy(&v, p, f == fmt::D16_UNORM ? 2 : 4);
  return f == fmt::X8_D24_UNORM_PACK32 ? v & 0xffffff : v;
}

bool passes(CompareOp op, double a, double b) {
  switch (op) {
    case CompareOp::Never: return false;
    case CompareOp::Less: return a < b;
    case CompareOp::Equal: return a == b;
    case CompareOp::LessOrEqual: return a <= b;
    case CompareOp::Greater: return a > b;
    case CompareOp::NotEqual: return a != b;
    case CompareOp::GreaterOrEqual: return a >= b;
    case CompareOp::Always: return true;
  }
  return false;
}

// What a sample of triangle `t` gets: false when uncovered, else its depth.
bool model_sample(const Tri& tri, int64_t px, int64_t py, float& z) {
  int64_t X[3], Y[3];
  float Z[3];
  for (int i = 0; i < 3; ++i) X[i] = tri.x[i], Y[i] = tri.y[i], Z[i] = tri.z[i];
  int64_t d = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  if (d == 0) return false;
  if (d < 0) {  // counter-clockwise in y-down: the edges are taken the other way round
    std::swap(X[1], X[2]);
    std::swap(Y[1], Y[2]);
    std::swap(Z[1], Z[2]);
    d = -d;
  }
  int64_t e[3];
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    const int64_t A = Y[a] - Y[b], B = X[b] - X[a];
    e[i] = A * (px - X[a]) + B * (py - Y[a]);
    const bool top_left = A > 0 || (A == 0 && B > 0);
    if (e[i] < (top_left ? 0 : 1)) return false;
  }
  const float inv = float(1.0 / double(d));
  const float l1 = float(e[1]) * inv, l2 = float(e[2]) * inv;
  const float dz1 = float(double(Z[1]) - double(Z[0])), dz2 = float(double(Z[2]) - double(Z[0]));
  z = std::clamp(Z[0] + l1 * dz1 + l2 * dz2, 0.0f, 1.0f);
  return true;
}

// kLatePerSample: late tests one sample per shading round (sample shading).
enum class Mode { kEarly, kLate, kLatePerSample, kDepthOnly };

struct Case {
  FormatId format;
  uint32_t samples;
  Mode mode;
  uint32_t seed;
};

void run_case(ThreadPool& pool, const Case& c) {
  SCOPED_TRACE(testing::Message() << "format " << c.format << " samples " << c.samples << " mode " << int(c.mode)
                                  << " seed " << c.seed);
  std::mt19937 rng(c.seed);
  const FormatId f = c.format;
  const uint32_t S = c.samples;
  TestTarget t(fmt::R32_UINT, kWidth, kHeight, f, false, S);
  t.rt.color[0].load = LoadOp::Load;
  t.rt.depth.load = LoadOp::Load;
  // Random stored depths (a few pixels at exactly 0 or 1); random X8 bits.
  std::vector<uint32_t> model(size_t(kWidth) * kHeight * S), color(model.size(), 0);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (uint32_t y = 0; y < kHeight; ++y)
    for (uint32_t x = 0; x < kWidth; ++x)
      for (uint32_t s = 0; s < S; ++s) {
        const uint32_t r = rng() % 16;
        const float z = r == 0 ? 0.0f : r == 1 ? 1.0f : unit(rng);
        uint32_t bits = depth_bits(f, z), raw = bits;
        if (f == fmt::X8_D24_UNORM_PACK32) raw |= rng() & 0xff000000u;
        std::memcpy(t.depth->at(x, y, 0, 0, s), &raw, f == fmt::D16_UNORM ? 2 : 4);
        model[(size_t(y) * kWidth + x) * S + s] = bits;
        std::memset(t.color->at(x, y, 0, 0, s), 0, 4);
      }

  std::vector<std::unique_ptr<TestDraw>> draws;
  std::vector<Tri> tris;
  std::vector<TestDraw*> order;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    auto d = std::make_unique<TestDraw>(kViewport, kViewport);
    d->state.scissors[0] = Rect{0, 0, kWidth, kHeight};
    d->state.depth_test = true;
    d->state.depth_write = rng() % 4 != 0;
    d->state.depth_compare = CompareOp(rng() % 8);
    d->fs.kind = TestStage::kConstant;
    d->fs.color[0] = uint32_t(i + 1);
    if (c.mode == Mode::kLate || c.mode == Mode::kLatePerSample)
      d->state.interface.fragment_discards = true;  // (kills nothing)
    if (c.mode == Mode::kLatePerSample) {
      d->state.sample_shading_enable = true;
      d->state.min_sample_shading = 1.0f;
    }
    if (c.mode == Mode::kDepthOnly) d->state.interface.color_outputs = 0;
    Tri tri;
    const uint32_t kind = rng() % 4;  // 0: flat, 1: flat at 0 or 1, else sloped
    const float zf = kind == 1 ? float(rng() % 2) : unit(rng);
    for (int v = 0; v < 3; ++v) {
      tri.x[v] = int32_t(rng() % ((kWidth + 32) * 256)) - 16 * 256;
      tri.y[v] = int32_t(rng() % ((kHeight + 32) * 256)) - 16 * 256;
      tri.z[v] = kind <= 1 ? zf : unit(rng);
      d->add(tri.x[v] / 256.0, tri.y[v] / 256.0, tri.z[v], 1);
    }
    tris.push_back(tri);
    order.push_back(d.get());
    draws.push_back(std::move(d));
  }
  render(pool, t, order);

  for (int i = 0; i < n; ++i) {
    const DrawState& st = draws[size_t(i)]->state;
    for (uint32_t y = 0; y < kHeight; ++y)
      for (uint32_t x = 0; x < kWidth; ++x)
        for (uint32_t s = 0; s < S; ++s) {
          int32_t dx, dy;
          sample_position(S, s, dx, dy);
          float z;
          if (!model_sample(tris[size_t(i)], int64_t(x) * 256 + dx, int64_t(y) * 256 + dy, z)) continue;
          uint32_t& stored = model[(size_t(y) * kWidth + x) * S + s];
          const uint32_t key = depth_bits(f, z);
          if (!passes(st.depth_compare, depth_order(f, key), depth_order(f, stored))) continue;
          if (st.depth_write) stored = key;
          if (c.mode != Mode::kDepthOnly) color[(size_t(y) * kWidth + x) * S + s] = uint32_t(i + 1);
        }
  }
  int bad = 0;
  for (uint32_t y = 0; y < kHeight; ++y)
    for (uint32_t x = 0; x < kWidth; ++x)
      for (uint32_t s = 0; s < S; ++s) {
        const size_t k = (size_t(y) * kWidth + x) * S + s;
        const uint32_t got = load_bits(f, t.depth->at(x, y, 0, 0, s)), col = t.u32(x, y, s);
        if ((got != model[k] || col != color[k]) && ++bad <= 5)
          ADD_FAILURE() << "pixel " << x << "," << y << " sample " << s << ": depth " << got << " expected "
                        << model[k] << ", colour " << col << " expected " << color[k];
      }
  EXPECT_EQ(bad, 0);
}

TEST(DepthTest, RandomTrianglesMatchPerSampleModel) {
  ThreadPool pool(2);
  uint32_t seed = 1;
  for (FormatId f : {fmt::D16_UNORM, fmt::X8_D24_UNORM_PACK32, fmt::D32_SFLOAT})
    for (uint32_t samples : {1u, 4u})
      for (Mode m : {Mode::kEarly, Mode::kLate, Mode::kLatePerSample, Mode::kDepthOnly})
        for (int k = 0; k < 3; ++k) run_case(pool, Case{f, samples, m, seed++});
}

// A sloped triangle whose depth range straddles a wall's depth but lies
// behind it in the right half: the blocks there are rejected from the plane's
// bounds over each block (the triangle's own range could not reject them),
// and the image is what the depth test gives per sample.
TEST(DepthTest, BlocksBehindAWallAreRejectedByTheirPlaneBounds) {
  ThreadPool pool(1);
  for (FormatId f : {fmt::D16_UNORM, fmt::D32_SFLOAT})
    for (uint32_t samples : {1u, 4u}) {
      TestTarget t(fmt::R32_UINT, 128, 128, f, false, samples);
      t.rt.color[0].load = LoadOp::Clear;
      t.rt.clear_depth = 1.0f;
      TestDraw wall(128, 128), slope(128, 128);
      for (TestDraw* d : {&wall, &slope}) {
        d->state.depth_test = true;
        d->state.depth_write = true;
        d->state.depth_compare = CompareOp::Less;
        d->fs.kind = TestStage::kConstant;
      }
      wall.fs.color[0] = 1;
      slope.fs.color[0] = 2;
      // The wall: the right half at depth 0.4.
      for (auto [x, y] : {std::pair{64, 0}, {128, 0}, {64, 128}, {128, 0}, {128, 128}, {64, 128}}) wall.add(x, y, 0.4f, 1);
      // The slope: depth 0.3 + 0.3 x / 128 over the whole target (0.3 to 0.6,
      // 0.9 at its far corner), at least 0.45 behind the wall.
      for (auto [x, y] : {std::pair{0, 0}, {256, 0}, {0, 256}}) slope.add(x, y, 0.3f + 0.3f * float(x) / 128.0f, 1);
      RenderStats st = render(pool, t, {&wall, &slope});
      // The wall's blocks are exact once written; the slope's 8 x 16 blocks behind it are all rejected.
      EXPECT_EQ(st.blocks_depth_rejected, 8u * 16u) << "samples " << samples;
      for (uint32_t y = 0; y < 128; ++y)
        for (uint32_t x = 0; x < 128; ++x)
          for (uint32_t s = 0; s < samples; ++s) ASSERT_EQ(t.u32(x, y, s), x < 64 ? 2u : 1u) << x << "," << y;
    }
}

}  // namespace
}  // namespace mosaic::raster::test
