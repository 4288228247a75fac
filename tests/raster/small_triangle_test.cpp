// The front end's and rasterizer's paths for small primitives: dense draws of
// tiny triangles (setup's early sample test, the one-quad rasterization path,
// hierarchical depth in it, a draw big enough for big chunks) against an independent __int128 evaluation of
// every sample; snapping against a reference rounding; and the word-format
// vertex fetch against the words and defaults computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "draw_harness.h"
#include "raster/draw_internal.h"

namespace mosaic::raster::test {
namespace {

using i128 = __int128;

// Is sample (sx, sy) (1/256 pixel units) inside triangle (X, Y) by the top-left rule?
bool ref_covered(const int64_t X[3], const int64_t Y[3], int64_t sx, int64_t sy) {
  const i128 d = i128(X[1] - X[0]) * (Y[2] - Y[0]) - i128(Y[1] - Y[0]) * (X[2] - X[0]);
  if (d == 0) return false;
  int idx[3] = {0, 1, 2};
  if (d < 0) std::swap(idx[1], idx[2]);
  for (int e = 0; e < 3; ++e) {
    const int a = idx[e], b = idx[(e + 1) % 3];
    const i128 v = i128(X[b] - X[a]) * (sy - Y[a]) - i128(Y[b] - Y[a]) * (sx - X[a]);
    if (v > 0) continue;
    if (v < 0) return false;
    const int64_t gx = -(Y[b] - Y[a]), gy = X[b] - X[a];
    if (!(gx > 0 || (gx == 0 && gy > 0))) return false;
  }
  return true;
}

struct Tri {
  int64_t X[3], Y[3];
};

// Triangles of at most a few pixels, many within one 2x2 quad, many on tile
// (64) and quad boundaries, some degenerate, over a w x h area.
std::vector<Tri> small_triangles(std::mt19937& rng, int n, int64_t w, int64_t h) {
  auto U = [&](int64_t lo, int64_t hi) { return std::uniform_int_distribution<int64_t>(lo, hi)(rng); };
  std::vector<Tri> out;
  for (int k = 0; k < n; ++k) {
    Tri t;
    int64_t cx = U(0, w * 256), cy = U(0, h * 256);
    if (k % 4 == 1) cx = U(0, w / 64) * 64 * 256 + U(-200, 200);  // across a tile edge
    if (k % 4 == 2) cy = U(0, h / 2) * 2 * 256 + U(-100, 100);    // across a quad edge
    const int64_t r = k % 3 == 0 ? 100 : k % 3 == 1 ? 300 : 600;
    for (int i = 0; i < 3; ++i) {
      t.X[i] = cx + U(-r, r);
      t.Y[i] = cy + U(-r, r);
    }
    if (k % 17 == 0) t.X[2] = t.X[1], t.Y[2] = t.Y[1];  // degenerate
    if (k % 13 == 0) t.Y[1] = t.Y[0] = (cy / 256) * 256 + 128;  // horizontal edge on the centres
    out.push_back(t);
  }
  return out;
}

// Draws `tris` in one draw, each writing its flat id (1-based) into R32_UINT;
// with `depth`, each at its own depth (LESS, written) into D32_SFLOAT.
// Compares every sample with the reference: the last triangle covering it,
// or with depth the one of least depth.
void check_small(ThreadPool& pool, const std::vector<Tri>& tris, const std::vector<float>& z, uint32_t w, uint32_t h,
                 uint32_t samples, bool depth) {
  TestTarget t(fmt::R32_UINT, w, h, depth ? fmt::D32_SFLOAT : 0, false, samples);
  t.rt.color[0].load = LoadOp::Clear;
  t.rt.clear_depth = 1.0f;
  TestDraw d(256, 256);  // a power-of-two viewport keeps the 1/256 positions exact
  d.state.scissors[0] = Rect{0, 0, w, h};
  d.state.interface.varyings[0].interpolation = Interpolation::Flat;
  if (depth) {
    d.state.depth_test = true;
    d.state.depth_write = true;
    d.state.depth_compare = CompareOp::Less;
  }
  for (size_t k = 0; k < tris.size(); ++k)
    for (int i = 0; i < 3; ++i)
      d.add(double(tris[k].X[i]) / 256.0, double(tris[k].Y[i]) / 256.0, z[k], 1.0f, bitsf(uint32_t(k + 1)));
  render(pool, t, {&d});

  const size_t n = size_t(w) * h * samples;
  std::vector<uint32_t> want(n, 0);
  std::vector<float> best(n, 1.0f);
  static const int64_t off1[1][2] = {{128, 128}};
  static const int64_t off4[4][2] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};
  for (size_t k = 0; k < tris.size(); ++k) {
    const Tri& tr = tris[k];
    const int64_t x0 = std::max<int64_t>(0, *std::min_element(tr.X, tr.X + 3) / 256 - 1);
    const int64_t x1 = std::min<int64_t>(w - 1, *std::max_element(tr.X, tr.X + 3) / 256 + 1);
    const int64_t y0 = std::max<int64_t>(0, *std::min_element(tr.Y, tr.Y + 3) / 256 - 1);
    const int64_t y1 = std::min<int64_t>(h - 1, *std::max_element(tr.Y, tr.Y + 3) / 256 + 1);
    for (int64_t y = y0; y <= y1; ++y)
      for (int64_t x = x0; x <= x1; ++x)
        for (uint32_t s = 0; s < samples; ++s) {
          const int64_t* o = samples == 1 ? off1[0] : off4[s];
          if (!ref_covered(tr.X, tr.Y, x * 256 + o[0], y * 256 + o[1])) continue;
          const size_t i = (size_t(y) * w + size_t(x)) * samples + s;
          if (depth && !(z[k] < best[i])) continue;
          best[i] = z[k];
          want[i] = uint32_t(k + 1);
        }
  }
  int64_t bad = 0, covered = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x)
      for (uint32_t s = 0; s < samples; ++s) {
        const uint32_t e = want[(size_t(y) * w + x) * samples + s];
        covered += e != 0;
        if (t.u32(x, y, s) != e && bad++ < 5)
          ADD_FAILURE() << "sample " << x << "," << y << "," << s << ": triangle " << t.u32(x, y, s) << ", want " << e;
      }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(covered, int64_t(n / 10));  // the draw covered a good part of the target
}

