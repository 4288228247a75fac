// Interpolation: perspective-correct varyings at strong perspective against a
// double-precision reference, NoPerspective, Flat with both provoking vertex
// modes, FragCoord and depth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

struct RefVertex {
  double x, y, w;  // snapped screen position, clip w
  double a[4];
};

// The renderer's viewport transform and snapping, for the reference positions.
double snapped(float clip, float w, float offset, float extent) {
  double s = double(offset) + double(extent) * 0.5 + double(extent) * 0.5 * (double(clip) / double(w));
  return std::nearbyint(s * 256.0) / 256.0;
}

TEST(Interpolation, PerspectiveCorrectAgainstDoubleReference) {
  ThreadPool pool(2);
  const uint32_t N = 128;
  TestTarget t(fmt::R32G32B32A32_SFLOAT, N, N);
  t.rt.color[0].load = LoadOp::Clear;
  t.rt.color[0].clear.f[0] = t.rt.color[0].clear.f[1] = t.rt.color[0].clear.f[2] = t.rt.color[0].clear.f[3] = -1000.0f;
  TestDraw d(N, N);
  struct In { double x, y; float w; float a[4]; } in[3] = {
      {3.25, 2.5, 1.0f, {0, 1, 0.25f, 7}}, {124.75, 10.0, 60.0f, {1, 0, 0.75f, -3}}, {20.5, 125.0, 9.0f, {0.5f, 0.5f, 1, 100}}};
  RefVertex rv[3];
  for (int i = 0; i < 3; ++i) {
    d.add(in[i].x, in[i].y, 0.5f, in[i].w, in[i].a[0], in[i].a[1], in[i].a[2], in[i].a[3]);
    const Vtx& v = d.verts.back();
    rv[i].x = snapped(v.pos[0], v.pos[3], 0, float(N));
    rv[i].y = snapped(v.pos[1], v.pos[3], 0, float(N));
    rv[i].w = v.pos[3];
    for (int k = 0; k < 4; ++k) rv[i].a[k] = in[i].a[k];
  }
  render(pool, t, {&d});
  double max_err[4] = {0, 0, 0, 0};
  int pixels = 0;
  double area = (rv[1].x - rv[0].x) * (rv[2].y - rv[0].y) - (rv[1].y - rv[0].y) * (rv[2].x - rv[0].x);
  for (uint32_t y = 0; y < N; ++y)
    for (uint32_t x = 0; x < N; ++x) {
      TexelValue got = t.texel(x, y);
      if (got.f[0] == -1000.0f) continue;
      ++pixels;
      double px = x + 0.5, py = y + 0.5, l[3];
      for (int i = 0; i < 3; ++i) {
        const RefVertex &a = rv[(i + 1) % 3], &b = rv[(i + 2) % 3];
        l[i] = ((b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)) / area;
      }
      double den = l[0] / rv[0].w + l[1] / rv[1].w + l[2] / rv[2].w;
      for (int k = 0; k < 4; ++k) {
        double num = l[0] * rv[0].a[k] / rv[0].w + l[1] * rv[1].a[k] / rv[1].w + l[2] * rv[2].a[k] / rv[2].w;
        double range = k == 3 ? 103.0 : 1.0;
        max_err[k] = std::max(max_err[k], std::fabs(num / den - got.f[k]) / range);
      }
    }
  std::printf("perspective interpolation: %d pixels, max error relative to range %.3g %.3g %.3g %.3g\n", pixels,
              max_err[0], max_err[1], max_err[2], max_err[3]);
  EXPECT_GT(pixels, 4000);
  for (int k = 0; k < 4; ++k) EXPECT_LT(max_err[k], 1e-6) << "component " << k;
}

