// Random pipeline states and geometry (flipped and offset viewports, every
// topology and polygon mode, culling, depth bias/clamp, stencil, blending,
// logic ops, MSAA, scissors, degenerate vertices): nothing crashes (the suite
// runs under ASan/UBSan too) and every image is the same on 1 and 3 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

struct Scene {
  std::vector<std::unique_ptr<TestDraw>> draws;
};

void random_state(TestDraw& d, std::mt19937& rng, uint32_t N) {
  auto B = [&](int pct) { return int(rng() % 100) < pct; };
  auto U = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
  DrawState& s = d.state;
  s.topology = Topology(rng() % 6);
  s.primitive_restart = B(30);
  s.polygon_mode = PolygonMode(rng() % 3);
  s.cull_mode = CullMode(rng() % 4);
  s.front_face_clockwise = B(50);
  s.provoking_vertex_last = B(50);
  s.depth_clamp = B(20);
  s.depth_clip = B(20) ? s.depth_clamp : !s.depth_clamp;
  s.depth_bias_enable = B(30);
  s.depth_bias_constant = U(-100, 100);
  s.depth_bias_slope = U(-2, 2);
  s.depth_bias_clamp = B(50) ? U(-0.01f, 0.01f) : 0;
  s.viewports[0] = Viewport{U(-20, 20), U(-20, 20), U(10, float(N) + 40) * (B(20) ? -1 : 1), U(10, float(N) + 40) * (B(30) ? -1 : 1),
                        U(0, 1), U(0, 1)};
  s.scissors[0] = Rect{int32_t(rng() % N) - 10, int32_t(rng() % N) - 10, uint32_t(rng() % (N + 20)), uint32_t(rng() % (N + 20))};
  if (s.scissors[0].x < 0) s.scissors[0].x = 0;
  if (s.scissors[0].y < 0) s.scissors[0].y = 0;
  s.depth_test = B(70);
  s.depth_write = B(70);
  s.depth_compare = CompareOp(rng() % 8);
  s.depth_bounds_test = B(10);
  s.min_depth_bounds = U(0, 0.5f);
  s.max_depth_bounds = U(0.5f, 1);
  s.stencil_test = B(40);
  for (StencilFace* f : {&s.front, &s.back}) {
    f->fail = StencilOp(rng() % 8);
    f->pass = StencilOp(rng() % 8);
    f->depth_fail = StencilOp(rng() % 8);
    f->compare = CompareOp(rng() % 8);
    f->compare_mask = rng() & 0xff;
    f->write_mask = rng() & 0xff;
    f->reference = rng() & 0xff;
  }
  s.sample_mask = B(20) ? rng() : 0xffffffffu;
  s.alpha_to_coverage = B(15);
  s.alpha_to_one = B(10);
  s.sample_shading_enable = B(15);
  s.min_sample_shading = 1;
  s.logic_op_enable = B(10);
  s.logic_op = LogicOp(rng() % 16);
  s.blend[0] = BlendAttachment{B(50), BlendFactor(rng() % 15), BlendFactor(rng() % 15), BlendOp(rng() % 5),
                               BlendFactor(rng() % 15), BlendFactor(rng() % 15), BlendOp(rng() % 5), uint8_t(rng() & 0xf)};
  for (float& k : s.blend_constants) k = U(0, 1);
  for (uint32_t c = 0; c < 4; ++c) {
    s.interface.varyings[c].interpolation = Interpolation(rng() % 3);
    s.interface.varyings[c].location = InterpolationLocation(rng() % 2);
  }
  if (B(20)) {
    d.fs.kind = TestStage::kDiscardLeft;
    d.fs.discard_x = U(0, float(N));
    s.interface.fragment_discards = true;
  } else if (B(10)) {
    d.fs.kind = TestStage::kFragDepth;
    s.interface.fragment_writes_depth = true;
  }
  s.interface.early_fragment_tests = B(10);
  const float inf = std::numeric_limits<float>::infinity();
  int n = int(rng() % 400);
  for (int i = 0; i < n; ++i) {
    float w = B(5) ? U(-1, 0.01f) : U(0.2f, 3);
    float p[4] = {U(-1.5f, 1.5f) * w, U(-1.5f, 1.5f) * w, U(-0.2f, 1.2f) * w, w};
    if (B(1)) p[rng() % 4] = B(50) ? inf : std::numeric_limits<float>::quiet_NaN();
    if (B(1)) p[rng() % 2] = 1e30f;
    d.add_clip(p[0], p[1], p[2], p[3], U(0, 1), U(0, 1), U(0, 1), U(0, 1));
  }
  if (B(50)) {
    for (int i = 0; i < n; ++i) d.indices.push_back(B(5) ? 0xffffffffu : uint32_t(rng() % (n + 5)));  // some out of range
  }
}