TEST(SmallTriangles, DenseDrawMatchesExactEvaluation) {
  std::mt19937 rng(4321);
  for (unsigned threads : {1u, 3u})
    for (uint32_t samples : {1u, 4u}) {
      ThreadPool pool(threads);
      const uint32_t w = 150, h = 134;  // partial tiles at the right and bottom
      std::vector<Tri> tris = small_triangles(rng, 12000, w, h);
      std::vector<float> z(tris.size(), 0.5f);
      check_small(pool, tris, z, w, h, samples, false);
    }
}

TEST(SmallTriangles, DepthTestedDenseDrawMatchesExactEvaluation) {
  std::mt19937 rng(99);
  for (uint32_t samples : {1u, 4u}) {
    ThreadPool pool(2);
    const uint32_t w = 130, h = 70;
    std::vector<Tri> tris = small_triangles(rng, 8000, w, h);
    // Distinct depths in a random order; the second half of the draw nearer,
    // so that hierarchical depth rejects whole blocks of later triangles.
    const size_t n = tris.size(), half = n / 2;
    std::vector<float> z(n);
    for (size_t k = 0; k < n; ++k) z[k] = float(k < half ? n - half + 1 + k : 1 + k - half) / float(n + 1);
    std::shuffle(z.begin(), z.begin() + half, rng);
    std::shuffle(z.begin() + half, z.end(), rng);
    check_small(pool, tris, z, w, h, samples, true);
  }
}

// A draw of more than 64 x 4096 triangles, which the renderer cuts into
// chunks of 4096 (fewer vertices shaded twice): the same exact coverage.
TEST(SmallTriangles, BigDrawMatchesExactEvaluation) {
  std::mt19937 rng(2024);
  ThreadPool pool(2);
  const uint32_t w = 256, h = 200;
  std::vector<Tri> tris = small_triangles(rng, 64 * 4096 + 3001, w, h);
  std::vector<float> z(tris.size(), 0.5f);
  check_small(pool, tris, z, w, h, 1, false);
}

