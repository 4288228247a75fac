// Determinism across thread counts, the skipping counters (hierarchical and
// early depth, empty tiles, DontCare stores), and flushing when the bins
// outgrow their budget.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

// A few thousand random triangles, order-dependent blending and depth testing.
void random_scene(TestDraw& d, uint32_t n, uint32_t size, uint32_t seed) {
  std::mt19937 rng(seed);
  auto U = [&](float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); };
  for (uint32_t i = 0; i < n; ++i) {
    float cx = U(-10, float(size) + 10), cy = U(-10, float(size) + 10), r = U(1, 40);
    float z = U(0, 1), w = U(0.5f, 4);
    float col[4] = {U(0, 1), U(0, 1), U(0, 1), U(0.2f, 0.9f)};
    for (int k = 0; k < 3; ++k)
      d.add(cx + U(-r, r), cy + U(-r, r), std::min(1.0f, z + U(-0.1f, 0.1f)), w, col[0], col[1], col[2], col[3]);
  }
  d.state.depth_test = true;
  d.state.depth_write = true;
  d.state.depth_compare = CompareOp::LessOrEqual;
  d.state.blend[0] = BlendAttachment{true, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha, BlendOp::Add,
                                     BlendFactor::One, BlendFactor::OneMinusSrcAlpha, BlendOp::Add, 0xf};
}

std::vector<uint8_t> render_scene(unsigned threads, uint32_t samples, double* ms = nullptr, RenderStats* st = nullptr) {
  ThreadPool pool(threads);
  const uint32_t N = 256;
  TestTarget t(fmt::R8G8B8A8_UNORM, N, N, fmt::X8_D24_UNORM_PACK32, false, samples);
  t.rt.color[0].load = LoadOp::Clear;
  if (samples > 1) t.add_resolve();
  TestDraw d(N, N);
  random_scene(d, 3000, N, 42);
  auto t0 = std::chrono::steady_clock::now();
  RenderStats s = render(pool, t, {&d});
  if (ms) *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (st) *st = s;
  std::vector<uint8_t> img(t.color->mem);
  img.insert(img.end(), t.depth->mem.begin(), t.depth->mem.end());
  if (t.resolve) img.insert(img.end(), t.resolve->mem.begin(), t.resolve->mem.end());
  return img;
}

TEST(Determinism, BitIdenticalForAnyThreadCount) {
  for (uint32_t samples : {1u, 4u}) {
    double ms1 = 0, ms2 = 0;
    RenderStats st;
    auto a = render_scene(1, samples, &ms1, &st);
    auto b = render_scene(2, samples, &ms2);
    auto c = render_scene(7, samples);
    EXPECT_EQ(a, b) << "samples " << samples;
    EXPECT_EQ(a, c) << "samples " << samples;
    std::printf("3000 triangles, 256x256, %ux: %.1f ms on 1 thread, %.1f ms on 2 (quads shaded %llu)\n", samples, ms1,
                ms2, (unsigned long long)st.quads_shaded);
  }
}

TEST(Skipping, OccludedMeshShadesNothing) {
  ThreadPool pool(2);
  auto run = [&](bool with_mesh) {
    TestTarget t(fmt::R8G8B8A8_UNORM, 128, 128, fmt::D32_SFLOAT);
    TestDraw quad(128, 128), mesh(128, 128);
    quad.state.depth_test = quad.state.depth_write = true;
    quad.state.topology = Topology::TriangleStrip;
    quad.add(0, 0, 0.1f, 1); quad.add(128, 0, 0.1f, 1); quad.add(0, 128, 0.1f, 1); quad.add(128, 128, 0.1f, 1);
    mesh.state.depth_test = mesh.state.depth_write = true;
    std::mt19937 rng(2);
    for (int i = 0; i < 600; ++i) {
      float x = float(rng() % 120), y = float(rng() % 120);
      mesh.add(x, y, 0.6f, 1); mesh.add(x + 20, y, 0.5f, 1); mesh.add(x, y + 20, 0.7f, 1);
    }
    std::vector<TestDraw*> draws = {&quad};
    if (with_mesh) draws.push_back(&mesh);
    return render(pool, t, draws);
  };
  RenderStats a = run(false), b = run(true);
  EXPECT_EQ(b.quads_shaded, a.quads_shaded);
  EXPECT_EQ(b.quads_rasterized, a.quads_rasterized);  // rejected by hierarchical depth before any quad
  EXPECT_GT(b.blocks_depth_rejected, 600u);
  EXPECT_EQ(a.blocks_depth_rejected, 0u);
  EXPECT_EQ(b.primitives_in, a.primitives_in + 600);
  EXPECT_GT(a.quads_shaded, 0u);
}

