// Scenes rendered through the loader on Mosaic and on lavapipe in one process;
// the images must match within each scene's stated tolerance. On a mismatch
// both images and a diff image are written to the test's working directory.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "tools/compute/compute_runner.h"
#include "tools/imagediff/compare.h"
#include "tools/imagediff/png_io.h"
#include "tools/render/scene_runner.h"

using namespace mosaic_tools;
namespace diff = mosaic::imagediff;

namespace {

std::vector<uint32_t> spirv(const char* name) {
  return load_spirv_file(std::string(MOSAIC_RENDER_SHADER_DIR) + "/" + name + ".spv");
}

struct Vertex {
  float pos[4];
  float color[4];
};

Scene color_scene(const std::vector<Vertex>& verts) {
  Scene s;
  s.vertex_spirv = spirv("color.vert");
  s.fragment_spirv = spirv("color.frag");
  s.vertices.resize(verts.size() * sizeof(Vertex));
  std::memcpy(s.vertices.data(), verts.data(), s.vertices.size());
  s.stride = sizeof(Vertex);
  s.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}, {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
  return s;
}

class Render : public ::testing::Test {
 protected:
  void SetUp() override {
    mosaic_ = std::make_unique<SceneRunner>(mosaic_manifest());
    ASSERT_TRUE(mosaic_->ok()) << mosaic_->error();
    ASSERT_EQ(mosaic_->device_name().rfind("Mosaic", 0), 0u);
    lavapipe_ = std::make_unique<SceneRunner>(lavapipe_manifest());
    if (!lavapipe_->ok()) GTEST_SKIP() << "lavapipe is not available";
  }

  // Renders on both; checks the images agree within `tol`; returns Mosaic's.
  diff::CompareResult compare(const char* name, const Scene& s, diff::Tolerance tol, int threshold = 0) {
    SceneResult m = mosaic_->render(s), l = lavapipe_->render(s);
    EXPECT_TRUE(m.ok) << name << " on Mosaic: " << m.error;
    EXPECT_TRUE(l.ok) << name << " on lavapipe: " << l.error;
    diff::CompareResult r;
    if (!m.ok || !l.ok) return r;
    diff::RgbaView a{m.rgba.data(), s.width, s.height, size_t(s.width) * 4};
    diff::RgbaView b{l.rgba.data(), s.width, s.height, size_t(s.width) * 4};
    diff::CompareOptions opt;
    opt.threshold = threshold;
    std::string err;
    EXPECT_TRUE(diff::compare_rgba8(a, b, opt, r, err)) << err;
    bool ok = diff::within_tolerance(r, tol);
    EXPECT_TRUE(ok) << name << ": " << diff::describe(r);
    std::printf("%s: %s (Mosaic %.2f ms, lavapipe %.2f ms)\n", name, diff::describe(r).c_str(), m.median_ms(),
                l.median_ms());
    if (!ok) {
      diff::Image ia(s.width, s.height), ib(s.width, s.height), id;
      ia.rgba = m.rgba;
      ib.rgba = l.rgba;
      diff::save_png(std::string(name) + "-mosaic.png", ia, err);
      diff::save_png(std::string(name) + "-lavapipe.png", ib, err);
      if (diff::make_diff_image(a, b, opt, diff::DiffStyle::kHighlight, 1, id, err))
        diff::save_png(std::string(name) + "-diff.png", id, err);
    }
    // Something was drawn: the image is not just the clear colour.
    bool any = false;
    for (size_t i = 0; i < m.rgba.size(); i += 4) any |= m.rgba[i] != m.rgba[0] || m.rgba[i + 1] != m.rgba[1];
    EXPECT_TRUE(any) << name << ": Mosaic drew nothing";
    return r;
  }

  std::unique_ptr<SceneRunner> mosaic_, lavapipe_;
};

}  // namespace

TEST_F(Render, FlatTriangle) {
  Scene s = color_scene({{{-0.8f, -0.7f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{0.7f, -0.9f, 0.5f, 1}, {1, 0, 0, 1}},
                         {{0.1f, 0.8f, 0.5f, 1}, {1, 0, 0, 1}}});
  // Same rasterization rules (top-left, 8 sub-pixel bits): identical coverage.
  compare("flat-triangle", s, {0.0, 0.0});
}

TEST_F(Render, GouraudTriangleDynamicRendering) {
  Scene s = color_scene({{{-0.9f, -0.9f, 0.2f, 1}, {1, 0, 0, 1}},
                         {{0.9f, -0.6f, 0.4f, 1}, {0, 1, 0, 1}},
                         {{-0.2f, 0.95f, 0.6f, 1}, {0, 0, 1, 1}}});
  s.dynamic_rendering = true;
  // Interpolated colours may round differently by one step in a few pixels.
  compare("gouraud-triangle", s, {0.5, 2.0}, 1);
}

TEST_F(Render, PerspectiveQuadIndexed) {
  // A quad leaning away: w grows with y, so interpolation must be perspective-correct.
  Scene s = color_scene({{{-0.5f, -0.5f, 0.1f, 1}, {1, 0, 0, 1}},
                         {{0.5f, -0.5f, 0.1f, 1}, {0, 1, 0, 1}},
                         {{2.0f, 2.0f, 3.5f, 4}, {0, 0, 1, 1}},
                         {{-2.0f, 2.0f, 3.5f, 4}, {1, 1, 1, 1}}});
  s.indices = {0, 1, 2, 0, 2, 3};
  compare("perspective-quad", s, {0.5, 2.0}, 1);
}
