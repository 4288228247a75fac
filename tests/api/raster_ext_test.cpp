// The raster extensions through the loader with the validation layer on:
// VK_EXT_provoking_vertex, VK_EXT_index_type_uint8,
// VK_EXT_vertex_attribute_divisor, VK_EXT_depth_clip_enable, dual-source
// blending (dualSrcBlend) and cull distances (shaderCullDistance). Every vertex
// has its own red byte and the colour is flat, so a pixel names the vertex
// that coloured it; the expected vertex (or coverage) is worked out here from
// the spec's rules.
#include <algorithm>
#include <cmath>

#include "api/raster_ext_util.h"

using namespace mosaic_test;

namespace {

class RasterExt : public RasterExtTest {
 protected:
  RasterExt() {
    device_extensions_ = {VK_EXT_PROVOKING_VERTEX_EXTENSION_NAME, VK_EXT_INDEX_TYPE_UINT8_EXTENSION_NAME,
                          VK_EXT_VERTEX_ATTRIBUTE_DIVISOR_EXTENSION_NAME, VK_EXT_DEPTH_CLIP_ENABLE_EXTENSION_NAME};
    provoking_.provokingVertexLast = VK_TRUE;
    uint8_.indexTypeUint8 = VK_TRUE;
    divisor_.vertexAttributeInstanceRateDivisor = VK_TRUE;
    divisor_.vertexAttributeInstanceRateZeroDivisor = VK_TRUE;
    features13_.pNext = &provoking_;
    provoking_.pNext = &uint8_;
    uint8_.pNext = &divisor_;
    depth_clip_.depthClipEnable = VK_TRUE;
    divisor_.pNext = &depth_clip_;
    features2_.features.depthClamp = VK_TRUE;
    features2_.features.dualSrcBlend = VK_TRUE;
    features2_.features.shaderCullDistance = VK_TRUE;
  }
  VkPhysicalDeviceProvokingVertexFeaturesEXT provoking_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
  VkPhysicalDeviceIndexTypeUint8FeaturesEXT uint8_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_INDEX_TYPE_UINT8_FEATURES_EXT};
  VkPhysicalDeviceVertexAttributeDivisorFeaturesEXT divisor_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VERTEX_ATTRIBUTE_DIVISOR_FEATURES_EXT};
  VkPhysicalDeviceDepthClipEnableFeaturesEXT depth_clip_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DEPTH_CLIP_ENABLE_FEATURES_EXT};
};

// The red byte of vertex k.
uint32_t red_for(uint32_t k) { return 10 * (k + 1); }

struct Probe {
  int x, y;            // a pixel well inside the primitive
  uint32_t first, last;  // its provoking vertex in each mode (spec "Primitive Topologies")
};

struct TopologyCase {
  const char* name;
  VkPrimitiveTopology topology;
  std::vector<float> xy;  // pixel positions of the vertices
  std::vector<Probe> probes;
};