// Round half to even of v * 256, clamped to the guard band (NaN: its low end).
int64_t ref_snap(double v) {
  const int64_t lim = int64_t(1) << (detail::kGuardBits + detail::kSubPixelBits);
  const double s = v * 256.0;
  if (std::isnan(s) || s <= double(-lim)) return -lim;
  if (s >= double(lim)) return lim;
  const double f = std::floor(s), frac = s - f;
  int64_t r = int64_t(f);
  if (frac > 0.5 || (frac == 0.5 && (r & 1))) ++r;
  return r;
}

TEST(SmallTriangles, SnappingRoundsToNearestEven) {
  std::mt19937_64 rng(5);
  std::vector<double> vs = {0.0, -0.0, 0.5 / 256, 1.5 / 256, 2.5 / 256, -0.5 / 256, -1.5 / 256, 1e300, -1e300,
                            std::nan(""), 524288.0, -524288.0, 524287.99, 1e-300, std::ldexp(1.0, 40)};
  for (int i = 0; i < 20000; ++i) {
    const double scale = std::ldexp(1.0, int(rng() % 40) - 20);
    vs.push_back((double(int64_t(rng() % 2000001) - 1000000) / 1000.0) * scale);
    vs.push_back(double(int64_t(rng() % 400001) - 200000) / 512.0);  // exact halves of 1/256
  }
  for (double v : vs) EXPECT_EQ(detail::snap_coord(v), ref_snap(v)) << v;
}

// Attribute fetch of the word formats: the words as stored, the missing
// components 0, 0, 1 (float 1.0 or integer 1), and zero_texel past the end.
TEST(SmallTriangles, WordFormatVertexFetch) {
  struct F {
    FormatId id;
    uint32_t n;
    bool is_float;
  };
  const F formats[] = {{fmt::R32_SFLOAT, 1, true},         {fmt::R32G32_UINT, 2, false},
                       {fmt::R32G32B32_SINT, 3, false},    {fmt::R32G32B32_SFLOAT, 3, true},
                       {fmt::R32G32B32A32_SFLOAT, 4, true}, {fmt::R32G32B32A32_UINT, 4, false}};
  for (const F& f : formats) {
    const uint32_t stride = 20, offset = 4, vertices = 10;
    std::vector<uint32_t> words(stride / 4 * vertices);
    for (size_t i = 0; i < words.size(); ++i) words[i] = uint32_t(0x7f800001u + i * 0x01010101u);  // NaN payloads too
    DrawState s;
    s.attribute_count = 1;
    s.attributes[0] = VertexAttribute{1, 0, f.id, offset};
    s.binding_count = 1;
    s.bindings[0].stride = stride;
    DrawCall c;
    c.vertex_buffers[0] = reinterpret_cast<const uint8_t*>(words.data());
    // The last vertex is cut short by one byte: it reads zero_texel.
    c.vertex_buffer_sizes[0] = (vertices - 1) * stride + offset + 4 * f.n - 1;
    const uint32_t ids[6] = {0, 3, 8, 9, 2, 100};
    std::vector<uint32_t> in(8 * 6, 0xdeadbeef);
    uint32_t* ptr[8];
    for (int k = 0; k < 8; ++k) ptr[k] = in.data() + k * 6;
    detail::fetch_vertices(s, c, ids, 0, 6, ptr, 8);
    const uint32_t one = f.is_float ? fbits(1.0f) : 1u;
    for (int i = 0; i < 6; ++i) {
      const bool in_range = ids[i] < vertices - 1;
      for (uint32_t k = 0; k < 4; ++k) {
        uint32_t want = k == 3 ? one : 0;
        if (k < f.n) want = in_range ? words[(ids[i] * stride + offset) / 4 + k] : 0;
        EXPECT_EQ(in[(4 + k) * 6 + i], want) << f.id << " vertex " << ids[i] << " component " << k;
      }
      for (uint32_t k = 0; k < 4; ++k) EXPECT_EQ(in[k * 6 + i], 0xdeadbeefu);  // location 0 untouched
    }
  }
}

}  // namespace
}  // namespace mosaic::raster::test
