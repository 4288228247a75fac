// The draw pipeline end to end: topologies and primitive restart (also across
// chunk boundaries), culling, clipping (near plane, w near 0, NaN/Inf/1e30),
// scissor and empty draws, points and lines, polygon modes, vertex fetch,
// instancing, discard, clears inside a pass, multisampling and resolve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "draw_harness.h"

namespace mosaic::raster::test {
namespace {

// Hit counts per pixel: constant 1.0 with additive blending into R32_SFLOAT.
void count_hits(TestDraw& d) {
  d.fs.kind = TestStage::kConstant;
  d.fs.color[0] = fbits(1.0f);
  d.state.blend[0] = BlendAttachment{true, BlendFactor::One, BlendFactor::One, BlendOp::Add, BlendFactor::One,
                                     BlendFactor::One, BlendOp::Add, 0xf};
}

std::vector<float> hits(ThreadPool& pool, std::vector<TestDraw*> draws, uint32_t w, uint32_t h) {
  TestTarget t(fmt::R32_SFLOAT, w, h);
  t.rt.color[0].load = LoadOp::Clear;
  for (TestDraw* d : draws) count_hits(*d);
  render(pool, t, draws);
  std::vector<float> r;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) r.push_back(t.f32(x, y));
  return r;
}

float total(const std::vector<float>& v) {
  float s = 0;
  for (float x : v) s += x;
  return s;
}

// Random vertices on a 1/256 grid inside a w x h viewport, a random walk so
// that consecutive vertices make small triangles.
void random_vertices(TestDraw& d, std::mt19937& rng, int n, uint32_t w, uint32_t h) {
  int x = int(w) * 128, y = int(h) * 128;
  for (int i = 0; i < n; ++i) {
    x = std::clamp(x + std::uniform_int_distribution<int>(-1500, 1500)(rng), 0, int(w) * 256);
    y = std::clamp(y + std::uniform_int_distribution<int>(-1500, 1500)(rng), 0, int(h) * 256);
    d.add(x / 256.0, y / 256.0, 0.5f, 1.0f);
  }
}

// The same primitives as a list (the test's own assembly).
TestDraw as_list(const TestDraw& src, Topology list, const std::vector<std::vector<uint32_t>>& prims, uint32_t w,
                 uint32_t h) {
  TestDraw d(w, h);
  d.state.topology = list;
  d.verts = src.verts;
  for (auto& p : prims) d.indices.insert(d.indices.end(), p.begin(), p.end());
  return d;
}

TEST(Pipeline, StripsAndFansEqualTheirLists) {
  ThreadPool pool(2);
  std::mt19937 rng(3);
  for (Topology topo : {Topology::TriangleStrip, Topology::TriangleFan, Topology::LineStrip}) {
    TestDraw d(64, 64);
    d.state.topology = topo;
    random_vertices(d, rng, 3000, 64, 64);  // several chunks
    std::vector<std::vector<uint32_t>> prims;
    for (uint32_t i = 0; i + 2 < 3000 || (topo == Topology::LineStrip && i + 1 < 3000); ++i) {
      if (topo == Topology::TriangleStrip) prims.push_back(i % 2 ? std::vector<uint32_t>{i + 1, i, i + 2} : std::vector<uint32_t>{i, i + 1, i + 2});
      else if (topo == Topology::TriangleFan) prims.push_back({i + 1, i + 2, 0});
      else prims.push_back({i, i + 1});
    }
    TestDraw l = as_list(d, topo == Topology::LineStrip ? Topology::LineList : Topology::TriangleList, prims, 64, 64);
    auto a = hits(pool, {&d}, 64, 64), b = hits(pool, {&l}, 64, 64);
    EXPECT_GT(total(a), 100.0f);
    EXPECT_EQ(a, b) << "topology " << int(topo);
  }
}

TEST(Pipeline, PrimitiveRestartAcrossChunks) {
  ThreadPool pool(2);
  std::mt19937 rng(11);
  for (Topology topo : {Topology::TriangleStrip, Topology::TriangleFan, Topology::TriangleList, Topology::LineStrip,
                        Topology::LineList, Topology::PointList}) {
    TestDraw d(64, 64);
    d.state.topology = topo;
    d.state.primitive_restart = true;
    random_vertices(d, rng, 500, 64, 64);
    // Segments of random lengths (some too short for a primitive) separated by restarts.
    std::vector<std::vector<uint32_t>> segs;
    while (d.indices.size() < 6000) {
      std::vector<uint32_t> s(std::uniform_int_distribution<int>(0, 400)(rng));
      uint32_t cur = std::uniform_int_distribution<uint32_t>(0, 499)(rng);
      for (auto& v : s) v = cur = (cur + std::uniform_int_distribution<uint32_t>(1, 3)(rng)) % 500;
      segs.push_back(s);
      d.indices.insert(d.indices.end(), s.begin(), s.end());
      d.indices.push_back(0xffffffffu);
    }
    std::vector<std::vector<uint32_t>> prims;
    for (auto& s : segs) {
      uint32_t n = uint32_t(s.size());
      for (uint32_t i = 0; i < n; ++i) {
        switch (topo) {
          case Topology::TriangleStrip:
            if (i + 2 < n) prims.push_back(i % 2 ? std::vector<uint32_t>{s[i + 1], s[i], s[i + 2]} : std::vector<uint32_t>{s[i], s[i + 1], s[i + 2]});
            break;
          case Topology::TriangleFan: if (i + 2 < n) prims.push_back({s[i + 1], s[i + 2], s[0]}); break;
          case Topology::TriangleList: if (i % 3 == 0 && i + 2 < n) prims.push_back({s[i], s[i + 1], s[i + 2]}); break;
          case Topology::LineStrip: if (i + 1 < n) prims.push_back({s[i], s[i + 1]}); break;
          case Topology::LineList: if (i % 2 == 0 && i + 1 < n) prims.push_back({s[i], s[i + 1]}); break;
          case Topology::PointList: prims.push_back({s[i]}); break;
          default: break;  // adjacency topologies: only with a geometry stage, not drawn here
        }
      }
    }
    Topology lt = topo == Topology::LineStrip || topo == Topology::LineList ? Topology::LineList
                  : topo == Topology::PointList ? Topology::PointList : Topology::TriangleList;
    TestDraw l = as_list(d, lt, prims, 64, 64);
    auto a = hits(pool, {&d}, 64, 64), b = hits(pool, {&l}, 64, 64);
    EXPECT_GT(total(a), 10.0f);
    EXPECT_EQ(a, b) << "topology " << int(topo);
  }
}

TEST(Pipeline, CullModesAndFrontFace) {
  ThreadPool pool(1);
  for (int cull = 0; cull < 4; ++cull)
    for (bool cw_front : {false, true})
      for (bool ccw_tri : {false, true}) {
        TestDraw d(16, 16);
        d.state.cull_mode = CullMode(cull);
        d.state.front_face_clockwise = cw_front;
        // (2,2) -> (14,2) -> (2,14) is clockwise on screen (y down).
        if (ccw_tri) { d.add(2, 2, 0.5f, 1); d.add(2, 14, 0.5f, 1); d.add(14, 2, 0.5f, 1); }
        else { d.add(2, 2, 0.5f, 1); d.add(14, 2, 0.5f, 1); d.add(2, 14, 0.5f, 1); }
        bool front = cw_front ? !ccw_tri : ccw_tri;
        bool culled = (front && (cull & 1)) || (!front && (cull & 2));
        auto h = hits(pool, {&d}, 16, 16);
        EXPECT_EQ(total(h) > 0, !culled) << cull << cw_front << ccw_tri;
      }
}

TEST(Pipeline, NearPlaneClippingKeepsOnlyTheVisiblePart) {
  ThreadPool pool(2);
  TestTarget t(fmt::R32G32B32A32_SFLOAT, 64, 64);
  t.rt.color[0].load = LoadOp::Clear;
  t.rt.color[0].clear.f[3] = -1;
  TestDraw d(64, 64);
  // Varyings carry clip z and w (linear in clip space, so interpolation gives them per pixel).
  auto v = [&](float x, float y, float z, float w) { d.add_clip(x, y, z, w, z, w, 0, 1); };
  v(-0.9f, -0.9f, 0.5f, 1.0f);
  v(0.9f, -0.5f, -2.0f, 0.2f);   // behind the near plane
  v(-0.5f, 0.9f, -0.1f, -1.0f);  // behind the eye (w < 0)
  render(pool, t, {&d});
  int drawn = 0;
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      TexelValue c = t.texel(x, y);
      if (c.f[3] == -1) continue;
      ++drawn;
      EXPECT_GE(c.f[0], -1e-4f * std::fabs(c.f[1])) << x << "," << y;  // z >= 0
      EXPECT_GT(c.f[1], 0.0f);
    }
  EXPECT_GT(drawn, 20);
  EXPECT_EQ(t.texel(2, 2).f[3], 1.0f);  // next to the visible vertex
}