TEST(Skipping, EarlyDepthKillsQuadsBeforeShading) {
  ThreadPool pool(1);
  TestTarget t(fmt::R8G8B8A8_UNORM, 64, 64, fmt::D16_UNORM);
  TestDraw near_tri(64, 64), far_tri(64, 64);
  for (TestDraw* d : {&near_tri, &far_tri}) d->state.depth_test = d->state.depth_write = true;
  // The far triangle is 0.01 behind, less than the 0.075 either one's depth
  // spans over a block's 8 rows: the depth ranges overlap in every block, so
  // hierarchical depth cannot reject; early depth must.
  near_tri.add(0, 0, 0.2f, 1); near_tri.add(64, 0, 0.2f, 1); near_tri.add(0, 64, 0.8f, 1);
  far_tri.add(0, 0, 0.21f, 1); far_tri.add(64, 0, 0.21f, 1); far_tri.add(0, 64, 0.81f, 1);
  RenderStats st = render(pool, t, {&near_tri, &far_tri});
  EXPECT_GT(st.quads_early_killed, 100u);
  EXPECT_EQ(st.quads_shaded + st.quads_early_killed, st.quads_rasterized);
}

TEST(Skipping, EmptyTilesAreSkipped) {
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 512, 512);
  TestDraw d(512, 512);
  d.add(70, 70, 0.5f, 1); d.add(80, 70, 0.5f, 1); d.add(70, 80, 0.5f, 1);
  RenderStats st = render(pool, t, {&d});
  EXPECT_EQ(st.tiles_touched, 1u);
  EXPECT_EQ(st.tiles_skipped, 63u);
}

TEST(Skipping, DontCareStoresWriteNothing) {
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 100, 70, fmt::D16_UNORM, true);
  std::fill(t.color->mem.begin(), t.color->mem.end(), 0xAB);
  std::fill(t.depth->mem.begin(), t.depth->mem.end(), 0xCD);
  std::fill(t.stencil->mem.begin(), t.stencil->mem.end(), 0xEF);
  auto c0 = t.color->mem, d0 = t.depth->mem, s0 = t.stencil->mem;
  t.rt.color[0].load = LoadOp::Clear;
  t.rt.color[0].store = StoreOp::DontCare;
  t.rt.depth.store = StoreOp::DontCare;
  t.rt.stencil.store = StoreOp::DontCare;
  TestDraw d(100, 70);
  d.state.depth_test = d.state.depth_write = true;
  d.add(0, 0, 0.5f, 1); d.add(200, 0, 0.5f, 1); d.add(0, 200, 0.5f, 1);
  render(pool, t, {&d});
  EXPECT_EQ(t.color->mem, c0);
  EXPECT_EQ(t.depth->mem, d0);
  EXPECT_EQ(t.stencil->mem, s0);
  // And Store writes exactly the render area.
  t.rt.color[0].store = StoreOp::Store;
  t.rt.area_x = 10; t.rt.area_y = 20; t.rt.area_width = 30; t.rt.area_height = 40;
  render(pool, t, {&d});
  for (uint32_t y = 0; y < 70; ++y)
    for (uint32_t x = 0; x < 100; ++x) {
      bool inside = x >= 10 && x < 40 && y >= 20 && y < 60;
      EXPECT_EQ(t.color->at(x, y)[0], inside ? 0 : 0xAB) << x << "," << y;
    }
  EXPECT_EQ(t.color->mem[t.color->s.row_pitch - 1], 0xAB);  // row padding untouched
}