std::vector<TopologyCase> topology_cases() {
  std::vector<TopologyCase> cases;
  auto centroid = [](const std::vector<float>& xy, uint32_t a, uint32_t b, uint32_t c) {
    return std::make_pair(int((xy[2 * a] + xy[2 * b] + xy[2 * c]) / 3), int((xy[2 * a + 1] + xy[2 * b + 1] + xy[2 * c + 1]) / 3));
  };
  {
    // Triangle list: primitive i is v3i, v3i+1, v3i+2; first v3i, last v3i+2.
    TopologyCase c{"triangle list", VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, {2, 2, 14, 2, 2, 14, 30, 30, 18, 30, 30, 18}, {}};
    for (uint32_t i = 0; i < 2; ++i) {
      auto [x, y] = centroid(c.xy, 3 * i, 3 * i + 1, 3 * i + 2);
      c.probes.push_back({x, y, 3 * i, 3 * i + 2});
    }
    cases.push_back(c);
  }
  {
    // Triangle strip: primitive i is vi, vi+(1+i%2), vi+(2-i%2); first vi, last vi+2.
    TopologyCase c{"triangle strip", VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP, {}, {}};
    for (int k = 0; k < 8; ++k) c.xy.insert(c.xy.end(), {2.0f + 7.0f * float(k / 2), k % 2 ? 28.0f : 4.0f});
    for (uint32_t i = 0; i < 6; ++i) {
      auto [x, y] = centroid(c.xy, i, i + 1, i + 2);
      c.probes.push_back({x, y, i, i + 2});
    }
    cases.push_back(c);
  }
  {
    // Triangle fan: primitive i is vi+1, vi+2, v0; first vi+1, last vi+2.
    TopologyCase c{"triangle fan", VK_PRIMITIVE_TOPOLOGY_TRIANGLE_FAN, {16, 16}, {}};
    for (int k = 0; k < 6; ++k) {
      double a = double(k) * 3.14159265358979 / 3.0;
      c.xy.insert(c.xy.end(), {float(16 + 14 * std::cos(a)), float(16 + 14 * std::sin(a))});
    }
    for (uint32_t i = 0; i < 5; ++i) {
      auto [x, y] = centroid(c.xy, i + 1, i + 2, 0);
      c.probes.push_back({x, y, i + 1, i + 2});
    }
    cases.push_back(c);
  }
  {
    // Line list: primitive i is v2i, v2i+1; first v2i, last v2i+1. Horizontal
    // lines through pixel centres.
    TopologyCase c{"line list", VK_PRIMITIVE_TOPOLOGY_LINE_LIST, {}, {}};
    for (int i = 0; i < 4; ++i) {
      float y = 4.5f + 7.0f * float(i);
      c.xy.insert(c.xy.end(), {3.5f, y, 28.5f, y});
      c.probes.push_back({16, int(y), uint32_t(2 * i), uint32_t(2 * i + 1)});
    }
    cases.push_back(c);
  }
  {
    // Line strip: primitive i is vi, vi+1; first vi, last vi+1. A zigzag of
    // horizontal and vertical segments through pixel centres.
    TopologyCase c{"line strip", VK_PRIMITIVE_TOPOLOGY_LINE_STRIP,
                   {3.5f, 4.5f, 28.5f, 4.5f, 28.5f, 12.5f, 3.5f, 12.5f, 3.5f, 20.5f, 28.5f, 20.5f}, {}};
    for (uint32_t i = 0; i < 5; ++i) {
      float mx = (c.xy[2 * i] + c.xy[2 * i + 2]) / 2, my = (c.xy[2 * i + 1] + c.xy[2 * i + 3]) / 2;
      c.probes.push_back({int(mx), int(my), i, i + 1});
    }
    cases.push_back(c);
  }
  return cases;
}

enum class Mode { Default, First, Last };

}  // namespace

// Flat colours of every list, strip and fan topology come from the first
// vertex by default and with VK_PROVOKING_VERTEX_MODE_FIRST_VERTEX_EXT, from
// the last with LAST_VERTEX (the probes' first and last vertices always differ).
TEST_F(RasterExt, ProvokingVertexPerTopology) {
  for (const TopologyCase& tc : topology_cases()) {
    std::vector<FlatVertex> v;
    for (size_t k = 0; k < tc.xy.size() / 2; ++k)
      v.push_back(flat_vertex(tc.xy[2 * k], tc.xy[2 * k + 1], kSize, red_for(uint32_t(k))));
    for (Mode mode : {Mode::Default, Mode::First, Mode::Last}) {
      VkPipelineRasterizationProvokingVertexStateCreateInfoEXT pv{
          VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_PROVOKING_VERTEX_STATE_CREATE_INFO_EXT};
      pv.provokingVertexMode =
          mode == Mode::Last ? VK_PROVOKING_VERTEX_MODE_LAST_VERTEX_EXT : VK_PROVOKING_VERTEX_MODE_FIRST_VERTEX_EXT;
      PipelineSpec p;
      p.topology = tc.topology;
      p.rasterization_next = mode == Mode::Default ? nullptr : &pv;
      DrawSpec d;
      d.vertex_data = {bytes_of(v)};
      d.count = uint32_t(v.size());
      std::vector<uint32_t> img = render(p, d);
      ASSERT_EQ(img.size(), size_t(kSize * kSize));
      for (const Probe& pr : tc.probes) {
        uint32_t want = mode == Mode::Last ? pr.last : pr.first;
        EXPECT_EQ(red_of(at(img, pr.x, pr.y)), red_for(want))
            << tc.name << ", mode " << int(mode) << ", pixel " << pr.x << "," << pr.y << ": expected vertex " << want;
      }
    }
  }
}

