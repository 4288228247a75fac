// Exact coverage: random triangles (tiny, sub-pixel, slivers, huge, the 16384
// viewport) against an independent __int128 evaluation of the edge functions
// on the snapped vertices with the top-left rule; and watertightness of
// closed meshes drawn with additive blending.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

using i128 = __int128;

// Is sample (sx, sy) (1/256 pixel units) covered by triangle (X, Y)?
bool ref_covered(const int64_t X[3], const int64_t Y[3], int64_t sx, int64_t sy) {
  i128 d = i128(X[1] - X[0]) * (Y[2] - Y[0]) - i128(Y[1] - Y[0]) * (X[2] - X[0]);
  if (d == 0) return false;
  int idx[3] = {0, 1, 2};
  if (d < 0) std::swap(idx[1], idx[2]);
  for (int e = 0; e < 3; ++e) {
    int a = idx[e], b = idx[(e + 1) % 3];
    i128 v = i128(X[b] - X[a]) * (sy - Y[a]) - i128(Y[b] - Y[a]) * (sx - X[a]);
    if (v > 0) continue;
    if (v < 0) return false;
    // On the edge: owned when the interior lies to its right (a left edge)
    // or below a horizontal edge (a top edge). Gradient of v: (-(dy), dx).
    int64_t gx = -(Y[b] - Y[a]), gy = X[b] - X[a];
    if (!(gx > 0 || (gx == 0 && gy > 0))) return false;
  }
  return true;
}

struct Case {
  int64_t X[3], Y[3];
};

Case random_case(std::mt19937& rng, int kind, int64_t size) {
  Case c;
  auto U = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  int64_t full = size * 256;
  switch (kind) {
    case 0: {  // tiny / sub-pixel
      int64_t cx = U(0, full), cy = U(0, full);
      for (int i = 0; i < 3; ++i) { c.X[i] = cx + U(-300, 300); c.Y[i] = cy + U(-300, 300); }
      break;
    }
    case 1:  // medium
      for (int i = 0; i < 3; ++i) { c.X[i] = U(-full / 4, full + full / 4); c.Y[i] = U(-full / 4, full + full / 4); }
      break;
    case 2: {  // sliver
      int64_t x0 = U(0, full), y0 = U(0, full), x1 = U(0, full), y1 = U(0, full);
      c.X[0] = x0; c.Y[0] = y0; c.X[1] = x1; c.Y[1] = y1;
      c.X[2] = (x0 + x1) / 2 + U(-200, 200); c.Y[2] = (y0 + y1) / 2 + U(-200, 200);
      break;
    }
    case 3:  // huge (beyond the viewport on all sides)
      for (int i = 0; i < 3; ++i) { c.X[i] = U(-16 * full, 16 * full); c.Y[i] = U(-16 * full, 16 * full); }
      break;
    default: {  // axis-aligned edges on pixel-centre lines (top-left ties)
      int64_t x0 = U(0, size) * 256 + 128, y0 = U(0, size) * 256 + 128, w = U(1, 20) * 256, h = U(1, 20) * 256;
      c.X[0] = x0; c.Y[0] = y0; c.X[1] = x0 + w; c.Y[1] = y0; c.X[2] = x0; c.Y[2] = y0 + h;
      if (U(0, 1)) std::swap(c.X[1], c.X[2]), std::swap(c.Y[1], c.Y[2]);
      break;
    }
  }
  return c;
}

// Draws one triangle writing 1 into an R32_UINT target, compares every sample.
int64_t check_triangle(ThreadPool& pool, const Case& c, uint32_t vw, uint32_t vh, uint32_t iw, uint32_t ih,
                       uint32_t samples) {
  TestTarget t(fmt::R32_UINT, iw, ih, 0, false, samples);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw d(vw, vh);
  d.fs.kind = TestStage::kConstant;
  d.fs.color[0] = 1;
  d.state.scissors[0] = Rect{0, 0, iw, ih};
  for (int i = 0; i < 3; ++i) d.add(double(c.X[i]) / 256.0, double(c.Y[i]) / 256.0, 0.5f, 1.0f);
  render(pool, t, {&d});
  static const int64_t off1[1][2] = {{128, 128}};
  static const int64_t off4[4][2] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};
  int64_t mismatches = 0;
  for (uint32_t y = 0; y < ih; ++y)
    for (uint32_t x = 0; x < iw; ++x)
      for (uint32_t s = 0; s < samples; ++s) {
        const int64_t* o = samples == 1 ? off1[0] : off4[s];
        bool want = ref_covered(c.X, c.Y, int64_t(x) * 256 + o[0], int64_t(y) * 256 + o[1]);
        bool got = t.u32(x, y, s) == 1;
        if (want != got) ++mismatches;
      }
  return mismatches;
}

TEST(Coverage, RandomTrianglesMatchExactEvaluation) {
  ThreadPool pool(2);
  std::mt19937 rng(1234);
  int64_t bad = 0, cases = 0;
  for (int kind = 0; kind < 5; ++kind)
    for (int i = 0; i < 40; ++i) {
      Case c = random_case(rng, kind, 128);
      int64_t m = check_triangle(pool, c, 128, 128, 128, 128, 1);
      if (m) ADD_FAILURE() << "kind " << kind << " case " << i << ": " << m << " mismatched pixels";
      bad += m;
      ++cases;
    }
  std::printf("exact coverage: %lld triangles, %lld mismatched pixels\n", (long long)cases, (long long)bad);
  EXPECT_EQ(bad, 0);
}