std::vector<uint8_t> render_random(unsigned threads, uint32_t seed) {
  std::mt19937 rng(seed);
  const uint32_t N = 96;
  uint32_t samples = rng() % 2 ? 4 : 1;
  const FormatId formats[] = {fmt::R8G8B8A8_UNORM, fmt::R8G8B8A8_SRGB, fmt::R16G16B16A16_SFLOAT, fmt::R32G32B32A32_SFLOAT,
                              fmt::R8G8B8A8_UINT, fmt::A2B10G10R10_UNORM_PACK32, fmt::R5G6B5_UNORM_PACK16};
  const FormatId depths[] = {0, fmt::D16_UNORM, fmt::X8_D24_UNORM_PACK32, fmt::D32_SFLOAT};
  TestTarget t(formats[rng() % 7], N, N, depths[rng() % 4], rng() % 2 != 0, samples);
  t.rt.area_x = int32_t(rng() % 20);
  t.rt.area_y = int32_t(rng() % 20);
  t.rt.area_width = N - t.rt.area_x - rng() % 20;
  t.rt.area_height = N - t.rt.area_y - rng() % 20;
  t.rt.color[0].load = LoadOp(rng() % 3);
  if (t.depth) t.rt.depth.load = LoadOp(rng() % 3);
  if (samples > 1) t.add_resolve();
  std::vector<std::unique_ptr<TestDraw>> draws;
  int nd = 1 + int(rng() % 4);
  for (int i = 0; i < nd; ++i) {
    draws.push_back(std::make_unique<TestDraw>(N, N));
    random_state(*draws.back(), rng, N);
  }
  ThreadPool pool(threads);
  Renderer r(pool);
  r.begin(t.rt);
  for (auto& d : draws) {
    r.draw(d->state, d->finish());
    if (rng() % 4 == 0) r.clear_color(0, TexelValue{}, Rect{int32_t(rng() % N), int32_t(rng() % N), uint32_t(rng() % N), uint32_t(rng() % N)});
  }
  r.end();
  std::vector<uint8_t> img(t.color->mem);
  if (t.depth) img.insert(img.end(), t.depth->mem.begin(), t.depth->mem.end());
  if (t.stencil) img.insert(img.end(), t.stencil->mem.begin(), t.stencil->mem.end());
  if (t.resolve) img.insert(img.end(), t.resolve->mem.begin(), t.resolve->mem.end());
  return img;
}

TEST(RandomState, NoCrashAndSameImageOnAnyThreadCount) {
  const char* e = std::getenv("MOSAIC_RANDOM_STATE_SEEDS");  // more for a longer search
  uint32_t seeds = e ? uint32_t(std::atoi(e)) : 60;
  for (uint32_t seed = 1; seed <= seeds; ++seed) {
    auto a = render_random(1, seed);
    auto b = render_random(3, seed);
    ASSERT_EQ(a, b) << "seed " << seed;
  }
}

}  // namespace
}  // namespace mosaic::raster::test
