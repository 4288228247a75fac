// Skipping proven at the API level (DESIGN §5, issue 7): scenes where a skip
// applies are rendered through the loader on Mosaic, the MOSAIC_STATS counters
// of the submissions are read back, and the work must not have been done —
// while the image still matches lavapipe's.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <unistd.h>
#include <fstream>
#include <memory>
#include <string>

#include "tools/imagediff/compare.h"
#include "tools/render/scene_runner.h"
#include "tools/render/scenes.h"
#include "tools/vkutil/driver.h"

using namespace mosaic_tools;
namespace diff = mosaic::imagediff;

namespace {

// The ICD reads MOSAIC_STATS once, at its first submission: set it before
// anything runs. Every submission appends one line to this file, one file per
// process (ctest runs the cases of this program in parallel processes).
const std::string kStatsFile = [] {
  std::string path = std::string(MOSAIC_BINARY_DIR) + "/tests/render/skip_test_stats_" + std::to_string(getpid()) + ".txt";
  std::remove(path.c_str());
  setenv("MOSAIC_STATS", path.c_str(), 1);
  std::atexit([] { std::remove((std::string(MOSAIC_BINARY_DIR) + "/tests/render/skip_test_stats_" + std::to_string(getpid()) + ".txt").c_str()); });
  return path;
}();

struct Counters {
  unsigned long long in = 0, culled = 0, clipped = 0, touched = 0, skipped = 0, rasterized = 0, early_killed = 0,
                     shaded = 0, depth_rejected = 0, vertices = 0, loads = 0, stores = 0, overwritten = 0;
  int lines = 0;
};

// Sums the counters of the lines appended since byte `from`.
Counters read_counters(std::streamoff from) {
  Counters c;
  std::ifstream f(kStatsFile);
  f.seekg(from);
  std::string line;
  while (std::getline(f, line)) {
    Counters l;
    unsigned q = 0, n = 0;
    if (std::sscanf(line.c_str(),
                    "mosaic-stats queue %u submission %u: primitives in %llu culled %llu clipped %llu | tiles touched "
                    "%llu skipped %llu | quads rasterized %llu early-killed %llu shaded %llu | blocks depth-rejected "
                    "%llu | vertices shaded %llu | tile loads %llu stores %llu | prims overwritten %llu",
                    &q, &n, &l.in, &l.culled, &l.clipped, &l.touched, &l.skipped, &l.rasterized, &l.early_killed,
                    &l.shaded, &l.depth_rejected, &l.vertices, &l.loads, &l.stores, &l.overwritten) != 15)
      continue;
    c.in += l.in, c.culled += l.culled, c.clipped += l.clipped, c.touched += l.touched, c.skipped += l.skipped;
    c.rasterized += l.rasterized, c.early_killed += l.early_killed, c.shaded += l.shaded;
    c.depth_rejected += l.depth_rejected, c.vertices += l.vertices;
    c.loads += l.loads, c.stores += l.stores, c.overwritten += l.overwritten;
    ++c.lines;
  }
  return c;
}

std::streamoff stats_size() {
  std::ifstream f(kStatsFile, std::ios::ate);
  return f ? std::streamoff(f.tellg()) : 0;
}

class Skipping : public ::testing::Test {
 protected:
  void SetUp() override {
    mosaic_ = std::make_unique<SceneRunner>(mosaic_manifest(), true);
    ASSERT_TRUE(mosaic_->ok()) << mosaic_->error();
    lavapipe_ = std::make_unique<SceneRunner>(lavapipe_manifest());
    if (!lavapipe_->ok()) GTEST_SKIP() << "lavapipe is not available";
  }