// loadOp CLEAR and DONT_CARE read no attachment memory, storeOp DONT_CARE
// writes none: counted per tile and attachment.
TEST(Skipping, LoadsAndStoresOnlyWhereTheOpsAskForThem) {
  ThreadPool pool(2);
  auto run = [&](LoadOp color_load, LoadOp depth_load, StoreOp color_store, StoreOp depth_store) {
    TestTarget t(fmt::R8G8B8A8_UNORM, 128, 64, fmt::D16_UNORM, false);  // 2 x 1 tiles
    t.rt.color[0].load = color_load;
    t.rt.depth.load = depth_load;
    t.rt.color[0].store = color_store;
    t.rt.depth.store = depth_store;
    TestDraw d(128, 64);
    d.state.depth_test = d.state.depth_write = true;
    d.add(0, 0, 0.5f, 1); d.add(300, 0, 0.5f, 1); d.add(0, 300, 0.5f, 1);
    return render(pool, t, {&d});
  };
  RenderStats a = run(LoadOp::Clear, LoadOp::DontCare, StoreOp::Store, StoreOp::DontCare);
  EXPECT_EQ(a.tiles_touched, 2u);
  EXPECT_EQ(a.tile_loads, 0u);
  EXPECT_EQ(a.tile_stores, 2u);  // colour only
  RenderStats b = run(LoadOp::Load, LoadOp::Load, StoreOp::Store, StoreOp::Store);
  EXPECT_EQ(b.tile_loads, 4u);
  EXPECT_EQ(b.tile_stores, 4u);
  RenderStats c = run(LoadOp::DontCare, LoadOp::Clear, StoreOp::DontCare, StoreOp::DontCare);
  EXPECT_EQ(c.tile_loads, 0u);
  EXPECT_EQ(c.tile_stores, 0u);
}

// Opaque layers: `n` quads over the whole target (two triangles sharing the
// diagonal, colour = layer index / 16), each its own draw.
struct Layers {
  std::vector<std::unique_ptr<TestDraw>> draws;
  std::vector<TestDraw*> list() const {
    std::vector<TestDraw*> v;
    for (const auto& d : draws) v.push_back(d.get());
    return v;
  }
};
Layers opaque_layers(uint32_t n, uint32_t w, uint32_t h, float last_size = 1.0f) {
  Layers l;
  for (uint32_t i = 0; i < n; ++i) {
    auto d = std::make_unique<TestDraw>(w, h);
    const float c = float(i + 1) / 16.0f, e = i + 1 == n ? last_size : 1.0f;
    const double x1 = w * e, y1 = h * e;
    for (auto [x, y] : {std::pair{0.0, 0.0}, {x1, 0.0}, {x1, y1}, {0.0, 0.0}, {x1, y1}, {0.0, y1}})
      d->add(x, y, 0.5f, 1, c, 0.25f, 1 - c, 1);
    l.draws.push_back(std::move(d));
  }
  return l;
}

uint8_t unorm8(float v) { return uint8_t(std::lround(double(v) * 255.0)); }

