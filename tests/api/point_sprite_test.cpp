// gl_PointSize and gl_PointCoord (largePoints) through the loader with the
// validation layer on. A point is the square of side gl_PointSize (clamped to
// pointSizeRange) centred on it, covering the pixels whose centres lie inside;
// gl_PointCoord = 1/2 + (fragment centre - point centre) / size. The expected
// images are computed here from those rules.
#include <cmath>

#include "api/raster_ext_util.h"

using namespace mosaic_test;

namespace {

class PointSprite : public RasterExtTest {
 protected:
  PointSprite() {
    features2_.features.largePoints = VK_TRUE;
    features2_.features.fillModeNonSolid = VK_TRUE;  // PolygonModePointSizes
  }
};

struct Point {
  float x, y, size;  // pixels
  uint32_t red;
};

FlatVertex point_vertex(const Point& p, uint32_t size) {
  FlatVertex v = flat_vertex(p.x, p.y, size, p.red);
  v.pos[3] = p.size;
  return v;
}

PipelineSpec point_pipeline(const char* fragment) {
  PipelineSpec p;
  p.vertex_shader = "point_size.vert";
  p.fragment_shader = fragment;
  p.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  return p;
}

}  // namespace

// Sizes 1, 5.5 and 16, and 0.3 (drawn as the smallest size, 1: its own
// 0.3-pixel square would contain no pixel centre).
TEST_F(PointSprite, PointSizes) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  const float min_size = props.limits.pointSizeRange[0];
  ASSERT_EQ(min_size, 1.0f);
  const std::vector<Point> points = {{4.5f, 4.5f, 1.0f, 40}, {12.0f, 12.0f, 5.5f, 80}, {24.0f, 24.0f, 16.0f, 120},
                                     {28.2f, 4.5f, 0.3f, 160}};
  std::vector<FlatVertex> v;
  for (const Point& p : points) v.push_back(point_vertex(p, kSize));
  DrawSpec d;
  d.vertex_data = {bytes_of(v)};
  d.count = uint32_t(v.size());
  std::vector<uint32_t> img = render(point_pipeline("flat_color.frag"), d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  int wrong = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      uint32_t want = 0;
      for (const Point& p : points) {  // later points are drawn over earlier ones
        float h = std::max(p.size, min_size) / 2;
        if (std::fabs(x + 0.5f - p.x) < h && std::fabs(y + 0.5f - p.y) < h) want = rgba(uint8_t(p.red), 255, 0, 255);
      }
      if (at(img, x, y) != want && wrong++ < 8)
        ADD_FAILURE() << "pixel " << x << "," << y << " is " << std::hex << at(img, x, y) << ", expected " << want;
    }
  EXPECT_EQ(wrong, 0);
}

// gl_PointCoord over a 16-pixel and a 5.5-pixel point, to 1 unit of the 8-bit encoding.
TEST_F(PointSprite, PointCoord) {
  const std::vector<Point> points = {{10.0f, 10.0f, 16.0f, 0}, {25.0f, 25.0f, 5.5f, 0}};
  std::vector<FlatVertex> v;
  for (const Point& p : points) v.push_back(point_vertex(p, kSize));
  DrawSpec d;
  d.vertex_data = {bytes_of(v)};
  d.count = uint32_t(v.size());
  d.clear[2] = 1.0f;  // blue where no point is
  std::vector<uint32_t> img = render(point_pipeline("point_coord.frag"), d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  int wrong = 0, checked = 0;
  for (const Point& p : points) {
    float h = p.size / 2;
    for (int y = 0; y < int(kSize); ++y)
      for (int x = 0; x < int(kSize); ++x) {
        double cx = x + 0.5, cy = y + 0.5;
        if (!(std::fabs(cx - p.x) < h && std::fabs(cy - p.y) < h)) continue;
        double s = 0.5 + (cx - p.x) / p.size, t = 0.5 + (cy - p.y) / p.size;
        uint32_t got = at(img, x, y);
        int r = int(got & 0xff), g = int(got >> 8 & 0xff), b = int(got >> 16 & 0xff);
        ++checked;
        if ((std::abs(r - int(std::lround(s * 255))) > 1 || std::abs(g - int(std::lround(t * 255))) > 1 || b != 0) &&
            wrong++ < 8)
          ADD_FAILURE() << "pixel " << x << "," << y << ": (" << r << ", " << g << ", " << b << "), expected ("
                        << s * 255 << ", " << t * 255 << ", 0)";
      }
  }
  EXPECT_EQ(checked, 16 * 16 + 6 * 6);
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(at(img, 0, 31), rgba(0, 0, 255, 0));  // outside both points: the clear colour
}

TEST_F(PointSprite, Reported) {
  VkPhysicalDeviceFeatures f;
  vkGetPhysicalDeviceFeatures(physical_, &f);
  EXPECT_TRUE(f.largePoints);
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  EXPECT_EQ(props.limits.pointSizeRange[0], 1.0f);
  EXPECT_GE(props.limits.pointSizeRange[1], 64.0f);  // the spec's minimum with largePoints
  EXPECT_GT(props.limits.pointSizeGranularity, 0.0f);
  EXPECT_LE(props.limits.pointSizeGranularity, 1.0f);
}

// Polygon mode POINT: each vertex of a triangle is a point of its own
// gl_PointSize, and is clipped as a point: a vertex behind the near plane is
// dropped whole, and no points appear where the clipped polygon's edges
// cross the plane.
TEST_F(PointSprite, PolygonModePointSizes) {
  struct V {
    float x, y, z, size;
  };
  const V tris[2][3] = {{{6.5f, 6.5f, 0.5f, 3.0f}, {20.5f, 6.5f, 0.5f, 5.0f}, {6.0f, 20.0f, 0.5f, 4.0f}},
                        {{26.5f, 26.5f, 0.5f, 3.0f}, {26.5f, 12.5f, -0.5f, 3.0f}, {12.5f, 26.5f, -0.5f, 3.0f}}};
  const uint32_t red[2] = {60, 200};
  std::vector<FlatVertex> v;
  for (int t = 0; t < 2; ++t)
    for (const V& p : tris[t]) {
      FlatVertex fv = flat_vertex(p.x, p.y, kSize, red[t], p.z);
      fv.pos[3] = p.size;
      v.push_back(fv);
    }
  DrawSpec d;
  d.vertex_data = {bytes_of(v)};
  d.count = uint32_t(v.size());
  PipelineSpec spec = point_pipeline("flat_color.frag");
  spec.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  spec.polygon_mode = VK_POLYGON_MODE_POINT;
  std::vector<uint32_t> img = render(spec, d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  int wrong = 0, drawn = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      uint32_t want = 0;
      for (int t = 0; t < 2; ++t)
        for (const V& p : tris[t]) {
          float h = p.size / 2;
          if (p.z >= 0 && std::fabs(x + 0.5f - p.x) < h && std::fabs(y + 0.5f - p.y) < h)
            want = rgba(uint8_t(red[t]), 255, 0, 255);
        }
      drawn += want != 0;
      if (at(img, x, y) != want && wrong++ < 8)
        ADD_FAILURE() << "pixel " << x << "," << y << " is " << std::hex << at(img, x, y) << ", expected " << want;
    }
  EXPECT_EQ(drawn, 9 + 25 + 16 + 9);
  EXPECT_EQ(wrong, 0);
}