TEST_F(RasterExt, ProvokingVertexReported) {
  VkPhysicalDeviceProvokingVertexPropertiesEXT props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &props};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_TRUE(props.provokingVertexModePerPipeline);
  EXPECT_FALSE(props.transformFeedbackPreservesTriangleFanProvokingVertex);
  VkPhysicalDeviceProvokingVertexFeaturesEXT f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROVOKING_VERTEX_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.provokingVertexLast);
  EXPECT_FALSE(f.transformFeedbackPreservesProvokingVertex);
}

// 8-bit indices: a triangle strip restarted by 0xFF draws two separate quads
// (without the restart, the strip would run through vertex 255 at the bottom
// of the target and fill the gap); without restart 0xFF is vertex 255, and
// 0xFE / 0xFD are vertices 254 / 253.
TEST_F(RasterExt, IndexTypeUint8WithRestart) {
  std::vector<FlatVertex> v(256, flat_vertex(16, 31, kSize, 1));
  const float quads[2][4] = {{2, 2, 12, 12}, {20, 2, 30, 12}};
  for (int q = 0; q < 2; ++q) {
    const float* r = quads[q];
    const float xy[4][2] = {{r[0], r[1]}, {r[0], r[3]}, {r[2], r[1]}, {r[2], r[3]}};
    for (int k = 0; k < 4; ++k) v[4 * q + k] = flat_vertex(xy[k][0], xy[k][1], kSize, q ? 200 : 100);
  }
  v[253] = flat_vertex(4, 16, kSize, 253);
  v[254] = flat_vertex(28, 16, kSize, 254);
  v[255] = flat_vertex(16, 30, kSize, 255);
  PipelineSpec p;
  p.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP;
  p.primitive_restart = true;
  DrawSpec d;
  d.vertex_data = {bytes_of(v)};
  d.indices = {0, 1, 2, 3, 0xff, 4, 5, 6, 7};
  d.count = uint32_t(d.indices.size());
  d.index_type = VK_INDEX_TYPE_UINT8_EXT;
  std::vector<uint32_t> img = render(p, d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  int wrong = 0;
  for (int y = 0; y < int(kSize); ++y)
    for (int x = 0; x < int(kSize); ++x) {
      uint32_t want = 0;
      for (int q = 0; q < 2; ++q)
        if (x >= quads[q][0] && x < quads[q][2] && y >= quads[q][1] && y < quads[q][3]) want = rgba(q ? 200 : 100, 255, 0, 255);
      if (at(img, x, y) != want && wrong++ < 5)
        ADD_FAILURE() << "restart: pixel " << x << "," << y << " is " << std::hex << at(img, x, y) << ", expected " << want;
    }
  EXPECT_EQ(wrong, 0);

  // A triangle list of vertices 254, 255, 253 without restart: flat colour of vertex 254.
  p.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  p.primitive_restart = false;
  d.indices = {0xfe, 0xff, 0xfd};
  d.count = 3;
  img = render(p, d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  EXPECT_EQ(at(img, 16, 20), rgba(254, 255, 0, 255));
  EXPECT_EQ(at(img, 16, 10), 0u);  // above the triangle (apex of 255 at the bottom)
}

TEST_F(RasterExt, IndexTypeUint8Reported) {
  VkPhysicalDeviceIndexTypeUint8FeaturesEXT f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_INDEX_TYPE_UINT8_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.indexTypeUint8);
}

// Instanced 3x4-pixel squares, one per instance, 4 pixels apart by
// gl_InstanceIndex; their colour is a per-instance attribute (binding 1,
// element k has red byte 20 (k + 1)) with divisor 0, 1 or 3, first instance
// 0 or 2. Element of instance i (0-based in the draw): firstInstance for
// divisor 0, else firstInstance + i / divisor (spec "Vertex Input Address
// Calculation").
TEST_F(RasterExt, VertexAttributeDivisor) {
  const uint32_t kInstances = 7;
  std::vector<float> colors;
  for (uint32_t k = 0; k < 10; ++k) colors.insert(colors.end(), {float(20 * (k + 1)) / 255.0f, 1, 0, 1});
  for (uint32_t divisor : {0u, 1u, 3u}) {
    for (uint32_t first : {0u, 2u}) {
      // Instance index j lands at x = 2 + 4 (j - first).
      float x0 = 2.0f - 4.0f * float(first);
      std::vector<FlatVertex> v;
      const float xy[6][2] = {{0, 0}, {3, 0}, {0, 4}, {3, 0}, {3, 4}, {0, 4}};
      for (const auto& c : xy) v.push_back(flat_vertex(x0 + c[0], 10 + c[1], kSize, 0, 0.5f, 4.0f));
      PipelineSpec p;
      p.bindings = {{0, sizeof(FlatVertex), VK_VERTEX_INPUT_RATE_VERTEX}, {1, 16, VK_VERTEX_INPUT_RATE_INSTANCE}};
      p.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0}, {1, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 0}};
      VkVertexInputBindingDivisorDescriptionEXT dd{1, divisor};
      VkPipelineVertexInputDivisorStateCreateInfoEXT ds{
          VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_DIVISOR_STATE_CREATE_INFO_EXT, nullptr, 1, &dd};
      p.vertex_input_next = &ds;
      DrawSpec d;
      d.vertex_data = {bytes_of(v), bytes_of(colors)};
      d.count = 6;
      d.instances = kInstances;
      d.first_instance = first;
      std::vector<uint32_t> img = render(p, d);
      ASSERT_EQ(img.size(), size_t(kSize * kSize));
      for (uint32_t i = 0; i < kInstances; ++i) {
        uint32_t elem = divisor == 0 ? first : first + i / divisor;
        int x = 3 + 4 * int(i);
        EXPECT_EQ(red_of(at(img, x, 12)), 20 * (elem + 1))
            << "divisor " << divisor << ", first instance " << first << ", instance " << i;
        EXPECT_EQ(at(img, x + 2, 12), 0u) << "gap after instance " << i;
      }
    }
  }
}