  // Renders on both drivers, checks the images agree within `tol`, and returns
  // Mosaic's counters for the scene.
  Counters render(const char* name, const Scene& s, diff::Tolerance tol, int threshold = 0) {
    const std::streamoff before = stats_size();
    SceneResult m = mosaic_->render(s);
    Counters c = read_counters(before);
    SceneResult l = lavapipe_->render(s);
    for (const std::string& e : mosaic_->take_validation_errors()) ADD_FAILURE() << name << ": validation: " << e;
    EXPECT_TRUE(m.ok && l.ok) << name << ": " << m.error << " " << l.error;
    EXPECT_GT(c.lines, 0) << name << ": no MOSAIC_STATS lines in " << kStatsFile;
    if (!m.ok || !l.ok) return c;
    diff::RgbaView a{m.rgba.data(), s.width, s.height, size_t(s.width) * 4};
    diff::RgbaView b{l.rgba.data(), s.width, s.height, size_t(s.width) * 4};
    diff::CompareOptions opt;
    opt.threshold = threshold;
    diff::CompareResult r;
    std::string err;
    EXPECT_TRUE(diff::compare_rgba8(a, b, opt, r, err)) << err;
    EXPECT_TRUE(diff::within_tolerance(r, tol)) << name << ": " << diff::describe(r);
    std::printf("%s: %s | primitives in %llu culled %llu | tiles touched %llu skipped %llu | quads rasterized %llu "
                "early-killed %llu shaded %llu | blocks depth-rejected %llu\n",
                name, diff::describe(r).c_str(), c.in, c.culled, c.touched, c.skipped, c.rasterized, c.early_killed,
                c.shaded, c.depth_rejected);
    return c;
  }

  std::unique_ptr<SceneRunner> mosaic_, lavapipe_;
};

// A full-screen quad at depth 0.2, then `n` x `n` cells of triangles at depth 0.8 behind it.
Scene occluder_scene(bool with_mesh, uint32_t n) {
  std::vector<Vertex> v = {{{-1, -1, 0.2f, 1}, {0.2f, 0.4f, 0.8f, 1}}, {{1, -1, 0.2f, 1}, {0.2f, 0.4f, 0.8f, 1}},
                           {{-1, 1, 0.2f, 1}, {0.2f, 0.4f, 0.8f, 1}},  {{1, -1, 0.2f, 1}, {0.2f, 0.4f, 0.8f, 1}},
                           {{1, 1, 0.2f, 1}, {0.2f, 0.4f, 0.8f, 1}},   {{-1, 1, 0.2f, 1}, {0.2f, 0.4f, 0.8f, 1}}};
  if (with_mesh)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        const float x0 = -0.9f + 1.8f * i / n, x1 = -0.9f + 1.8f * (i + 1) / n;
        const float y0 = -0.9f + 1.8f * j / n, y1 = -0.9f + 1.8f * (j + 1) / n;
        const float c[4] = {float(i) / n, float(j) / n, 0.5f, 1};
        for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x0, y1}, {x1, y0}, {x1, y1}, {x0, y1}})
          v.push_back({{x, y, 0.8f, 1}, {c[0], c[1], c[2], c[3]}});
      }
  Scene s = color_scene(v);
  s.width = s.height = 128;
  s.depth = true;
  return s;
}

TEST_F(Skipping, OccludedMeshShadesNoFragments) {
  const Counters alone = render("occluder-alone", occluder_scene(false, 0), {0.0, 0.0});
  const Counters both = render("occluder-and-mesh", occluder_scene(true, 16), {0.0, 0.0});
  // The 512 triangles behind the quad add no shaded quad: hierarchical depth
  // rejects their blocks, or early depth their quads, before any shading.
  EXPECT_EQ(both.shaded, alone.shaded);
  EXPECT_GE(both.in, alone.in + 512);
  EXPECT_GT(both.depth_rejected + both.early_killed, 0u);
}