TEST(Pipeline, DegenerateCoordinatesNeverCrashOrHang) {
  ThreadPool pool(2);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  float bad[] = {nan, inf, -inf, 1e30f, -1e30f, 1e-30f, 0.0f, -0.0f, 3e38f};
  std::mt19937 rng(1);
  TestDraw d(64, 64);
  for (int i = 0; i < 3000; ++i) {
    float p[4];
    for (float& c : p) c = (rng() % 3) ? std::uniform_real_distribution<float>(-2, 2)(rng) : bad[rng() % 9];
    d.add_clip(p[0], p[1], p[2], p[3]);
  }
  auto h = hits(pool, {&d}, 64, 64);
  for (float x : h) EXPECT_TRUE(std::isfinite(x));
  // NaN and infinite positions discard the primitive.
  TestDraw n(16, 16);
  n.add_clip(nan, 0, 0.5f, 1); n.add_clip(1, -1, 0.5f, 1); n.add_clip(-1, 1, 0.5f, 1);
  n.add_clip(-1, -1, 0.5f, 1); n.add_clip(inf, -1, 0.5f, 1); n.add_clip(-1, 1, 0.5f, 1);
  EXPECT_EQ(total(hits(pool, {&n}, 16, 16)), 0.0f);
  // A vertex at 1e30 is clipped by the guard band: the rest of the triangle is drawn,
  // the same as with the vertex 1e6 pixels away in that direction (both cover the whole target).
  TestDraw far(16, 16);
  far.add_clip(-1, -1, 0.5f, 1); far.add_clip(1e30f, -1, 0.5f, 1); far.add_clip(-1, 1e30f, 0.5f, 1);
  auto fh = hits(pool, {&far}, 16, 16);
  EXPECT_EQ(total(fh), 256.0f);
  // w tiny and positive: a point at infinity, clipped, no crash.
  TestDraw tiny(16, 16);
  tiny.add_clip(-1, -1, 0.5f, 1); tiny.add_clip(1e-3f, 1e-3f, 1e-38f, 1e-38f); tiny.add_clip(-1, 1, 0.5f, 1);
  auto th = hits(pool, {&tiny}, 16, 16);
  EXPECT_GT(total(th), 0.0f);
}