TEST_F(RasterExt, VertexAttributeDivisorReported) {
  VkPhysicalDeviceVertexAttributeDivisorFeaturesEXT f{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VERTEX_ATTRIBUTE_DIVISOR_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.vertexAttributeInstanceRateDivisor);
  EXPECT_TRUE(f.vertexAttributeInstanceRateZeroDivisor);
  VkPhysicalDeviceVertexAttributeDivisorPropertiesEXT props{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VERTEX_ATTRIBUTE_DIVISOR_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &props};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_EQ(props.maxVertexAttribDivisor, UINT32_MAX);
}

// A triangle whose depth runs from -0.8 at x = 2 to 1.8 at x = 30 (constant in
// y, w = 1): with depth clipping only the part with 0 <= z <= 1 is drawn
// (x from 10.6 to 21.4), without it the whole triangle, whether or not depth
// clamping is on. Without VkPipelineRasterizationDepthClipStateCreateInfoEXT,
// clipping is the opposite of depthClampEnable.
TEST_F(RasterExt, DepthClipEnable) {
  auto z_at = [](double x) { return -0.8 + 2.6 * (x - 2.0) / 28.0; };
  std::vector<FlatVertex> v = {flat_vertex(2, 2, kSize, 50, float(z_at(2))),
                               flat_vertex(30, 2, kSize, 50, float(z_at(30))),
                               flat_vertex(2, 30, kSize, 50, float(z_at(2)))};
  struct Case {
    int clip_state;  // -1: no structure, else depthClipEnable
    bool clamp;
    bool clipped;
  };
  for (const Case& c : {Case{-1, false, true}, Case{-1, true, false}, Case{0, false, false}, Case{0, true, false},
                        Case{1, false, true}, Case{1, true, true}}) {
    VkPipelineRasterizationDepthClipStateCreateInfoEXT dc{
        VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_DEPTH_CLIP_STATE_CREATE_INFO_EXT};
    dc.depthClipEnable = c.clip_state == 1;
    PipelineSpec p;
    p.depth_clamp = c.clamp;
    p.rasterization_next = c.clip_state < 0 ? nullptr : &dc;
    DrawSpec d;
    d.vertex_data = {bytes_of(v)};
    d.count = 3;
    std::vector<uint32_t> img = render(p, d);
    ASSERT_EQ(img.size(), size_t(kSize * kSize));
    int wrong = 0, drawn = 0;
    for (int y = 0; y < int(kSize); ++y)
      for (int x = 0; x < int(kSize); ++x) {
        double cx = x + 0.5, cy = y + 0.5, z = z_at(cx);
        // Skip pixels within a pixel of an edge or a clip plane's line.
        bool inside = cx > 3 && cy > 3 && cx + cy < 31;
        bool outside = cx < 1 || cy < 1 || cx + cy > 33;
        bool kept_by_clip = z > 2.6 / 28 * 1 && z < 1 - 2.6 / 28;
        bool dropped_by_clip = z < -2.6 / 28 || z > 1 + 2.6 / 28;
        bool drawn_here = at(img, x, y) != 0;
        drawn += drawn_here;
        bool want;
        if (outside) want = false;
        else if (!inside) continue;
        else if (!c.clipped) want = true;
        else if (kept_by_clip) want = true;
        else if (dropped_by_clip) want = false;
        else continue;
        if (drawn_here != want && wrong++ < 5)
          ADD_FAILURE() << "clip state " << c.clip_state << ", clamp " << c.clamp << ": pixel " << x << "," << y
                        << (want ? " not drawn" : " drawn");
      }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(drawn, 0);
  }
}

