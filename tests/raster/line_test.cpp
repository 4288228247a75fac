// Line rasterization modes against expectations computed here, not from the
// renderer: rectangular lines against the rectangle's own inside test (every
// sample position, 1x and 4x), Bresenham lines against the spec's
// diamond-exit rule (written here as a Liang-Barsky clip of the perturbed
// segment against the open diamond, with a concrete eps = 2^-20 pixel, in
// exact integers), default lines (strictLines) against rectangular ones, and
// the interpolated t = (p - a).(b - a) / |b - a|^2 of every mode.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

constexpr uint32_t kSize = 64;

struct Seg {
  double ax, ay, bx, by;
};

// Exactly representable end points (multiples of 1/256 pixel) at many angles:
// axis-aligned on centres and on pixel borders, 45 degrees both ways, slopes
// 1/2 and 2 from centres (ties at every other pixel), sub-pixel ends, a
// segment shorter than a pixel, and seeded random ones.
std::vector<Seg> segments() {
  std::vector<Seg> s = {
      {8.5, 8.5, 40.5, 8.5},      {40, 20, 8, 20},          {10.5, 4.5, 10.5, 50.5}, {20, 50, 20, 4},
      {4.5, 4.5, 40.5, 40.5},     {40.5, 4.5, 4.5, 40.5},   {3.25, 10.75, 57.125, 31.5},
      {60.30078125, 50.1015625, 2.69921875, 13.8984375},  {30.5, 2.5, 38.5, 60.5},
      {5.5, 5.5, 61.5, 33.5},     {33.5, 60.5, 5.5, 4.5},   {12.0, 12.0, 12.75, 12.25},
      {2, 62, 62, 2},             {7.75, 30.25, 7.25, 40.75}};
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> c(2 * 256, 62 * 256);
  for (int i = 0; i < 24; ++i) s.push_back({c(rng) / 256.0, c(rng) / 256.0, c(rng) / 256.0, c(rng) / 256.0});
  return s;
}

// Per-sample hit counts of one line drawn in `mode` and `width`.
std::vector<float> draw_line(ThreadPool& pool, const Seg& l, LineMode mode, float width, uint32_t samples) {
  TestDraw d(kSize, kSize);
  d.state.topology = Topology::LineList;
  d.state.line.mode = mode;
  d.state.line.width = width;
  d.add(l.ax, l.ay, 0.5f, 1);
  d.add(l.bx, l.by, 0.5f, 1);
  d.fs.kind = TestStage::kConstant;
  d.fs.color[0] = fbits(1.0f);
  d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One,
                                     BlendFactor::One, BlendOp::Add, 0xf};
  TestTarget t(fmt::R32_SFLOAT, kSize, kSize, 0, false, samples);
  t.rt.color[0].load = LoadOp::Clear;
  render(pool, t, {&d});
  std::vector<float> r;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x)
      for (uint32_t s = 0; s < samples; ++s) r.push_back(t.f32(x, y, s));
  return r;
}

// The spec's standard sample locations.
void sample_position(uint32_t samples, uint32_t s, double& ox, double& oy) {
  static const double k4[4][2] = {{0.375, 0.125}, {0.875, 0.375}, {0.125, 0.625}, {0.625, 0.875}};
  ox = samples == 1 ? 0.5 : k4[s][0];
  oy = samples == 1 ? 0.5 : k4[s][1];
}

// Inside (1), outside (0), or within `m` of the boundary (-1: not compared,
// the renderer snaps the corners to 1/256 pixel).
int classify(double u, double lo, double hi, double m) {
  if (u > lo + m && u < hi - m) return 1;
  if (u < lo - m || u > hi + m) return 0;
  return -1;
}

TEST(Lines, RectangularCoverageIsTheRectangle) {
  ThreadPool pool(2);
  size_t compared = 0, inside = 0;
  for (uint32_t samples : {1u, 4u})
    for (float w : {1.0f, 2.5f, 7.0f})
      for (const Seg& l : segments()) {
        std::vector<float> got = draw_line(pool, l, LineMode::Rectangular, w, samples);
        const double dx = l.bx - l.ax, dy = l.by - l.ay, len = std::sqrt(dx * dx + dy * dy);
        for (uint32_t y = 0; y < kSize; ++y)
          for (uint32_t x = 0; x < kSize; ++x)
            for (uint32_t s = 0; s < samples; ++s) {
              double ox, oy;
              sample_position(samples, s, ox, oy);
              const double px = x + ox - l.ax, py = y + oy - l.ay;
              const double along = (px * dx + py * dy) / len, across = (dx * py - dy * px) / len;
              const int a = classify(along, 0, len, 0.01), c = classify(across, -w / 2.0, w / 2.0, 0.01);
              const int want = a == 0 || c == 0 ? 0 : a == 1 && c == 1 ? 1 : -1;
              if (want < 0) continue;
              ++compared;
              inside += want;
              ASSERT_EQ(got[(y * kSize + x) * samples + s], float(want))
                  << "line " << l.ax << "," << l.ay << " -> " << l.bx << "," << l.by << " width " << w << " pixel "
                  << x << "," << y << " sample " << s << " of " << samples;
            }
      }
  EXPECT_GT(inside, 10000u);
  EXPECT_GT(compared, 38u * 2 * 3 * 4096 * 9 / 10);
}