TEST(Pipeline, ZeroScissorAndEmptyDraws) {
  ThreadPool pool(2);
  TestDraw d(16, 16);
  d.add(0, 0, 0.5f, 1); d.add(32, 0, 0.5f, 1); d.add(0, 32, 0.5f, 1);
  d.state.scissors[0] = Rect{4, 4, 0, 5};
  EXPECT_EQ(total(hits(pool, {&d}, 16, 16)), 0.0f);
  d.state.scissors[0] = Rect{4, 4, 3, 2};
  EXPECT_EQ(total(hits(pool, {&d}, 16, 16)), 6.0f);
  TestDraw e(16, 16);
  e.add(0, 0, 0.5f, 1); e.add(32, 0, 0.5f, 1);  // not a whole triangle
  EXPECT_EQ(total(hits(pool, {&e}, 16, 16)), 0.0f);
  TestDraw z(16, 16);  // no vertices at all; instance count 0
  EXPECT_EQ(total(hits(pool, {&z}, 16, 16)), 0.0f);
  d.state.scissors[0] = Rect{0, 0, 16, 16};
  d.call.instance_count = 0;
  TestTarget t(fmt::R32_SFLOAT, 16, 16);
  count_hits(d);
  Renderer r(pool);
  r.begin(t.rt);
  DrawCall c = d.finish();
  c.instance_count = 0;
  r.draw(d.state, c);
  r.end();
  EXPECT_EQ(r.stats().primitives_in, 0u);
}

