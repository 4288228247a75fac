// Watertightness where it is hardest: a jittered ground-plane grid seen in
// perspective that reaches behind the eye (its triangles cross the near plane
// and some have vertices with w < 0) and beyond the far plane, drawn with
// additive blending. Every pixel must be hit at most once; pixels the exact
// reference (clip_reference.h) finds robustly inside the mesh exactly once,
// robustly outside never.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "raster/draw_harness.h"
#include "stress/clip_reference.h"
#include "stress/seeds.h"

namespace mosaic::raster::test {
namespace {

using stress::ClipVertex;

constexpr uint32_t kW = 64, kH = 48;
constexpr int kCells = 12;

// View space (x, y, z), camera looking down -z, to Vulkan clip space.
ClipVertex project(double x, double y, double z, double fov_scale, double n, double f) {
  ClipVertex v{};
  v.x = x * fov_scale;
  v.y = -y * fov_scale * kW / kH;  // Vulkan's y points down
  v.z = f / (n - f) * z + n * f / (n - f);
  v.w = -z;
  return v;
}

TEST(Stress, GridCrossingTheNearPlaneIsWatertight) {
  ThreadPool pool(2);
  int failures = 0;
  int64_t inside_checked = 0, outside_checked = 0;
  for (uint64_t seed : stress::seeds(2, 4)) {
    std::mt19937_64 rng(seed);
    const double height = stress::uniform(rng, 0.2, 3), yaw = stress::uniform(rng, -0.6, 0.6);
    const double n = stress::log_uniform(rng, 1e-3, 0.5), f = stress::uniform(rng, 15, 80);
    const double fov_scale = stress::uniform(rng, 0.5, 2.5);
    // Grid over x in [-30, 30], z in [+4 (behind the eye), -60].
    std::vector<ClipVertex> verts;
    for (int j = 0; j <= kCells; ++j)
      for (int i = 0; i <= kCells; ++i) {
        double gx = -30 + 60.0 * i / kCells, gz = 4 - 64.0 * j / kCells;
        if (i > 0 && i < kCells) gx += stress::uniform(rng, -0.4, 0.4) * 60.0 / kCells;
        if (j > 0 && j < kCells) gz += stress::uniform(rng, -0.4, 0.4) * 64.0 / kCells;
        const double x = gx * std::cos(yaw) - gz * std::sin(yaw), z = gx * std::sin(yaw) + gz * std::cos(yaw);
        ClipVertex v = project(x, -height, z, fov_scale, n, f);
        // The clip-space values Mosaic sees.
        v = {float(v.x), float(v.y), float(v.z), float(v.w), {}};
        verts.push_back(v);
      }
    std::vector<uint32_t> tris;
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) {
        uint32_t a = j * (kCells + 1) + i, b = a + 1, c = a + kCells + 1, e = c + 1;
        if (rng() & 1) tris.insert(tris.end(), {a, b, e, a, e, c});
        else tris.insert(tris.end(), {a, b, c, b, e, c});
      }

    TestTarget t(fmt::R32_SFLOAT, kW, kH);
    t.rt.color[0].load = LoadOp::Clear;
    TestDraw d(kW, kH);
    d.fs.kind = TestStage::kConstant;
    d.fs.color[0] = fbits(1.0f);
    d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One,
                                       BlendFactor::One, BlendOp::Add, 0xf};
    for (const ClipVertex& v : verts) d.add_clip(float(v.x), float(v.y), float(v.z), float(v.w));
    d.indices = tris;
    render(pool, t, {&d});

    std::vector<stress::RefTriangle> refs;
    for (size_t k = 0; k < tris.size(); k += 3) {
      const ClipVertex tv[3] = {verts[tris[k]], verts[tris[k + 1]], verts[tris[k + 2]]};
      refs.emplace_back(tv);
    }
    int bad = 0;
    for (uint32_t y = 0; y < kH; ++y)
      for (uint32_t x = 0; x < kW; ++x) {
        // Hits of the union at the centre and 8 points 1/256 pixel around it.
        int lo = 1 << 30, hi = 0;
        bool degenerate = false;
        static const double kOff[9][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
        for (const auto& o : kOff) {
          const double px = (x + 0.5 + o[0] / 256) / kW * 2 - 1, py = (y + 0.5 + o[1] / 256) / kH * 2 - 1;
          int hits = 0;
          for (const stress::RefTriangle& rt : refs) {
            const stress::RefSample s = rt.at(px, py);
            degenerate |= s.degenerate;
            hits += s.covered;
          }
          lo = std::min(lo, hits);
          hi = std::max(hi, hits);
        }
        const float got = t.f32(x, y);
        bool ok = got == 0.0f || got == 1.0f;  // never hit twice
        if (!degenerate && lo == 1 && hi == 1) ok = ok && got == 1.0f, ++inside_checked;
        if (!degenerate && lo == 0 && hi == 0) ok = ok && got == 0.0f, ++outside_checked;
        if (!ok && ++bad <= 3)
          ADD_FAILURE() << "seed " << seed << " (replay: MOSAIC_STRESS_SEED=" << seed << "): pixel " << x << "," << y
                        << " hit " << got << " times, reference " << lo << ".." << hi;
      }
    failures += bad != 0;
  }
  std::printf("near-plane grid: %lld inside and %lld outside pixels checked\n", (long long)inside_checked,
              (long long)outside_checked);
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace mosaic::raster::test