// strictLines: default lines are the rectangular ones, sample for sample.
TEST(Lines, DefaultLinesAreRectangular) {
  ThreadPool pool(2);
  for (uint32_t samples : {1u, 4u})
    for (float w : {1.0f, 2.5f, 7.0f})
      for (const Seg& l : segments())
        ASSERT_EQ(draw_line(pool, l, LineMode::Default, w, samples), draw_line(pool, l, LineMode::Rectangular, w, samples))
            << "line " << l.ax << "," << l.ay << " -> " << l.bx << "," << l.by << " width " << w;
}

// The diamond-exit rule for fragment (px, py) and the segment a -> b, both
// moved by -(eps, eps^2), eps = 2^-20 pixel, in units of 2^-40 pixel: the
// segment meets the open diamond |x - xc| + |y - yc| < 1/2 and b does not lie
// in it. The segment's part inside the four open half-planes of the diamond is
// an open interval of its parameter t (Liang-Barsky), compared as fractions.
bool diamond_exit(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t px, int64_t py) {
  constexpr int64_t kUnit = int64_t(1) << 32;  // 1/256 pixel in 2^-40 pixel
  constexpr int64_t kEps = int64_t(1) << 20, kEps2 = 1, kHalf = int64_t(1) << 39;
  const int64_t Ax = ax * kUnit - kEps, Ay = ay * kUnit - kEps2, Bx = bx * kUnit - kEps, By = by * kUnit - kEps2;
  const int64_t cx = (2 * px + 1) * kHalf, cy = (2 * py + 1) * kHalf;
  if (std::llabs(Bx - cx) + std::llabs(By - cy) < kHalf) return false;
  // t > lo (open, or 0 closed) and t < hi (open, or 1 closed); fractions n / d with d > 0.
  __int128 lo_n = 0, lo_d = 1, hi_n = 1, hi_d = 1;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      // sx (x - cx) + sy (y - cy) < 1/2 at A + t (B - A): t k < r.
      const __int128 k = __int128(sx) * (Bx - Ax) + __int128(sy) * (By - Ay);
      const __int128 r = kHalf - (__int128(sx) * (Ax - cx) + __int128(sy) * (Ay - cy));
      if (k == 0) {
        if (r <= 0) return false;
      } else if (k > 0) {
        if (r * hi_d < hi_n * k) hi_n = r, hi_d = k;  // r / k < hi
      } else {
        if (-r * lo_d > lo_n * -k) lo_n = -r, lo_d = -k;  // r / k > lo
      }
    }
  return lo_n * hi_d < hi_n * lo_d;
}

// The spec's Bresenham fragments of width w (an integer): the segment moved
// by -(w - 1)/2 along the minor axis, each of its fragments repeated w times
// along the minor axis.
std::vector<float> bresenham_expected(const Seg& l, int w) {
  const int64_t ax = int64_t(l.ax * 256), ay = int64_t(l.ay * 256), bx = int64_t(l.bx * 256), by = int64_t(l.by * 256);
  const bool x_major = std::llabs(bx - ax) >= std::llabs(by - ay);
  const int64_t shift = (w - 1) * 128;
  std::vector<float> r(kSize * kSize, 0.0f);
  for (int64_t py = -8; py < int64_t(kSize) + 8; ++py)
    for (int64_t px = -8; px < int64_t(kSize) + 8; ++px) {
      const bool hit = x_major ? diamond_exit(ax, ay - shift, bx, by - shift, px, py)
                               : diamond_exit(ax - shift, ay, bx - shift, by, px, py);
      if (!hit) continue;
      for (int k = 0; k < w; ++k) {
        const int64_t x = x_major ? px : px + k, y = x_major ? py + k : py;
        if (x >= 0 && y >= 0 && x < int64_t(kSize) && y < int64_t(kSize)) r[y * kSize + x] += 1.0f;
      }
    }
  return r;
}