TEST(Pipeline, PointsAndLines) {
  ThreadPool pool(1);
  TestDraw p(16, 16);
  p.state.topology = Topology::PointList;
  p.add(5.5, 7.5, 0.5f, 1); p.add(0.5, 0.5, 0.5f, 1); p.add(15.5, 15.5, 0.5f, 1); p.add(8.0, 8.0, 0.5f, 1);
  auto h = hits(pool, {&p}, 16, 16);
  EXPECT_EQ(total(h), 4.0f);  // the point on a pixel corner covers one pixel: (7, 7), by the top-left rule
  EXPECT_EQ(h[7 * 16 + 5], 1.0f);
  EXPECT_EQ(h[0], 1.0f);
  EXPECT_EQ(h[255], 1.0f);
  EXPECT_EQ(h[7 * 16 + 7], 1.0f);

  TestDraw l(16, 16);
  l.state.topology = Topology::LineList;
  l.add(2.5, 4.5, 0.5f, 1); l.add(12.5, 4.5, 0.5f, 1);  // x-major: pixels 2..11 of row 4
  l.add(9.5, 6.5, 0.5f, 1); l.add(9.5, 14.5, 0.5f, 1);  // y-major: rows 6..13 of column 9
  h = hits(pool, {&l}, 16, 16);
  EXPECT_EQ(total(h), 18.0f);
  for (int x = 2; x < 12; ++x) EXPECT_EQ(h[4 * 16 + x], 1.0f) << x;
  for (int y = 6; y < 14; ++y) EXPECT_EQ(h[y * 16 + 9], 1.0f) << y;

  // A diagonal Bresenham line strip: one pixel per column it crosses
  // (x-major), no gaps or doubles (default lines are rectangles, which may
  // cover two pixels of a column: tests/raster/line_test.cpp).
  TestDraw s(32, 32);
  s.state.topology = Topology::LineStrip;
  s.state.line.mode = LineMode::Bresenham;
  s.add(1.5, 1.5, 0.5f, 1); s.add(30.5, 10.5, 0.5f, 1); s.add(10.5, 30.5, 0.5f, 1);
  h = hits(pool, {&s}, 32, 32);
  for (float v : h) EXPECT_LE(v, 1.0f);
  for (int x = 1; x < 20; ++x) {
    float col = 0;
    for (int y = 0; y < 12; ++y) col += h[y * 32 + x];
    EXPECT_EQ(col, 1.0f) << "column " << x;
  }
}

TEST(Pipeline, PolygonModes) {
  ThreadPool pool(1);
  TestDraw f(32, 32);
  f.add(4.5, 4.5, 0.5f, 1); f.add(27.5, 4.5, 0.5f, 1); f.add(4.5, 27.5, 0.5f, 1);
  float filled = total(hits(pool, {&f}, 32, 32));
  f.state.polygon_mode = PolygonMode::Line;
  auto h = hits(pool, {&f}, 32, 32);
  EXPECT_GT(total(h), 50.0f);
  EXPECT_LT(total(h), filled / 2);
  EXPECT_EQ(h[10 * 32 + 10], 0.0f);  // interior
  EXPECT_GE(h[4 * 32 + 15], 1.0f);   // top edge
  f.state.polygon_mode = PolygonMode::Point;
  h = hits(pool, {&f}, 32, 32);
  EXPECT_EQ(total(h), 3.0f);
  EXPECT_EQ(h[4 * 32 + 27], 1.0f);
  f.state.cull_mode = CullMode::Front;  // clockwise = back with the default front face: kept
  EXPECT_EQ(total(hits(pool, {&f}, 32, 32)), 3.0f);
  f.state.cull_mode = CullMode::Back;
  EXPECT_EQ(total(hits(pool, {&f}, 32, 32)), 0.0f);
}