TEST_F(RasterExt, DepthClipEnableReported) {
  VkPhysicalDeviceDepthClipEnableFeaturesEXT f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DEPTH_CLIP_ENABLE_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.depthClipEnable);
}

namespace {

// A blend factor in double precision (spec "Blend Factors"), s0 / s1 the two
// sources, d the destination, for colour channel c (3: alpha).
double blend_factor(VkBlendFactor f, int c, const double* s0, const double* s1, const double* d) {
  switch (f) {
    case VK_BLEND_FACTOR_ZERO: return 0;
    case VK_BLEND_FACTOR_ONE: return 1;
    case VK_BLEND_FACTOR_SRC_ALPHA: return s0[3];
    case VK_BLEND_FACTOR_DST_COLOR: return d[c];
    case VK_BLEND_FACTOR_SRC1_COLOR: return s1[c];
    case VK_BLEND_FACTOR_ONE_MINUS_SRC1_COLOR: return 1 - s1[c];
    case VK_BLEND_FACTOR_SRC1_ALPHA: return s1[3];
    case VK_BLEND_FACTOR_ONE_MINUS_SRC1_ALPHA: return 1 - s1[3];
    default: ADD_FAILURE() << "factor " << f << " not modelled"; return 0;
  }
}

}  // namespace

// dual_source.frag writes src0 = (0.6, 0.2, 1.0, 0.5) at Index 0 and
// src1 = (0.25, 0.75, 0.5, 0.4) at Index 1 over a target cleared to
// (0.2, 0.4, 0.8, 1.0); every SRC1 factor, as source and destination factor,
// for colour and alpha. Were Src1 read as 0 (or 1), every case would differ.
TEST_F(RasterExt, DualSourceBlend) {
  const double s0[4] = {0.6, 0.2, 1.0, 0.5}, s1[4] = {0.25, 0.75, 0.5, 0.4}, dst[4] = {0.2, 0.4, 0.8, 1.0};
  struct Case {
    VkBlendFactor src_color, dst_color, src_alpha, dst_alpha;
  };
  const Case cases[] = {
      {VK_BLEND_FACTOR_SRC1_COLOR, VK_BLEND_FACTOR_ONE_MINUS_SRC1_COLOR, VK_BLEND_FACTOR_SRC1_ALPHA,
       VK_BLEND_FACTOR_ONE_MINUS_SRC1_ALPHA},
      {VK_BLEND_FACTOR_ONE, VK_BLEND_FACTOR_SRC1_ALPHA, VK_BLEND_FACTOR_ONE_MINUS_SRC1_COLOR,
       VK_BLEND_FACTOR_SRC1_COLOR},
      {VK_BLEND_FACTOR_ONE_MINUS_SRC1_ALPHA, VK_BLEND_FACTOR_SRC1_COLOR, VK_BLEND_FACTOR_ZERO,
       VK_BLEND_FACTOR_ONE_MINUS_SRC1_ALPHA},
  };
  std::vector<FlatVertex> v = {flat_vertex(0, 0, kSize, 0), flat_vertex(2 * kSize, 0, kSize, 0),
                               flat_vertex(0, 2 * kSize, kSize, 0)};
  for (const Case& c : cases) {
    PipelineSpec p;
    p.fragment_shader = "dual_source.frag";
    p.blend = {VK_TRUE, c.src_color, c.dst_color, VK_BLEND_OP_ADD, c.src_alpha, c.dst_alpha, VK_BLEND_OP_ADD, 0xf};
    DrawSpec d;
    d.vertex_data = {bytes_of(v)};
    d.count = 3;
    for (int k = 0; k < 4; ++k) d.clear[k] = float(dst[k]);
    std::vector<uint32_t> img = render(p, d);
    ASSERT_EQ(img.size(), size_t(kSize * kSize));
    int want[4];
    for (int ch = 0; ch < 4; ++ch) {
      VkBlendFactor fs = ch < 3 ? c.src_color : c.src_alpha, fd = ch < 3 ? c.dst_color : c.dst_alpha;
      double r = s0[ch] * blend_factor(fs, ch, s0, s1, dst) + dst[ch] * blend_factor(fd, ch, s0, s1, dst);
      want[ch] = int(std::lround(std::clamp(r, 0.0, 1.0) * 255));
    }
    int wrong = 0;
    for (uint32_t px : img)
      for (int ch = 0; ch < 4; ++ch)
        if (std::abs(int(px >> (8 * ch) & 0xff) - want[ch]) > 1 && wrong++ < 4)
          ADD_FAILURE() << "factors " << c.src_color << "/" << c.dst_color << "/" << c.src_alpha << "/" << c.dst_alpha
                        << ": channel " << ch << " is " << (px >> (8 * ch) & 0xff) << ", expected " << want[ch];
    EXPECT_EQ(wrong, 0);
  }
}