TEST(Interpolation, NoPerspectiveIsLinearInScreenSpace) {
  ThreadPool pool(1);
  TestTarget t(fmt::R32G32B32A32_SFLOAT, 64, 64);
  TestDraw d(64, 64);
  for (int c = 0; c < 4; ++c) d.state.interface.varyings[c].interpolation = Interpolation::NoPerspective;
  // A quad from x = 0 to 64 with a = x / 64 at strong perspective: linear in x.
  d.state.topology = Topology::TriangleStrip;
  d.add(0, 0, 0.5f, 1.0f, 0.0f);
  d.add(64, 0, 0.5f, 20.0f, 1.0f);
  d.add(0, 64, 0.5f, 1.0f, 0.0f);
  d.add(64, 64, 0.5f, 20.0f, 1.0f);
  render(pool, t, {&d});
  double err = 0;
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) err = std::max(err, std::fabs(t.texel(x, y).f[0] - (x + 0.5) / 64.0));
  EXPECT_LT(err, 1e-5);
  // And smooth interpolation is not linear there.
  TestTarget t2(fmt::R32G32B32A32_SFLOAT, 64, 64);
  for (int c = 0; c < 4; ++c) d.state.interface.varyings[c].interpolation = Interpolation::Smooth;
  render(pool, t2, {&d});
  EXPECT_GT(std::fabs(t2.texel(32, 32).f[0] - 32.5 / 64.0), 0.2);
}

TEST(Interpolation, FlatTakesTheProvokingVertex) {
  ThreadPool pool(1);
  for (bool last : {false, true}) {
    for (Topology topo : {Topology::TriangleList, Topology::TriangleStrip, Topology::TriangleFan}) {
      TestTarget t(fmt::R32G32B32A32_UINT, 32, 32);
      TestDraw d(32, 32);
      d.state.topology = topo;
      d.state.provoking_vertex_last = last;
      for (int c = 0; c < 4; ++c) d.state.interface.varyings[c].interpolation = Interpolation::Flat;
      d.state.attributes[1].format = fmt::R32G32B32A32_UINT;
      // Vertex i carries the integer i (bit patterns must come through unchanged: use a NaN pattern too).
      auto vtx = [&](double x, double y, uint32_t id) {
        d.add(x, y, 0.5f, 1.0f);
        uint32_t a[4] = {id, 0x7fc01234u, id * 3, 0xffffffffu};
        std::memcpy(d.verts.back().attr, a, 16);
      };
      if (topo == Topology::TriangleFan) {
        vtx(16, 16, 0); vtx(2, 2, 1); vtx(30, 2, 2); vtx(30, 30, 3);
      } else if (topo == Topology::TriangleStrip) {
        vtx(2, 2, 0); vtx(2, 30, 1); vtx(30, 2, 2); vtx(30, 30, 3);
      } else {
        vtx(2, 2, 0); vtx(30, 2, 1); vtx(2, 30, 2);
      }
      render(pool, t, {&d});
      auto id_at = [&](uint32_t x, uint32_t y) {
        uint32_t v[4];
        std::memcpy(v, t.color->at(x, y), 16);
        EXPECT_EQ(v[1], 0x7fc01234u);
        EXPECT_EQ(v[3], 0xffffffffu);
        return v[0];
      };
      if (topo == Topology::TriangleList) {
        EXPECT_EQ(id_at(8, 8), last ? 2u : 0u);
      } else if (topo == Topology::TriangleStrip) {
        // Triangle 0 = (0, 1, 2) near (8, 8); triangle 1 = (1, 3, 2) near (24, 24).
        EXPECT_EQ(id_at(6, 6), last ? 2u : 0u);
        EXPECT_EQ(id_at(26, 26), last ? 3u : 1u);
      } else {
        // Triangle 0 = (1, 2, 0) at the top, triangle 1 = (2, 3, 0) on the right.
        EXPECT_EQ(id_at(16, 6), last ? 2u : 1u);
        EXPECT_EQ(id_at(26, 16), last ? 3u : 2u);
      }
    }
  }
}