TEST(Pipeline, VertexFetchFormatsOutOfRangeAndInstancing) {
  ThreadPool pool(1);
  TestTarget t(fmt::R32G32B32A32_SFLOAT, 8, 8);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw d(8, 8);
  // Attribute 1 from a second binding: R8G8B8A8_UNORM per instance (divisor 2), and
  // instance 3 reads past the buffer (zeros).
  d.state.binding_count = 2;
  d.state.bindings[1] = VertexBinding{4, true, 2};
  d.state.attributes[1] = VertexAttribute{1, 1, fmt::R8G8B8A8_UNORM, 0};
  const uint8_t inst[8] = {255, 0, 51, 255, 0, 255, 102, 128};
  // Instance i moves the triangle? The vertex shader is a pass-through, so all
  // instances overlap: the last instance wins; make it the out-of-range one.
  d.add(0, 0, 0.5f, 1); d.add(16, 0, 0.5f, 1); d.add(0, 16, 0.5f, 1);
  DrawCall& c = d.finish();
  c.vertex_buffers[1] = inst;
  c.vertex_buffer_sizes[1] = sizeof(inst);
  for (uint32_t n : {1u, 3u, 5u}) {
    c.instance_count = n;
    Renderer r(pool);
    r.begin(t.rt);
    r.draw(d.state, c);
    r.end();
    TexelValue v = t.texel(1, 1);
    uint32_t last = n - 1, elem = last / 2;
    if (elem < 2) {
      EXPECT_EQ(v.f[0], inst[elem * 4] / 255.0f);
      EXPECT_EQ(v.f[2], inst[elem * 4 + 2] / 255.0f);
      EXPECT_EQ(v.f[3], inst[elem * 4 + 3] / 255.0f);
    } else {
      for (int k = 0; k < 4; ++k) EXPECT_EQ(v.f[k], 0.0f);
    }
    EXPECT_EQ(r.stats().vertices_shaded, 3u * n);
  }
  // A format without B and A, from a null buffer (nullDescriptor) and past a
  // buffer's end: zero with the missing B, A substituted as (0, 1).
  d.state.attributes[1].format = fmt::R32G32_SFLOAT;
  const float two[2] = {0.25f, 0.75f};
  for (const float* buf : {static_cast<const float*>(nullptr), two}) {
    c.vertex_buffers[1] = reinterpret_cast<const uint8_t*>(buf);
    c.vertex_buffer_sizes[1] = buf ? sizeof(two) : 0;
    c.instance_count = buf ? 3 : 1;  // with the buffer: instance 2 reads element 1, past its 8 bytes
    Renderer r(pool);
    r.begin(t.rt);
    r.draw(d.state, c);
    r.end();
    TexelValue v = t.texel(1, 1);
    EXPECT_EQ(v.f[0], 0.0f);
    EXPECT_EQ(v.f[1], 0.0f);
    EXPECT_EQ(v.f[2], 0.0f);
    EXPECT_EQ(v.f[3], 1.0f);
  }
}

TEST(Pipeline, PostTransformCacheShadesEachIndexOnce) {
  ThreadPool pool(1);
  TestDraw d(32, 32);
  for (int i = 0; i < 16; ++i) d.add(i * 2.0, (i % 2) * 30.0, 0.5f, 1);
  for (int rep = 0; rep < 10; ++rep)
    for (uint32_t i = 0; i + 2 < 16; ++i) d.indices.insert(d.indices.end(), {i, i + 1, i + 2});
  d.finish().vertex_offset = 0;
  TestTarget t(fmt::R32_SFLOAT, 32, 32);
  RenderStats st = render(pool, t, {&d});
  EXPECT_EQ(st.vertices_shaded, 16u);
  EXPECT_EQ(st.primitives_in, 140u);
}

TEST(Pipeline, DiscardUsesLateDepth) {
  ThreadPool pool(1);
  TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16, fmt::D32_SFLOAT);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw d(16, 16);
  d.fs.kind = TestStage::kDiscardLeft;
  d.fs.discard_x = 8;
  d.state.interface.fragment_discards = true;
  d.state.depth_test = d.state.depth_write = true;
  d.add(0, 0, 0.25f, 1, 1, 0, 0, 1); d.add(32, 0, 0.25f, 1, 1, 0, 0, 1); d.add(0, 32, 0.25f, 1, 1, 0, 0, 1);
  render(pool, t, {&d});
  EXPECT_EQ(t.color->at(3, 3)[0], 0);
  EXPECT_EQ(decode_depth(fmt::D32_SFLOAT, t.depth->at(3, 3)), 1.0f);
  EXPECT_EQ(t.color->at(10, 3)[0], 255);
  EXPECT_EQ(decode_depth(fmt::D32_SFLOAT, t.depth->at(10, 3)), 0.25f);
}

TEST(Pipeline, FragDepthFromTheShader) {
  ThreadPool pool(1);
  TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16, fmt::D32_SFLOAT);
  TestDraw d(16, 16);
  d.fs.kind = TestStage::kFragDepth;
  d.state.interface.fragment_writes_depth = true;
  d.state.depth_test = d.state.depth_write = true;
  d.state.depth_compare = CompareOp::Always;
  d.add(0, 0, 0.25f, 1, 0.625f); d.add(32, 0, 0.25f, 1, 0.625f); d.add(0, 32, 0.25f, 1, 0.625f);
  render(pool, t, {&d});
  EXPECT_EQ(decode_depth(fmt::D32_SFLOAT, t.depth->at(5, 5)), 0.625f);
}