TEST(Coverage, MultisampleCoverageMatchesExactEvaluation) {
  ThreadPool pool(2);
  std::mt19937 rng(99);
  for (int kind = 0; kind < 5; ++kind)
    for (int i = 0; i < 10; ++i) {
      Case c = random_case(rng, kind, 64);
      EXPECT_EQ(check_triangle(pool, c, 64, 64, 64, 64, 4), 0) << "kind " << kind << " case " << i;
    }
}

TEST(Coverage, LargestViewport) {
  // A 16384 x 16384 viewport over an image strip: big triangles across it.
  ThreadPool pool(2);
  std::mt19937 rng(7);
  for (int i = 0; i < 6; ++i) {
    Case c;
    auto U = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
    for (int k = 0; k < 3; ++k) { c.X[k] = U(0, 16384 * 256); c.Y[k] = U(-40 * 256, 48 * 256); }
    EXPECT_EQ(check_triangle(pool, c, 16384, 16384, 2048, 8, 1), 0) << "case " << i;
  }
}

// Additive blending of 1.0 into R32_SFLOAT: every pixel of a closed mesh is hit once.
void expect_watertight(ThreadPool& pool, TestDraw& d, uint32_t w, uint32_t h, uint32_t x0, uint32_t y0, uint32_t x1,
                       uint32_t y1) {
  TestTarget t(fmt::R32_SFLOAT, w, h);
  t.rt.color[0].load = LoadOp::Clear;
  d.fs.kind = TestStage::kConstant;
  d.fs.color[0] = fbits(1.0f);
  d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One,
                                     BlendFactor::One, BlendOp::Add, 0xf};
  render(pool, t, {&d});
  int bad = 0;
  for (uint32_t y = y0; y < y1; ++y)
    for (uint32_t x = x0; x < x1; ++x)
      if (t.f32(x, y) != 1.0f) {
        if (bad < 5) ADD_FAILURE() << "pixel " << x << "," << y << " hit " << t.f32(x, y) << " times";
        ++bad;
      }
  EXPECT_EQ(bad, 0);
}

TEST(Coverage, WatertightJitteredGrid) {
  ThreadPool pool(2);
  std::mt19937 rng(5);
  const int n = 13;
  const double cell = 200.0 / n;
  TestDraw d(256, 256);
  std::vector<std::pair<double, double>> p((n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double x = 20 + i * cell, y = 20 + j * cell;
      if (i > 0 && i < n) x += std::uniform_real_distribution<double>(-0.45, 0.45)(rng) * cell;
      if (j > 0 && j < n) y += std::uniform_real_distribution<double>(-0.45, 0.45)(rng) * cell;
      p[j * (n + 1) + i] = {std::round(x * 256) / 256, std::round(y * 256) / 256};
    }
  for (auto& q : p) d.add(q.first, q.second, 0.5f, 1.0f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, e = c + 1;
      // Either diagonal where it splits the (possibly non-convex) quad into two triangles.
      auto side = [&](uint32_t u, uint32_t v, uint32_t w) {
        return (p[v].first - p[u].first) * (p[w].second - p[u].second) - (p[v].second - p[u].second) * (p[w].first - p[u].first);
      };
      bool ae_ok = side(a, e, b) * side(a, e, c) < 0, bc_ok = side(b, c, a) * side(b, c, e) < 0;
      bool flip = ae_ok && (!bc_ok || (rng() & 1) != 0);
      if (flip) d.indices.insert(d.indices.end(), {a, b, e, a, e, c});
      else d.indices.insert(d.indices.end(), {a, b, c, b, e, c});
    }
  // The grid's border is straight (x, y = 20 and 220): pixels 20..219 are inside.
  expect_watertight(pool, d, 256, 256, 20, 20, 220, 220);
}

TEST(Coverage, WatertightFan) {
  ThreadPool pool(2);
  TestDraw d(128, 128);
  d.state.topology = Topology::TriangleFan;
  d.add(64.3, 63.7, 0.5f, 1.0f);
  // A fan whose rim is the square [8, 120]^2: its corners and irregular steps along each side.
  std::mt19937 rng(77);
  std::vector<std::pair<double, double>> rim;
  for (int side = 0; side < 4; ++side) {
    std::vector<double> t = {8};
    for (int i = 0; i < 9; ++i) t.push_back(std::round(std::uniform_real_distribution<double>(8, 120)(rng) * 256) / 256);
    std::sort(t.begin(), t.end());
    for (double s : t) {
      if (side == 0) rim.push_back({s, 8});
      else if (side == 1) rim.push_back({120, s});
      else if (side == 2) rim.push_back({128 - s, 120});
      else rim.push_back({8, 128 - s});
    }
  }
  rim.push_back(rim[0]);
  for (auto& q : rim) d.add(q.first, q.second, 0.5f, 1.0f);
  expect_watertight(pool, d, 128, 128, 8, 8, 120, 120);
}

}  // namespace
}  // namespace mosaic::raster::test