TEST(Interpolation, FragCoordIsThePixelCentre) {
  ThreadPool pool(1);
  TestTarget t(fmt::R32G32B32A32_SFLOAT, 16, 16);
  TestDraw d(16, 16);
  d.fs.kind = TestStage::kFragCoord;
  d.add(0, 0, 0.25f, 1.0f);
  d.add(32, 0, 0.25f, 1.0f);
  d.add(0, 32, 0.25f, 1.0f);
  d.state.viewports[0].min_depth = 0.2f;
  d.state.viewports[0].max_depth = 0.6f;
  render(pool, t, {&d});
  for (uint32_t y = 0; y < 16; y += 5)
    for (uint32_t x = 0; x < 16; x += 3) {
      TexelValue v = t.texel(x, y);
      EXPECT_EQ(v.f[0], x + 0.5f);
      EXPECT_EQ(v.f[1], y + 0.5f);
      EXPECT_NEAR(v.f[2], 0.2f + 0.4f * 0.25f, 1e-6);
      EXPECT_NEAR(v.f[3], 1.0f, 1e-6);
    }
}

}  // namespace
}  // namespace mosaic::raster::test

namespace mosaic::raster::test {
namespace {

TEST(Interpolation, CentroidUsesACoveredSample) {
  ThreadPool pool(1);
  for (InterpolationLocation loc : {InterpolationLocation::Center, InterpolationLocation::Centroid}) {
    TestTarget t(fmt::R32G32B32A32_SFLOAT, 16, 16, 0, false, 4);
    TestDraw d(16, 16);
    for (int c = 0; c < 4; ++c) {
      d.state.interface.varyings[c].interpolation = Interpolation::NoPerspective;
      d.state.interface.varyings[c].location = loc;
    }
    // Varying 0 = x, varying 1 = y; the right edge x = 8.5 covers samples 0 and 2 of pixel 8.
    d.add(0, 0, 0.5f, 1, 0, 0); d.add(8.5, 0, 0.5f, 1, 8.5f, 0); d.add(8.5, 16, 0.5f, 1, 8.5f, 16);
    d.add(0, 0, 0.5f, 1, 0, 0); d.add(8.5, 16, 0.5f, 1, 8.5f, 16); d.add(0, 16, 0.5f, 1, 0, 16);
    render(pool, t, {&d});
    TexelValue partial = t.texel(8, 4, 0), full = t.texel(3, 4, 0);
    EXPECT_NEAR(full.f[0], 3.5f, 1e-5);
    EXPECT_NEAR(partial.f[0], loc == InterpolationLocation::Centroid ? 8.375f : 8.5f, 1e-5);
    EXPECT_NEAR(partial.f[1], loc == InterpolationLocation::Centroid ? 4.125f : 4.5f, 1e-5);
  }
}

TEST(Interpolation, SampleShadingRunsPerSample) {
  ThreadPool pool(1);
  for (bool per_sample : {false, true}) {
    TestTarget t(fmt::R32G32B32A32_SFLOAT, 8, 8, 0, false, 4);
    TestDraw d(8, 8);
    d.fs.kind = TestStage::kFragCoord;
    d.state.sample_shading_enable = per_sample;
    d.state.min_sample_shading = 1.0f;
    d.add(0, 0, 0.5f, 1); d.add(16, 0, 0.5f, 1); d.add(0, 16, 0.5f, 1);
    RenderStats st = render(pool, t, {&d});
    const float sx[4] = {0.375f, 0.875f, 0.125f, 0.625f}, sy[4] = {0.125f, 0.375f, 0.625f, 0.875f};
    for (uint32_t s = 0; s < 4; ++s) {
      TexelValue v = t.texel(2, 3, s);
      EXPECT_EQ(v.f[0], per_sample ? 2 + sx[s] : 2.5f);
      EXPECT_EQ(v.f[1], per_sample ? 3 + sy[s] : 3.5f);
    }
    EXPECT_EQ(st.quads_shaded, per_sample ? 16u * 4 : 16u);
  }
}

}  // namespace
}  // namespace mosaic::raster::test