TEST(Pipeline, ClearsAreOrderedWithDraws) {
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 128, 128, fmt::D16_UNORM, true);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw a(128, 128), b(128, 128);
  a.add(0, 0, 0.5f, 1, 1, 0, 0, 1); a.add(256, 0, 0.5f, 1, 1, 0, 0, 1); a.add(0, 256, 0.5f, 1, 1, 0, 0, 1);
  b.add(0, 0, 0.5f, 1, 0, 0, 1, 1); b.add(64, 0, 0.5f, 1, 0, 0, 1, 1); b.add(0, 64, 0.5f, 1, 0, 0, 1, 1);
  Renderer r(pool);
  r.begin(t.rt);
  r.draw(a.state, a.finish());
  TexelValue green{};
  green.f[1] = 1;
  green.f[3] = 1;
  r.clear_color(0, green, Rect{10, 10, 100, 100});
  r.clear_depth_stencil(true, 0.75f, true, 0x42, Rect{20, 20, 10, 10});
  r.draw(b.state, b.finish());
  r.end();
  EXPECT_EQ(t.color->at(5, 5)[2], 255);    // b over everything
  EXPECT_EQ(t.color->at(50, 50)[1], 255);  // the clear over a
  EXPECT_EQ(t.color->at(50, 50)[2], 0);
  EXPECT_EQ(t.color->at(120, 120)[0], 255);  // a only
  EXPECT_EQ(t.color->at(120, 120)[1], 0);
  EXPECT_EQ(*t.stencil->at(25, 25), 0x42);
  EXPECT_EQ(*t.stencil->at(35, 35), 0);
  EXPECT_EQ(decode_depth(fmt::D16_UNORM, t.depth->at(25, 25)), 0.75f * 0 + float(std::floor(0.75 * 65535 + 0.5)) / 65535.0f);
}

TEST(Pipeline, MultisampleResolveAlphaToCoverageAndSampleMask) {
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16, 0, false, 4);
  t.rt.color[0].load = LoadOp::Clear;
  t.add_resolve();
  TestDraw d(16, 16);
  // The vertical edge x = 8.5 splits pixel 8's samples 2:2 (x offsets .375 .875 .125 .625).
  d.add(-8, -8, 0.5f, 1, 1, 1, 1, 1); d.add(8.5, -8, 0.5f, 1, 1, 1, 1, 1); d.add(8.5, 40, 0.5f, 1, 1, 1, 1, 1);
  d.add(-8, -8, 0.5f, 1, 1, 1, 1, 1); d.add(8.5, 40, 0.5f, 1, 1, 1, 1, 1); d.add(-8, 40, 0.5f, 1, 1, 1, 1, 1);
  render(pool, t, {&d});
  EXPECT_EQ(t.resolve->at(3, 3)[0], 255);
  EXPECT_EQ(t.resolve->at(8, 3)[0], 128);  // (255 + 255 + 0 + 0) / 4, rounded
  EXPECT_EQ(t.resolve->at(9, 3)[0], 0);
  EXPECT_EQ(t.color->at(8, 3, 0, 0, 0)[0], 255);  // sample 0 at x .375
  EXPECT_EQ(t.color->at(8, 3, 0, 0, 1)[0], 0);    // sample 1 at x .875

  TestTarget m(fmt::R8G8B8A8_UNORM, 16, 16, 0, false, 4);
  m.rt.color[0].load = LoadOp::Clear;
  TestDraw e(16, 16);
  e.state.sample_mask = 0x5;
  e.add(0, 0, 0.5f, 1, 1, 1, 1, 1); e.add(32, 0, 0.5f, 1, 1, 1, 1, 1); e.add(0, 32, 0.5f, 1, 1, 1, 1, 1);
  render(pool, m, {&e});
  for (uint32_t s = 0; s < 4; ++s) EXPECT_EQ(m.color->at(4, 4, 0, 0, s)[0], (0x5 >> s) & 1 ? 255 : 0) << s;

  TestTarget a(fmt::R8G8B8A8_UNORM, 16, 16, 0, false, 4);
  a.rt.color[0].load = LoadOp::Clear;
  TestDraw f(16, 16);
  f.state.alpha_to_coverage = true;
  f.add(0, 0, 0.5f, 1, 1, 1, 1, 0.5f); f.add(32, 0, 0.5f, 1, 1, 1, 1, 0.5f); f.add(0, 32, 0.5f, 1, 1, 1, 1, 0.5f);
  render(pool, a, {&f});
  int covered = 0;
  for (uint32_t s = 0; s < 4; ++s) covered += a.color->at(4, 4, 0, 0, s)[0] == 255;
  EXPECT_EQ(covered, 2);
}

}  // namespace
}  // namespace mosaic::raster::test