TEST_F(RasterExt, DualSourceBlendReported) {
  VkPhysicalDeviceFeatures f;
  vkGetPhysicalDeviceFeatures(physical_, &f);
  EXPECT_TRUE(f.dualSrcBlend);
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  EXPECT_EQ(props.limits.maxFragmentDualSrcAttachments, 1u);
}

// gl_CullDistance (two planes): a triangle or point is discarded when all its
// vertices have a negative distance for the same plane, and otherwise drawn
// whole (not clipped where a distance is negative). Zero is not negative.
TEST_F(RasterExt, CullDistance) {
  struct Tri {
    float d0[3], d1[3];
    bool culled;
  };
  const Tri tris[] = {
      {{-1, -1, -1}, {1, 1, 1}, true},    // all negative for plane 0
      {{-1, -1, 1}, {1, 1, 1}, false},    // one vertex inside: drawn whole
      {{0, 0, 0}, {0, 0, 0}, false},      // zero is not negative
      {{-1, 1, -1}, {-2, -1, -3}, true},  // all negative for plane 1
      {{-1, -1, 1}, {1, 1, -1}, false},   // negative for different planes
      {{1, 2, 3}, {1, 2, 3}, false},
  };
  std::vector<FlatVertex> v;
  for (uint32_t i = 0; i < 6; ++i) {
    const float x0 = 1.0f + 5.0f * float(i);
    const float xy[3][2] = {{x0, 4}, {x0 + 4, 4}, {x0, 28}};
    for (int k = 0; k < 3; ++k) {
      FlatVertex fv = flat_vertex(xy[k][0], xy[k][1], kSize, red_for(i));
      fv.pos[3] = tris[i].d0[k];
      fv.color[2] = tris[i].d1[k];
      v.push_back(fv);
    }
  }
  PipelineSpec p;
  p.vertex_shader = "cull_distance.vert";
  DrawSpec d;
  d.vertex_data = {bytes_of(v)};
  d.count = uint32_t(v.size());
  std::vector<uint32_t> img = render(p, d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  for (uint32_t i = 0; i < 6; ++i) {
    // Next to the first two vertices (negative in several cases) and near the third.
    for (auto [x, y] : {std::pair{2 + 5 * int(i), 5}, std::pair{1 + 5 * int(i), 22}}) {
      uint32_t got = at(img, x, y);
      if (tris[i].culled) EXPECT_EQ(got, 0u) << "triangle " << i << " at " << x << "," << y;
      else EXPECT_EQ(red_of(got), red_for(i)) << "triangle " << i << " at " << x << "," << y;
    }
  }

  // Points: plane 0 negative culls, zero and positive keep.
  const float dists[4] = {-0.5f, 0.0f, 2.0f, -3.0f};
  std::vector<FlatVertex> pts;
  for (int i = 0; i < 4; ++i) {
    FlatVertex fv = flat_vertex(4.5f + 6.0f * float(i), 30.5f, kSize, red_for(uint32_t(i)));
    fv.pos[3] = dists[i];
    pts.push_back(fv);
  }
  p.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
  d.vertex_data = {bytes_of(pts)};
  d.count = 4;
  img = render(p, d);
  ASSERT_EQ(img.size(), size_t(kSize * kSize));
  for (int i = 0; i < 4; ++i) {
    uint32_t got = at(img, 4 + 6 * i, 30);
    if (dists[i] < 0) EXPECT_EQ(got, 0u) << "point " << i;
    else EXPECT_EQ(red_of(got), red_for(uint32_t(i))) << "point " << i;
  }
}