// A primitive that covers a tile and overwrites every attachment there
// (opaque: no blending, full write mask, no discard, no stencil; depth ALWAYS
// and written, or none) makes everything binned before it in that tile
// invisible: those entries are not drawn and the tile is not even loaded. The
// image is the one of drawing everything, computed here.
TEST(Skipping, OpaqueLayersHideWhatIsUnderThem) {
  const uint32_t W = 200, H = 130;  // 4 x 3 tiles, the last row and column partly outside
  for (unsigned threads : {1u, 2u, 7u}) {
    SCOPED_TRACE(threads);
    ThreadPool pool(threads);
    TestTarget t(fmt::R8G8B8A8_UNORM, W, H);
    std::fill(t.color->mem.begin(), t.color->mem.end(), 0x11);
    Layers one = opaque_layers(1, W, H), many = opaque_layers(12, W, H);
    RenderStats a = render(pool, t, one.list());
    RenderStats b = render(pool, t, many.list());
    for (uint32_t y = 0; y < H; ++y)
      for (uint32_t x = 0; x < W; ++x) {
        const uint8_t* p = t.color->at(x, y);
        ASSERT_EQ(p[0], unorm8(12 / 16.0f)) << x << "," << y;
        ASSERT_EQ(p[2], unorm8(1 - 12 / 16.0f)) << x << "," << y;
      }
    EXPECT_EQ(b.quads_shaded, a.quads_shaded);  // one layer's quads, not twelve
    // 11 hidden layers x 12 tiles x the layer's one or two triangles binned there.
    EXPECT_GE(b.prims_overwritten, 11u * 12);
    EXPECT_LE(b.prims_overwritten, 11u * 12 * 2);
    EXPECT_EQ(b.tile_loads, 0u);                   // LoadOp LOAD, but nothing of it is visible
    EXPECT_EQ(a.tile_loads, 0u);
  }
}

// Everything that keeps an earlier entry visible, or observable, keeps it drawn.
TEST(Skipping, OverwriteSkipsOnlyWhatCannotBeSeen) {
  const uint32_t N = 128;
  ThreadPool pool(2);
  auto run = [&](auto change, float last_size = 1.0f, uint32_t layers = 4) {
    TestTarget t(fmt::R8G8B8A8_UNORM, N, N, fmt::D32_SFLOAT);
    Layers l = opaque_layers(layers, N, N, last_size);
    for (auto& d : l.draws) {
      d->state.depth_test = d->state.depth_write = true;
      d->state.depth_compare = CompareOp::Always;
      change(*d);
    }
    Renderer r(pool);
    r.begin(t.rt);
    for (auto& d : l.draws) r.draw(d->state, d->finish());
    r.end();
    return std::pair{r.stats(), r.query_counters(0)};
  };
  const uint64_t layer_quads = run([](TestDraw&) {}, 1.0f, 1).first.quads_shaded;
  EXPECT_GE(layer_quads, N * N / 4);
  auto [opaque, q0] = run([](TestDraw&) {});
  EXPECT_EQ(opaque.quads_shaded, layer_quads);
  EXPECT_GE(opaque.prims_overwritten, 3u * 4);
  // The counter can fail: blending, a partial write mask, a depth test other
  // than ALWAYS, no depth write and a stencil attachment each keep every layer.
  auto blend = run([](TestDraw& d) { d.state.blend[0].enable = true; });
  auto mask = run([](TestDraw& d) { d.state.blend[0].write_mask = 0x7; });
  auto less = run([](TestDraw& d) { d.state.depth_compare = CompareOp::LessOrEqual; });
  auto no_write = run([](TestDraw& d) { d.state.depth_write = false; });
  for (const auto& [st, q] : {blend, mask, no_write}) {
    EXPECT_EQ(st.quads_shaded, 4 * layer_quads);
    EXPECT_EQ(st.prims_overwritten, 0u);
  }
  EXPECT_EQ(less.first.prims_overwritten, 0u);
  // A query counting an earlier draw: that draw and all before it run.
  auto queried = run([](TestDraw& d) {
    if (d.verts[0].attr[0] < 0.1f) d.state.query_slot = 0;  // the first layer
  });
  EXPECT_EQ(queried.first.quads_shaded, 4 * layer_quads);
  EXPECT_EQ(queried.second.samples_passed, uint64_t(N) * N);
  // A last layer that leaves a border: the tiles it does not cover keep their layers.
  auto partial = run([](TestDraw&) {}, 0.75f);
  EXPECT_GT(partial.first.quads_shaded, layer_quads);
  EXPECT_LT(partial.first.quads_shaded, 4 * layer_quads);
}