namespace mosaic::raster::test {
namespace {

int failing_fragment(const abi::CompiledStage*, const abi::Resources*, abi::SimdGroup*) { return 7; }

TEST(Pipeline, ShaderErrorsAreReported) {
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 16, 16);
  TestDraw d(16, 16);
  d.add(0, 0, 0.5f, 1); d.add(32, 0, 0.5f, 1); d.add(0, 32, 0.5f, 1);
  Renderer r(pool);
  r.begin(t.rt);
  r.draw(d.state, d.finish());
  r.end();
  EXPECT_EQ(r.status(), 0);
  d.state.fragment.run_simd_group = failing_fragment;
  r.begin(t.rt);
  r.draw(d.state, d.finish());
  r.end();
  EXPECT_EQ(r.status(), 7);
}

}  // namespace
}  // namespace mosaic::raster::test

namespace mosaic::raster::test {
namespace {

TEST(Pipeline, DepthOnlyPassWithoutFragmentShader) {
  ThreadPool pool(2);
  TestTarget t(fmt::R8G8B8A8_UNORM, 32, 32, fmt::X8_D24_UNORM_PACK32);
  std::fill(t.color->mem.begin(), t.color->mem.end(), 0x11);
  auto before = t.color->mem;
  TestDraw d(32, 32);
  d.state.fragment = abi::StageEntry{};
  d.state.depth_test = d.state.depth_write = true;
  d.add(0, 0, 0.375f, 1); d.add(64, 0, 0.375f, 1); d.add(0, 64, 0.375f, 1);
  RenderStats st = render(pool, t, {&d});
  EXPECT_EQ(t.color->mem, before);
  uint8_t want[4];
  encode_depth(fmt::X8_D24_UNORM_PACK32, 0.375f, want);
  EXPECT_EQ(std::memcmp(t.depth->at(7, 9), want, 4), 0);
  EXPECT_EQ(st.quads_shaded, 0u);
  EXPECT_GT(st.quads_rasterized, 0u);
}

}  // namespace
}  // namespace mosaic::raster::test

namespace mosaic::raster::test {
namespace {

struct GroupLog {
  uint32_t calls = 0, exec = 0, helper = 0;
};
GroupLog g_log;
int logging_fragment(const abi::CompiledStage* st, const abi::Resources* r, abi::SimdGroup* g) {
  g_log.calls++;
  g_log.exec |= g->exec_mask;
  g_log.helper |= g->helper_mask;
  return test_fragment(st, r, g);
}

TEST(Pipeline, QuadsCarryHelperLanes) {
  ThreadPool pool(1);
  TestTarget t(fmt::R8G8B8A8_UNORM, 8, 8);
  t.rt.color[0].load = LoadOp::Clear;
  TestDraw d(8, 8);
  d.state.fragment.run_simd_group = logging_fragment;
  // A small triangle covering only pixel (3, 3): the lower right of quad (2, 2).
  d.add(3.2, 3.2, 0.5f, 1, 1, 1, 1, 1); d.add(3.9, 3.2, 0.5f, 1, 1, 1, 1, 1); d.add(3.2, 3.9, 0.5f, 1, 1, 1, 1, 1);
  g_log = GroupLog{};
  render(pool, t, {&d});
  EXPECT_EQ(g_log.calls, 1u);
  EXPECT_EQ(g_log.exec | g_log.helper, 0xfu);  // the whole quad runs
  EXPECT_EQ(g_log.exec, 0x8u);    // lane 3 = pixel (3, 3) is live
  EXPECT_EQ(g_log.helper, 0x7u);  // lanes 0..2 are helpers
  EXPECT_EQ(t.color->at(3, 3)[0], 255);
  EXPECT_EQ(t.color->at(2, 2)[0], 0);  // helpers write nothing
  EXPECT_EQ(t.color->at(2, 3)[0], 0);
}

}  // namespace
}  // namespace mosaic::raster::test