TEST(Lines, BresenhamIsTheDiamondExitRule) {
  ThreadPool pool(2);
  size_t fragments = 0;
  for (float w : {1.0f, 2.5f, 7.0f})
    for (const Seg& l : segments()) {
      const int wi = int(std::floor(w + 0.5f));
      std::vector<float> want = bresenham_expected(l, wi), got = draw_line(pool, l, LineMode::Bresenham, w, 1);
      for (uint32_t i = 0; i < kSize * kSize; ++i) {
        fragments += size_t(want[i]);
        ASSERT_EQ(got[i], want[i]) << "line " << l.ax << "," << l.ay << " -> " << l.bx << "," << l.by << " width "
                                   << w << " pixel " << i % kSize << "," << i / kSize;
      }
      // Multisampled: every sample of a Bresenham fragment is covered.
      std::vector<float> ms = draw_line(pool, l, LineMode::Bresenham, w, 4);
      for (uint32_t i = 0; i < kSize * kSize * 4; ++i) ASSERT_EQ(ms[i], want[i / 4]) << "4x, pixel " << i / 4;
    }
  EXPECT_GT(fragments, 5000u);
}

// One fragment per column of an x-major width-1 Bresenham line from centre to
// centre, the last one left out (half-open), as Bresenham's algorithm draws.
TEST(Lines, BresenhamFromCentreToCentreIsHalfOpen) {
  ThreadPool pool(1);
  std::vector<float> got = draw_line(pool, {4.5, 10.5, 20.5, 18.5}, LineMode::Bresenham, 1.0f, 1);
  float total = 0;
  for (float v : got) total += v;
  EXPECT_EQ(total, 16.0f);
  EXPECT_EQ(got[10 * kSize + 4], 1.0f);   // the first end point's pixel
  EXPECT_EQ(got[18 * kSize + 20], 0.0f);  // the last one's is not drawn
  for (uint32_t x = 4; x < 20; ++x) {
    float column = 0;
    for (uint32_t y = 0; y < kSize; ++y) column += got[y * kSize + x];
    EXPECT_EQ(column, 1.0f) << x;
  }
}

TEST(Lines, AttributesFollowTheProjectionOntoTheSegment) {
  ThreadPool pool(2);
  const Seg lines[] = {{6.5, 9.25, 55.75, 40.5}, {50.125, 4.5, 30.5, 58.25}, {8, 32, 56, 32}};
  for (LineMode mode : {LineMode::Default, LineMode::Rectangular, LineMode::Bresenham})
    for (const Seg& l : lines) {
      TestDraw d(kSize, kSize);
      d.state.topology = Topology::LineList;
      d.state.line.mode = mode;
      d.state.line.width = 7.0f;
      d.add(l.ax, l.ay, 0.25f, 1, 0.0f);
      d.add(l.bx, l.by, 0.75f, 1, 1.0f);
      TestTarget t(fmt::R32_SFLOAT, kSize, kSize);
      t.rt.color[0].load = LoadOp::Clear;
      t.rt.color[0].clear.f[0] = -100.0f;
      render(pool, t, {&d});
      const double dx = l.bx - l.ax, dy = l.by - l.ay;
      int drawn = 0;
      for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
          const float v = t.f32(x, y);
          if (v == -100.0f) continue;
          ++drawn;
          const double want = ((x + 0.5 - l.ax) * dx + (y + 0.5 - l.ay) * dy) / (dx * dx + dy * dy);
          ASSERT_NEAR(v, want, 1e-4) << "mode " << int(mode) << " pixel " << x << "," << y;
        }
      EXPECT_GT(drawn, 100) << int(mode);
    }
}

// Widths outside lineWidthRange are clamped to it; NaN gives the smallest.
TEST(Lines, WidthIsClampedToTheRange) {
  ThreadPool pool(1);
  const Seg l{3.25, 10.75, 57.125, 31.5};
  for (LineMode mode : {LineMode::Default, LineMode::Rectangular, LineMode::Bresenham}) {
    std::vector<float> one = draw_line(pool, l, mode, 1.0f, 1);
    EXPECT_EQ(draw_line(pool, l, mode, 0.25f, 1), one);
    EXPECT_EQ(draw_line(pool, l, mode, std::nanf(""), 1), one);
    EXPECT_EQ(draw_line(pool, l, mode, 1000.0f, 1), draw_line(pool, l, mode, kMaxLineWidth, 1));
  }
}

}  // namespace
}  // namespace mosaic::raster::test