// Triangles of `s` (positions: vec3 at offset 0 of each vertex, the MVP in the
// first 64 bytes of its uniforms) that Vulkan's rules cull with cull mode BACK
// and counter-clockwise front faces, that have zero area once snapped, or
// whose bounding box holds no pixel centre, or at most 4 of them and covers
// none (top-left rule): computed here from the scene's own data.
uint64_t expected_culled(const Scene& s) {
  float m[16];
  std::memcpy(m, s.uniforms.data(), 64);  // column-major
  auto screen = [&](uint32_t i, double& x, double& y, double& w) {
    float p[3];
    std::memcpy(p, s.vertices.data() + size_t(i) * s.stride, 12);
    double c[4];
    for (int r = 0; r < 4; ++r) c[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
    w = c[3];
    x = (c[0] / c[3] + 1) * 0.5 * s.width;
    y = (c[1] / c[3] + 1) * 0.5 * s.height;
  };
  uint64_t culled = 0;
  for (size_t t = 0; t + 2 < s.indices.size(); t += 3) {
    double x[3], y[3], w[3];
    for (int k = 0; k < 3; ++k) screen(s.indices[t + k], x[k], y[k], w[k]);
    // Vulkan: a = -1/2 sum(x_i y_i+1 - x_i+1 y_i) on positions snapped to the
    // 1/256 pixel of subPixelPrecisionBits = 8; a > 0 is counter-clockwise
    // (front here), a = 0 has no area.
    int64_t X[3], Y[3];
    for (int k = 0; k < 3; ++k) X[k] = std::llround(x[k] * 256), Y[k] = std::llround(y[k] * 256);
    int64_t twice_a = 0;
    for (int k = 0; k < 3; ++k) twice_a -= X[k] * Y[(k + 1) % 3] - X[(k + 1) % 3] * Y[k];
    // A bounding box without a pixel centre ((i + 1/2) * 256) cannot produce a fragment either.
    const int64_t x0 = *std::min_element(X, X + 3), x1 = *std::max_element(X, X + 3);
    const int64_t y0 = *std::min_element(Y, Y + 3), y1 = *std::max_element(Y, Y + 3);
    auto no_centre = [](int64_t lo, int64_t hi, int64_t size) {
      const int64_t first = std::max<int64_t>(0, (lo - 128 + 255) >> 8), last = std::min<int64_t>(size - 1, (hi - 128) >> 8);
      return first > last;
    };
    bool empty = no_centre(x0, x1, s.width) || no_centre(y0, y1, s.height);
    const int64_t fx = std::max<int64_t>(0, (x0 - 128 + 255) >> 8), lx = std::min<int64_t>(s.width - 1, (x1 - 128) >> 8);
    const int64_t fy = std::max<int64_t>(0, (y0 - 128 + 255) >> 8), ly = std::min<int64_t>(s.height - 1, (y1 - 128) >> 8);
    if (!empty && twice_a > 0 && (lx - fx + 1) * (ly - fy + 1) <= 4) {
      // Counter-clockwise (a > 0): walked in reverse, the interior is where
      // every edge function (b - a) x (p - a) is positive; on an edge, a top
      // edge (horizontal, interior below) or a left one owns the centre.
      auto inside = [&](int64_t px, int64_t py) {
        for (int k = 0; k < 3; ++k) {
          const int a = (k + 1) % 3, b = k;  // edges reversed to clockwise order
          const int64_t e = (X[b] - X[a]) * (py - Y[a]) - (Y[b] - Y[a]) * (px - X[a]);
          const int64_t gx = -(Y[b] - Y[a]), gy = X[b] - X[a];
          if (e < 0 || (e == 0 && !(gx > 0 || (gx == 0 && gy > 0)))) return false;
        }
        return true;
      };
      empty = true;
      for (int64_t py = fy; py <= ly; ++py)
        for (int64_t px = fx; px <= lx; ++px) empty = empty && !inside(px * 256 + 128, py * 256 + 128);
    }
    if (w[0] > 0 && w[1] > 0 && w[2] > 0 && (twice_a <= 0 || empty)) ++culled;
  }
  return culled;
}

TEST_F(Skipping, BackFacesAreCulledBeforeBinning) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);  // cull mode BACK, in front of the eye, inside the view
  const Counters c = render("culled-sphere", s, {1.0, 5.0}, 2);
  const uint64_t want = expected_culled(s);
  std::printf("culled-sphere: %llu of %zu triangles culled, %llu expected\n", c.culled, s.indices.size() / 3,
              (unsigned long long)want);
  EXPECT_EQ(c.in, s.indices.size() / 3);
  EXPECT_EQ(c.culled, want);
}

