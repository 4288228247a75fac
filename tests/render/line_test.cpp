// Lines of every VK_EXT_line_rasterization mode and of widths 1, 2.5 and 7
// (wideLines; static and dynamic width) against lavapipe, one constant colour
// so that a differing pixel is a coverage difference. Segments at many angles:
// horizontal, vertical and 45 degrees on pixel centres and on pixel borders,
// and a fan with sub-pixel end points. Both drivers snap end points to 1/256
// pixel and follow the same rules (rectangles with the offset snapped once;
// the diamond-exit rule), so the images must be identical: no pixel budget.
// tests/raster/line_test.cpp checks the rules themselves against
// expectations computed there.
#include <cmath>

#include "render/render_fixture.h"
#include "tools/render/scenes.h"

using namespace mosaic_tools;
namespace diff = mosaic::imagediff;

namespace {

constexpr uint32_t kSize = 128;

// Pixel coordinates to NDC on the kSize x kSize target (exact for 1/256 pixel).
Vertex at(double x, double y) {
  return {{float(x / (kSize / 2.0) - 1.0), float(y / (kSize / 2.0) - 1.0), 0.5f, 1}, {1, 1, 1, 1}};
}

Scene line_scene(float width, std::optional<VkLineRasterizationModeEXT> mode) {
  std::vector<Vertex> v;
  auto seg = [&](double ax, double ay, double bx, double by) {
    v.push_back(at(ax, ay));
    v.push_back(at(bx, by));
  };
  seg(10.5, 6.5, 60.5, 6.5);     // horizontal on centres
  seg(70, 12, 118, 12);          // horizontal on a pixel border
  seg(6.5, 20.5, 6.5, 70.5);     // vertical on centres
  seg(120, 70, 120, 20);         // vertical on a border, upwards
  seg(16.5, 80.5, 56.5, 120.5);  // 45 degrees
  seg(110.5, 80.5, 70.5, 120.5); // -45 degrees
  // A fan around (64, 46) with sub-pixel ends, every 15 degrees.
  for (int i = 0; i < 24; ++i) {
    const double a = i * 3.14159265358979323846 / 12.0;
    const double cx = 64.0 + std::round(6 * std::cos(a) * 256) / 256, cy = 46.0 + std::round(6 * std::sin(a) * 256) / 256;
    seg(cx, cy, 64.0 + std::round(36 * std::cos(a) * 256) / 256 + 0.125, 46.0 + std::round(30 * std::sin(a) * 256) / 256);
  }
  Scene s = color_scene(v);
  s.width = s.height = kSize;
  s.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
  s.line_width = width;
  s.line_mode = mode;
  return s;
}

}  // namespace

TEST_F(Render, RectangularLines) {
  for (float w : {1.0f, 2.5f, 7.0f}) {
    const std::string name = "lines-rectangular-" + std::to_string(w);
    compare(name.c_str(), line_scene(w, VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT), {0.0, 0.0});
  }
}

TEST_F(Render, BresenhamLines) {
  for (float w : {1.0f, 2.5f, 7.0f}) {
    const std::string name = "lines-bresenham-" + std::to_string(w);
    compare(name.c_str(), line_scene(w, VK_LINE_RASTERIZATION_MODE_BRESENHAM_EXT), {0.0, 0.0});
  }
}

// strictLines on both: default lines are the rectangular ones.
TEST_F(Render, DefaultWideLines) {
  for (float w : {1.0f, 2.5f, 7.0f}) {
    const std::string name = "lines-default-" + std::to_string(w);
    compare(name.c_str(), line_scene(w, std::nullopt), {0.0, 0.0});
    Scene dyn = line_scene(w, std::nullopt);
    dyn.dynamic_line_width = true;
    compare((name + "-dynamic").c_str(), dyn, {0.0, 0.0});
  }
}

TEST_F(Render, MultisampledRectangularLines) {
  Scene s = line_scene(2.5f, VK_LINE_RASTERIZATION_MODE_RECTANGULAR_EXT);
  s.samples = VK_SAMPLE_COUNT_4_BIT;
  compare("lines-rectangular-msaa", s, {0.0, 0.0});
}

TEST_F(Render, PolygonModeLineWide) {
  Scene s = lit_sphere_scene(VK_SAMPLE_COUNT_1_BIT);
  s.polygon_mode = VK_POLYGON_MODE_LINE;
  s.line_width = 2.5f;
  // Identical coverage; the lit colours round by up to 2 steps in a few pixels
  // (the compiler's own transcendentals, as in Render.LitDepthTestedMultisampledMesh).
  compare("polygon-line-wide", s, {0.1, 0.0}, 2);
}