TEST(Skipping, BinBudgetFlushesGiveTheSameImage) {
  const uint32_t N = 128;
  auto run = [&](const char* budget, LoadOp load, RenderStats* st) {
    if (budget) setenv("MOSAIC_BIN_BUDGET_MB", budget, 1);
    else unsetenv("MOSAIC_BIN_BUDGET_MB");
    ThreadPool pool(2);
    TestTarget t(fmt::R8G8B8A8_UNORM, N, N, fmt::D32_SFLOAT, false, 4);
    t.rt.color[0].load = load;
    t.rt.color[0].clear.f[1] = 0.5f;
    t.add_resolve();
    TestDraw d(N, N);
    random_scene(d, 20000, N, 9);
    *st = render(pool, t, {&d});
    unsetenv("MOSAIC_BIN_BUDGET_MB");
    std::vector<uint8_t> img(t.color->mem);
    img.insert(img.end(), t.resolve->mem.begin(), t.resolve->mem.end());
    return img;
  };
  RenderStats one, many;
  for (LoadOp load : {LoadOp::Clear, LoadOp::Load}) {
    auto a = run(nullptr, load, &one);
    auto b = run("1", load, &many);
    EXPECT_EQ(a, b);
    EXPECT_GT(many.tiles_touched, one.tiles_touched);  // several flushes happened
  }
}

}  // namespace
}  // namespace mosaic::raster::test

namespace mosaic::raster::test {
namespace {

// Everything at once: stencil, lines, points, clears, discard, 4x with resolve.
std::vector<uint8_t> render_mixed(unsigned threads) {
  ThreadPool pool(threads);
  const uint32_t N = 160;
  TestTarget t(fmt::B8G8R8A8_UNORM, N, N, fmt::D16_UNORM, true, 4);
  t.rt.color[0].load = LoadOp::Clear;
  t.add_resolve();
  TestDraw tris(N, N), lines(N, N), points(N, N), discard(N, N);
  random_scene(tris, 1500, N, 3);
  tris.state.stencil_test = true;
  tris.state.front.pass = StencilOp::IncrementWrap;
  tris.state.back.pass = StencilOp::Invert;
  tris.state.front.depth_fail = StencilOp::DecrementClamp;
  lines.state.topology = Topology::LineStrip;
  points.state.topology = Topology::PointList;
  std::mt19937 rng(4);
  for (int i = 0; i < 700; ++i) {
    float x = float(rng() % (N * 256)) / 256, y = float(rng() % (N * 256)) / 256;
    lines.add(x, y, 0.3f, 1, 1, 0, 0, 1);
    points.add(y, x, 0.2f, 1, 0, 1, 0, 1);
  }
  random_scene(discard, 500, N, 5);
  discard.fs.kind = TestStage::kDiscardLeft;
  discard.fs.discard_x = float(N) / 2;
  discard.state.interface.fragment_discards = true;
  Renderer r(pool);
  r.begin(t.rt);
  r.draw(tris.state, tris.finish());
  TexelValue c{};
  c.f[2] = 1;
  c.f[3] = 1;
  r.clear_color(0, c, Rect{30, 40, 50, 60});
  r.draw(lines.state, lines.finish());
  r.clear_depth_stencil(true, 0.4f, true, 9, Rect{70, 10, 80, 90});
  r.draw(points.state, points.finish());
  r.draw(discard.state, discard.finish());
  r.end();
  std::vector<uint8_t> img(t.color->mem);
  for (auto* m : {&t.depth->mem, &t.stencil->mem, &t.resolve->mem}) img.insert(img.end(), m->begin(), m->end());
  return img;
}

TEST(Determinism, MixedSceneBitIdenticalForAnyThreadCount) {
  auto a = render_mixed(1);
  EXPECT_EQ(a, render_mixed(2));
  EXPECT_EQ(a, render_mixed(7));
}

}  // namespace
}  // namespace mosaic::raster::test