TEST_F(Skipping, EmptyAreasAreNotRasterized) {
  // One small triangle in the top-left corner of a 512x512 target (64 tiles).
  Scene s = color_scene({{{-1, -1, 0.5f, 1}, {1, 0, 0, 1}}, {{-0.95f, -1, 0.5f, 1}, {0, 1, 0, 1}},
                         {{-1, -0.95f, 0.5f, 1}, {0, 0, 1, 1}}});
  s.width = s.height = 512;
  const Counters c = render("corner-triangle", s, {0.5, 2.0}, 1);
  // The triangle spans 13x13 pixels: at most 7x7 quads are rasterized; the
  // other 63 tiles only receive the clear (loadOp CLEAR must reach memory).
  EXPECT_LE(c.rasterized, 49u);
  EXPECT_GT(c.rasterized, 0u);
  EXPECT_EQ(c.touched + c.skipped, 64u);
}

TEST_F(Skipping, NoFragmentShadingWhenNothingIsWritten) {
  // A depth-tested mesh whose colour write mask is 0: the fragment shader has
  // no side effects and does not discard, so depth alone is written and not one
  // quad is shaded. The image (the clear colour) must match lavapipe's.
  Scene s = occluder_scene(true, 8);
  s.blend_states.resize(1);
  s.blend_states[0] = {};
  s.blend_states[0].colorWriteMask = 0;
  s.clear[0] = 0.25f, s.clear[1] = 0.6f, s.clear[2] = 0.2f;  // no ties at x * 255 + 0.5
  const Counters c = render("masked-colour", s, {0.0, 0.0});
  EXPECT_GT(c.rasterized, 0u);
  EXPECT_EQ(c.shaded, 0u);
  // With the mask on, the same scene shades (the counter can fail).
  s.blend_states[0].colorWriteMask = 0xf;
  const Counters on = render("unmasked-colour", s, {0.0, 0.0});
  EXPECT_GT(on.shaded, 0u);
}

// Full-screen opaque layers (the bench's fill-rate scene, colours without
// rounding ties): only the top one is shaded; what it covers is neither drawn
// nor loaded. Blending them instead shades every layer (the counter can fail).
TEST_F(Skipping, OpaqueLayersShadeOnlyTheTopOne) {
  auto layers = [](uint32_t n) {
    std::vector<Vertex> v;
    for (uint32_t i = 0; i < n; ++i) {
      const float c[4] = {0.12f + 0.04f * float(i), 0.32f, 0.88f - 0.04f * float(i), 1};  // no x * 255 ties
      for (auto [x, y] : {std::pair{-1.0f, -1.0f}, {1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, -1.0f}, {1.0f, 1.0f}, {-1.0f, 1.0f}})
        v.push_back({{x, y, 0.5f, 1}, {c[0], c[1], c[2], c[3]}});
    }
    Scene s = color_scene(v);
    s.width = s.height = 200;
    return s;
  };
  const Counters one = render("one-layer", layers(1), {0.0, 0.0});
  const Counters many = render("16-layers", layers(16), {0.0, 0.0});
  EXPECT_EQ(many.shaded, one.shaded);
  EXPECT_GE(many.overwritten, 15u * 16);  // 15 hidden layers x 16 tiles, one or two triangles each
  Scene blended = layers(16);
  blended.blend = true;
  const Counters b = render("16-blended-layers", blended, {0.0, 0.0});
  EXPECT_EQ(b.shaded, 16 * one.shaded);
  EXPECT_EQ(b.overwritten, 0u);
}

}  // namespace
