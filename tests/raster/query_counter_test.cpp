// Query counters of the renderer (DrawState::query_slot): samples that pass
// the depth test, fragment shader invocations and front-end counts of many
// depth-tested rectangles over many tiles, against a per-pixel depth model
// computed here, on 1, 2 and 7 threads, 1 and 4 samples, with hierarchical
// depth rejecting blocks.
#include <gtest/gtest.h>

#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

struct RectDraw {
  int x0, y0, x1, y1;
  float z;
};

TEST(QueryCounters, SamplesPassingMatchADepthModel) {
  const uint32_t N = 256;
  std::mt19937 rng(7);
  std::vector<RectDraw> rects;
  rects.push_back({0, 0, 200, 180, 0.25f});  // an early occluder: many later blocks are rejected whole
  for (int i = 0; i < 150; ++i) {
    int x0 = int(rng() % N), y0 = int(rng() % N);
    int x1 = std::min<int>(N, x0 + 1 + int(rng() % 90)), y1 = std::min<int>(N, y0 + 1 + int(rng() % 90));
    rects.push_back({x0, y0, x1, y1, float(rng() % 16) / 16.0f});
  }
  // The model: D32F depth, LESS, writes; every sample of a pixel alike.
  std::vector<float> depth(N * N, 1.0f);
  std::vector<uint64_t> passed;
  for (const RectDraw& r : rects) {
    uint64_t n = 0;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x)
        if (r.z < depth[size_t(y) * N + x]) {
          depth[size_t(y) * N + x] = r.z;
          ++n;
        }
    passed.push_back(n);
  }
  // Two slots per rectangle's draw would be the same thing; slot = draw index / 2
  // also checks that consecutive draws add into one slot.
  for (uint32_t samples : {1u, 4u})
    for (unsigned threads : {1u, 2u, 7u}) {
      SCOPED_TRACE(testing::Message() << samples << " samples, " << threads << " threads");
      ThreadPool pool(threads);
      TestTarget t(fmt::R8G8B8A8_UNORM, N, N, fmt::D32_SFLOAT, false, samples);
      std::vector<std::unique_ptr<TestDraw>> draws;
      Renderer r(pool);
      r.begin(t.rt);
      for (size_t i = 0; i < rects.size(); ++i) {
        auto d = std::make_unique<TestDraw>(N, N);
        const RectDraw& q = rects[i];
        d->fs.kind = TestStage::kConstant;
        d->add(q.x0, q.y0, q.z, 1);
        d->add(q.x1, q.y0, q.z, 1);
        d->add(q.x1, q.y1, q.z, 1);
        d->add(q.x0, q.y0, q.z, 1);
        d->add(q.x1, q.y1, q.z, 1);
        d->add(q.x0, q.y1, q.z, 1);
        d->state.depth_test = true;
        d->state.depth_write = true;
        d->state.depth_compare = CompareOp::Less;
        d->state.query_slot = uint32_t(i / 2);
        r.draw(d->state, d->finish());
        draws.push_back(std::move(d));
      }
      r.end();
      EXPECT_GT(r.stats().blocks_depth_rejected, 0u);
      for (size_t slot = 0; slot * 2 < rects.size(); ++slot) {
        uint64_t want = passed[slot * 2] + (slot * 2 + 1 < rects.size() ? passed[slot * 2 + 1] : 0);
        uint64_t draws_in_slot = slot * 2 + 1 < rects.size() ? 2 : 1;
        QueryCounters c = r.query_counters(uint32_t(slot));
        EXPECT_EQ(want * samples, c.samples_passed) << "slot " << slot;
        if (samples == 1) {  // early tests: the passing pixels only
          EXPECT_EQ(want, c.fs_invocations) << "slot " << slot;
        }
        EXPECT_EQ(6 * draws_in_slot, c.ia_vertices);
        EXPECT_EQ(2 * draws_in_slot, c.ia_primitives);
        EXPECT_EQ(6 * draws_in_slot, c.vs_invocations);
        EXPECT_EQ(2 * draws_in_slot, c.clip_invocations);
        EXPECT_EQ(2 * draws_in_slot, c.clip_primitives);
      }
      EXPECT_EQ(0u, r.query_counters(uint32_t(rects.size())).samples_passed);  // a slot no draw used
    }
}

TEST(QueryCounters, InputAssemblyWithPrimitiveRestart) {
  // A strip of 4 vertices (2 triangles), a restart, a strip of 3 (1 triangle):
  // 7 vertices assembled (the restart index is none), 3 primitives, vertex 0
  // used twice but shaded once per chunk by the post-transform cache.
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 64, 64);
  TestDraw d(64, 64);
  for (int i = 0; i < 7; ++i) d.add(8.0 * (i % 4), 8.0 * (i / 4) + 4.0 * (i % 2), 0.5f, 1);
  d.indices = {0, 1, 2, 3, 0xffffffffu, 4, 5, 0};
  d.state.topology = Topology::TriangleStrip;
  d.state.primitive_restart = true;
  d.state.query_slot = 0;
  Renderer r(pool);
  r.begin(t.rt);
  r.draw(d.state, d.finish());
  r.end();
  QueryCounters c = r.query_counters(0);
  EXPECT_EQ(7u, c.ia_vertices);
  EXPECT_EQ(3u, c.ia_primitives);
  EXPECT_EQ(6u, c.vs_invocations);
  EXPECT_EQ(3u, c.clip_invocations);
}

}  // namespace
}  // namespace mosaic::raster::test
