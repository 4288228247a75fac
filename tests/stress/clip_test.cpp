// Numerical stress (issue 7): seeded random clip-space triangles with extreme
// coordinates — near- and far-plane crossings, w close to 0 and negative,
// projected sizes of millions of pixels, huge depth ranges — drawn by the
// tiled renderer and checked pixel by pixel against the exact reference of
// clip_reference.h: coverage, depth and perspective-correct attributes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "raster/draw_harness.h"
#include "stress/clip_reference.h"
#include "stress/seeds.h"

namespace mosaic::raster::test {
namespace {

using stress::ClipVertex;

constexpr uint32_t kW = 64, kH = 64;
// Pixel centres this close (pixels) to the exact boundary may go either way:
// vertices snap to 1/256 pixel. (Measured: no mismatch beyond it in 2000 seeds.)
constexpr double kBoundaryDelta = 1.0 / 256;
// Depth and attributes: the spread of the exact value over a disc of this
// radius (pixels) plus a float allowance. The disc is wider than the snapping
// distance because a plane through snapped vertices tilts: its error grows
// with the distance from the vertex (long slivers from near-plane clipping).
constexpr double kSpreadRadius = 1.0 / 4;
constexpr double kDepthSlack = 2e-6, kAttrSlack = 2e-4;

using stress::log_uniform;
double U(std::mt19937_64& rng, double lo, double hi) { return stress::uniform(rng, lo, hi); }

ClipVertex random_vertex(std::mt19937_64& rng) {
  ClipVertex v{};
  const double pick = U(rng, 0, 1);
  if (pick < 0.55) v.w = U(rng, 0.2, 4);
  else if (pick < 0.7) v.w = log_uniform(rng, 1e-7, 1e-2);  // w close to 0
  else if (pick < 0.85) v.w = -log_uniform(rng, 1e-4, 3);   // behind the eye
  else v.w = log_uniform(rng, 1e2, 1e6);                     // far away, huge depth range
  const double aw = std::fabs(v.w);
  if (U(rng, 0, 1) < 0.7) {
    v.x = aw * U(rng, -3, 3);
    v.y = aw * U(rng, -3, 3);
  } else {  // independent of w: projects far outside the viewport when w is tiny
    v.x = U(rng, -2, 2);
    v.y = U(rng, -2, 2);
  }
  v.z = v.w > 0 ? v.w * U(rng, -0.6, 1.6) : U(rng, -3, 3);  // crosses near (z < 0) and far (z > w)
  for (double& a : v.a) a = U(rng, 0, 1);
  return v;
}

struct ClipResult {
  int64_t coverage_errors = 0, depth_errors = 0, attr_errors = 0, checked = 0, boundary = 0, covered = 0, interior = 0;
  double max_depth_excess = 0, max_attr_excess = 0;  // beyond the spread
};

ClipResult draw_and_check(ThreadPool& pool, const ClipVertex v[3], const Viewport& vp) {
  TestTarget t(fmt::R32G32B32A32_SFLOAT, kW, kH, fmt::D32_SFLOAT);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw d(kW, kH);
  d.state.viewports[0] = vp;
  d.state.depth_test = true;
  d.state.depth_write = true;
  d.state.depth_compare = CompareOp::Always;
  for (int i = 0; i < 3; ++i)
    d.add_clip(float(v[i].x), float(v[i].y), float(v[i].z), float(v[i].w), float(v[i].a[0]), float(v[i].a[1]),
               float(v[i].a[2]), 1.0f);
  render(pool, t, {&d});
  if (std::getenv("MOSAIC_STRESS_VERBOSE")) {
    std::printf("viewport %g,%g %gx%g\n", vp.x, vp.y, vp.width, vp.height);
    for (int i = 0; i < 3; ++i) std::printf("  v%d clip (%.9g, %.9g, %.9g, %.9g) fb (%.3f, %.3f)\n", i, v[i].x, v[i].y, v[i].z, v[i].w,
        vp.x + (v[i].x / v[i].w + 1) / 2 * vp.width, vp.y + (v[i].y / v[i].w + 1) / 2 * vp.height);
  }
  // The reference sees the vertices Mosaic sees: rounded to float.
  ClipVertex fv[3];
  for (int i = 0; i < 3; ++i) {
    fv[i] = {float(v[i].x), float(v[i].y), float(v[i].z), float(v[i].w), {}};
    for (int k = 0; k < 3; ++k) fv[i].a[k] = float(v[i].a[k]);
  }
  const stress::RefTriangle ref(fv);
  const stress::RefViewport rvp{vp.x, vp.y, vp.width, vp.height};
  const bool verbose = std::getenv("MOSAIC_STRESS_VERBOSE") != nullptr;
  ClipResult r;
  for (uint32_t y = 0; y < kH; ++y)
    for (uint32_t x = 0; x < kW; ++x) {
      const double fx = x + 0.5, fy = y + 0.5;
      const stress::RefSample want = rvp.at(ref, fx, fy);
      const float* c = reinterpret_cast<const float*>(t.color->at(x, y));
      const bool got = c[3] > 0.5f;
      if (got != want.covered || want.degenerate) {
        if (want.degenerate || stress::near_boundary(ref, rvp, fx, fy, kBoundaryDelta)) {
          ++r.boundary;
          continue;
        }
        if (verbose && r.coverage_errors < 5) std::printf("  pixel %u,%u: mosaic %d reference %d\n", x, y, got, want.covered);
        ++r.coverage_errors;
        ++r.checked;
        continue;
      }
      ++r.checked;
      if (!got) continue;
      ++r.covered;
      // Depth and attributes are checked where the triangle is at least the
      // spread radius wide around the pixel centre.
      if (stress::near_boundary(ref, rvp, fx, fy, kSpreadRadius)) continue;
      ++r.interior;
      const stress::RefSpread sp = stress::spread(ref, rvp, want, fx, fy, kSpreadRadius);
      float depth;
      std::memcpy(&depth, t.depth->at(x, y), 4);
      const double de = std::fabs(depth - want.depth) - sp.depth;
      r.max_depth_excess = std::fmax(r.max_depth_excess, de);
      if (!(de <= kDepthSlack)) {
        if (verbose) std::printf("  pixel %u,%u: depth %.9g reference %.9g spread %.3g\n", x, y, depth, want.depth, sp.depth);
        ++r.depth_errors;
      }
      for (int k = 0; k < 3; ++k) {
        const double ae = std::fabs(c[k] - want.a[k]) - sp.attr;
        r.max_attr_excess = std::fmax(r.max_attr_excess, ae);
        if (!(ae <= kAttrSlack)) ++r.attr_errors;
      }
    }
  return r;
}

struct Totals {
  ClipResult sum;
  int failures = 0;
  void add(uint64_t seed, const ClipResult& r) {
    if ((r.coverage_errors || r.depth_errors || r.attr_errors) && ++failures <= 10)
      ADD_FAILURE() << "seed " << seed << " (replay: MOSAIC_STRESS_SEED=" << seed << "): " << r.coverage_errors
                    << " coverage, " << r.depth_errors << " depth, " << r.attr_errors << " attribute errors";
    sum.coverage_errors += r.coverage_errors;
    sum.depth_errors += r.depth_errors;
    sum.attr_errors += r.attr_errors;
    sum.checked += r.checked;
    sum.covered += r.covered;
    sum.interior += r.interior;
    sum.boundary += r.boundary;
    sum.max_depth_excess = std::fmax(sum.max_depth_excess, r.max_depth_excess);
    sum.max_attr_excess = std::fmax(sum.max_attr_excess, r.max_attr_excess);
  }
  void print(const char* what) const {
    std::printf("%s: %lld pixels checked (%lld covered, %lld of them interior), %lld boundary pixels skipped; errors: "
                "coverage %lld, depth %lld, attributes %lld; worst excess over the 1/4-px spread: depth %.3g, attribute %.3g\n",
                what, (long long)sum.checked, (long long)sum.covered, (long long)sum.interior, (long long)sum.boundary,
                (long long)sum.coverage_errors, (long long)sum.depth_errors, (long long)sum.attr_errors,
                sum.max_depth_excess, sum.max_attr_excess);
  }
};

TEST(Stress, RandomClipSpaceTrianglesMatchTheExactReference) {
  ThreadPool pool(2);
  Totals t;
  for (uint64_t seed : stress::seeds(1, 300)) {
    std::mt19937_64 rng(seed);
    ClipVertex v[3];
    for (auto& e : v) e = random_vertex(rng);
    t.add(seed, draw_and_check(pool, v, Viewport{0, 0, float(kW), float(kH), 0, 1}));
  }
  t.print("clip-space stress");
  EXPECT_EQ(t.failures, 0);
}

// The largest viewport Mosaic reports (16384) placed anywhere in its bounds
// range [-32768, 32767]: the 64x64 image sees a corner or the middle of it.
TEST(Stress, LargestViewportAnywhereInTheBoundsRange) {
  ThreadPool pool(2);
  Totals t;
  for (uint64_t seed : stress::seeds(3, 100)) {
    std::mt19937_64 rng(seed);
    const float size = 16384;
    const double pick = U(rng, 0, 1);
    // Offsets that put the image at the viewport's far corner, near corner or inside.
    const float vx = pick < 0.33 ? float(std::floor(64 - size + U(rng, -16, 16)))
                     : pick < 0.66 ? float(std::floor(U(rng, -16, 16)))
                                   : float(std::floor(U(rng, -size, 0)));
    const float vy = float(std::floor(U(rng, -size + 64, 0)));
    const Viewport vp{vx, vy, size, size, 0, 1};
    ClipVertex v[3];
    for (auto& e : v) {
      e = random_vertex(rng);
      // Re-aim at the visible 64x64 window: NDC of a point near it, times w.
      const double fx = U(rng, -40, 104), fy = U(rng, -40, 104);
      if (U(rng, 0, 1) < 0.8) {
        e.x = ((fx - vx) / size * 2 - 1) * e.w;
        e.y = ((fy - vy) / size * 2 - 1) * e.w;
      }
    }
    t.add(seed, draw_and_check(pool, v, vp));
  }
  t.print("largest viewport");
  EXPECT_EQ(t.failures, 0);
}

}  // namespace
}  // namespace mosaic::raster::test
