// Tessellation end to end (32x32 RGBA8 target, dynamic rendering), every
// expectation computed here from the spec:
// - the domain points the evaluation stage sees (gl_TessCoord written to a
//   buffer under rasterizer discard) for triangles, quads and isolines with
//   each spacing over a grid of levels: their number from the spec's
//   clamping and rounding, the points of equal spacing (grid and rings), and
//   the points on every outer edge (n - 2 equal segments and two equal shorter
//   ones);
// - a tessellated quad and triangle covering exactly what the untessellated
//   shape covers, with a control stage that reads another invocation's
//   output after barrier(), patch constants, gl_PrimitiveID and
//   gl_PatchVerticesIn; a patch of 20 invocations (more than a SIMD group);
// - patches culled by an outer level of 0; the winding (VertexOrderCw / Ccw,
//   both domain origins) under back-face culling; isolines in point mode;
//   tessellation followed by a geometry stage; graphics pipeline libraries;
// - the pipeline statistics of the stages (patches, evaluation invocations,
//   clipping invocations: a triangulation of V points with B on the boundary
//   has 2V - B - 2 triangles).
#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "api/graphics_util.h"

using mosaic_test::load_spirv;
using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

constexpr uint32_t kSize = 32;
constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;
using Rgba = std::array<uint8_t, 4>;
using Image = std::vector<Rgba>;  // rows top to bottom

struct Vertex {
  float pos[4];
  float color[4];
};
// A vertex at framebuffer coordinates (x, y) in pixels.
Vertex at(double x, double y, float r = 0, float g = 0, float b = 0) {
  return {{float(x / 16.0 - 1.0), float(y / 16.0 - 1.0), 0.0f, 1.0f}, {r, g, b, 1.0f}};
}
uint8_t unorm8(double v) { return uint8_t(std::lround(v * 255.0)); }

struct Levels {
  float outer[4] = {1, 1, 1, 1};
  float inner[2] = {1, 1};
  int32_t cull_odd = 0;
  int32_t pad = 0;
};

// The spec's segment count for a level (clamped, rounded up; to even / odd).
uint32_t segments(float f, int spacing) {  // 0 equal, 1 fractional even, 2 fractional odd
  if (spacing == 0) return uint32_t(std::ceil(std::clamp(f, 1.0f, 64.0f)));
  if (spacing == 1) {
    uint32_t n = uint32_t(std::ceil(std::clamp(f, 2.0f, 64.0f)));
    return n + n % 2;
  }
  uint32_t n = uint32_t(std::ceil(std::clamp(f, 1.0f, 63.0f)));
  return n + 1 - n % 2;
}
float clamped(float f, int spacing) { return std::clamp(f, spacing == 1 ? 2.0f : 1.0f, spacing == 2 ? 63.0f : 64.0f); }

struct Options {
  const char* tesc = "tess_quad.tesc";
  const char* tese = "tess_quad.tese";
  const char* geom = nullptr;
  const char* frag = "geom.frag";
  uint32_t patch_points = 4;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  bool lower_left = false;
  bool discard = false;
  bool libraries = false;
  // SPIR-V given directly instead of the named files (mode-moving tests).
  const std::vector<uint32_t>* tesc_words = nullptr;
  const std::vector<uint32_t>* tese_words = nullptr;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
  bool tessellation = true;  // false: vertex and fragment stages only
};

class Tessellation : public VkTest {
 protected:
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  Tessellation() {
    f2_.features.tessellationShader = VK_TRUE;
    f2_.features.geometryShader = VK_TRUE;
    f2_.features.pipelineStatisticsQuery = VK_TRUE;
    f2_.pNext = &f13_;
    f13_.dynamicRendering = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkDescriptorPool dpool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::vector<VkShaderModule> modules_;
  std::vector<VkPipeline> pipelines_;
  TestBuffer points_;

  VkShaderModule module(const char* name, const std::vector<uint32_t>* words = nullptr) {
    std::vector<uint32_t> code = words ? *words : load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateShaderModule(device_, &ci, nullptr, &m), VK_SUCCESS);
    modules_.push_back(m);
    return m;
  }

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT};
    VkDescriptorSetLayoutCreateInfo dl{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dl, nullptr, &set_layout_));
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1};
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
    VK_CHECK(vkCreateDescriptorPool(device_, &dp, nullptr, &dpool_));
    VkDescriptorSetAllocateInfo da{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool_, 1, &set_layout_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &da, &set_));
    points_ = make_buffer(16 + 8192 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    VkDescriptorBufferInfo bi{points_.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                           nullptr, &bi};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);
    VkPushConstantRange pcr{VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, 0, sizeof(Levels)};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &set_layout_, 1, &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyDescriptorPool(device_, dpool_, nullptr);
      vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
      for (VkShaderModule m : modules_) vkDestroyShaderModule(device_, m, nullptr);
    }
    VkTest::TearDown();
  }

  VkResult result_ = VK_SUCCESS;
  bool expect_success_ = true;
  VkPipeline pipeline(const Options& o) {
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    auto add = [&](VkShaderStageFlagBits s, const char* name, const std::vector<uint32_t>* words = nullptr) {
      stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, s, module(name, words), "main"});
    };
    add(VK_SHADER_STAGE_VERTEX_BIT, "tess.vert");
    if (o.tessellation) {
      add(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, o.tesc, o.tesc_words);
      add(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, o.tese, o.tese_words);
    }
    if (o.geom) add(VK_SHADER_STAGE_GEOMETRY_BIT, o.geom);
    const uint32_t pre = uint32_t(stages.size());
    add(VK_SHADER_STAGE_FRAGMENT_BIT, o.frag);
    VkVertexInputBindingDescription vb{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
                                               {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0, 1,
                                            &vb, 2, va};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = o.topology;
    VkPipelineTessellationDomainOriginStateCreateInfo origin{
        VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_DOMAIN_ORIGIN_STATE_CREATE_INFO};
    origin.domainOrigin = VK_TESSELLATION_DOMAIN_ORIGIN_LOWER_LEFT;
    VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    ts.pNext = o.lower_left ? &origin : nullptr;
    ts.patchControlPoints = o.patch_points;
    VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
    VkRect2D scissor{{0, 0}, {kSize, kSize}};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                         &viewport, 1, &scissor};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.lineWidth = 1.0f;
    rs.cullMode = o.cull;
    rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    rs.rasterizerDiscardEnable = o.discard;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineColorBlendAttachmentState cba{};
    cba.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &cba;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &kFormat;
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
    gp.stageCount = uint32_t(stages.size());
    gp.pStages = stages.data();
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pTessellationState = &ts;
    gp.pViewportState = &vp;
    gp.pRasterizationState = &rs;
    gp.pMultisampleState = &ms;
    gp.pColorBlendState = &cb;
    gp.layout = layout_;
    VkPipeline p = VK_NULL_HANDLE;
    if (o.libraries) {
      // The tessellation stages and state travel in the pre-rasterization library.
      VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
      gp.pDepthStencilState = &ds;
      VkGraphicsPipelineLibraryCreateInfoEXT part{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_LIBRARY_CREATE_INFO_EXT};
      gp.pNext = &part;
      gp.flags = VK_PIPELINE_CREATE_LIBRARY_BIT_KHR;
      VkPipeline libs[2] = {};
      part.flags = VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT |
                   VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT;
      gp.stageCount = pre;
      EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &libs[0]), VK_SUCCESS);
      part.flags = VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT |
                   VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT;
      gp.stageCount = 1;
      gp.pStages = stages.data() + pre;
      gp.pTessellationState = nullptr;
      part.pNext = &ri;
      EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &libs[1]), VK_SUCCESS);
      VkPipelineLibraryCreateInfoKHR li{VK_STRUCTURE_TYPE_PIPELINE_LIBRARY_CREATE_INFO_KHR, nullptr, 2, libs};
      VkGraphicsPipelineCreateInfo link{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &li};
      link.layout = layout_;
      link.pColorBlendState = &cb;
      link.pDepthStencilState = &ds;
      EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &link, nullptr, &p), VK_SUCCESS);
      pipelines_.insert(pipelines_.end(), libs, libs + 2);
    } else {
      result_ = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &p);
      if (expect_success_) {
        EXPECT_EQ(result_, VK_SUCCESS);
      }
    }
    pipelines_.push_back(p);
    return p;
  }

  // Draws `verts` as patches and reads the image back; `stats` (5 values)
  // gets TESSELLATION_CONTROL_SHADER_PATCHES, _EVALUATION_SHADER_INVOCATIONS,
  // GEOMETRY_SHADER_INVOCATIONS, CLIPPING_INVOCATIONS and INPUT_ASSEMBLY_PRIMITIVES
  // (in the order of the bits: IA primitives, GS invocations, clipping, TCS, TES).
  Image draw(VkPipeline p, const std::vector<Vertex>& verts, const Levels& lv, uint64_t* stats = nullptr) {
    TestImage img = make_image_2d(kFormat, kSize, kSize, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view;
    EXPECT_EQ(vkCreateImageView(device_, &vci, nullptr, &view), VK_SUCCESS);
    TestBuffer vb = make_buffer(verts.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    std::memcpy(vb.data, verts.data(), verts.size() * sizeof(Vertex));
    TestBuffer out = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    std::memset(points_.data, 0, 16);
    VkQueryPool qp = VK_NULL_HANDLE;
    if (stats) {
      VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      qci.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
      qci.queryCount = 1;
      qci.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_INPUT_ASSEMBLY_PRIMITIVES_BIT |
                               VK_QUERY_PIPELINE_STATISTIC_GEOMETRY_SHADER_INVOCATIONS_BIT |
                               VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT |
                               VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_CONTROL_SHADER_PATCHES_BIT |
                               VK_QUERY_PIPELINE_STATISTIC_TESSELLATION_EVALUATION_SHADER_INVOCATIONS_BIT;
      EXPECT_EQ(vkCreateQueryPool(device_, &qci, nullptr, &qp), VK_SUCCESS);
    }
    VkCommandBuffer cb = begin_commands();
    if (qp) vkCmdResetQueryPool(cb, qp, 0, 1);
    mosaic_test::begin_color_rendering(cb, img.image, view, kSize);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, 0, sizeof(lv), &lv);
    VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cb, 0, 1, &vb.buffer, &zero);
    if (qp) vkCmdBeginQuery(cb, qp, 0, 0);
    vkCmdDraw(cb, uint32_t(verts.size()), 1, 0, 0);
    if (qp) vkCmdEndQuery(cb, qp, 0);
    mosaic_test::end_color_rendering(cb, img.image);
    VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
    submit_and_wait(cb);
    if (qp) {
      EXPECT_EQ(vkGetQueryPoolResults(device_, qp, 0, 1, 5 * 8, stats, 8, VK_QUERY_RESULT_64_BIT), VK_SUCCESS);
      vkDestroyQueryPool(device_, qp, nullptr);
    }
    vkDestroyImageView(device_, view, nullptr);
    Image result(size_t(kSize) * kSize);
    std::memcpy(result.data(), out.data, result.size() * 4);
    return result;
  }

  // The domain points of one patch (u, v, w), as the evaluation stage wrote them.
  std::vector<std::array<float, 3>> domain_points(const char* tese, const Levels& lv) {
    Options o;
    o.tesc = "tess_tri.tesc";
    o.tese = tese;
    o.patch_points = 3;
    o.discard = true;
    std::vector<Vertex> v = {at(0, 0), at(1, 0), at(0, 1)};
    draw(pipeline(o), v, lv);
    uint32_t n;
    std::memcpy(&n, points_.data, 4);
    EXPECT_LE(n, 8192u);
    std::vector<std::array<float, 3>> r(std::min(n, 8192u));
    for (uint32_t i = 0; i < r.size(); ++i) std::memcpy(r[i].data(), points_.data + 16 + i * 16, 12);
    return r;
  }
};

void expect_image(const Image& got, const Image& want) {
  int bad = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const Rgba& g = got[size_t(y) * kSize + x];
      const Rgba& w = want[size_t(y) * kSize + x];
      if (g != w && bad++ < 8)
        ADD_FAILURE() << "pixel " << x << "," << y << ": got " << int(g[0]) << " " << int(g[1]) << " " << int(g[2])
                      << " " << int(g[3]) << ", want " << int(w[0]) << " " << int(w[1]) << " " << int(w[2]) << " "
                      << int(w[3]);
    }
  EXPECT_EQ(bad, 0);
}

void fill(Image& img, int x0, int y0, int x1, int y1, const Rgba& c) {
  for (int y = std::max(y0, 0); y < std::min(y1, int(kSize)); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, int(kSize)); ++x) img[size_t(y) * kSize + x] = c;
}

// A quad patch (control points in the order tess_quad.tese expects) over the
// pixel rectangle [x0, x1) x [y0, y1); colour of vertex 1 = (r, g).
void add_quad(std::vector<Vertex>& v, int x0, int y0, int x1, int y1, float r, float g) {
  v.push_back(at(x0, y0, 0.1f, 0.1f));
  v.push_back(at(x1, y0, r, g));
  v.push_back(at(x1, y1, 0.3f, 0.3f));
  v.push_back(at(x0, y1, 0.4f, 0.4f));
}

bool near_point(const std::vector<std::array<float, 3>>& pts, double u, double v, double w) {
  for (auto& p : pts)
    if (std::fabs(p[0] - u) < 1e-5 && std::fabs(p[1] - v) < 1e-5 && std::fabs(p[2] - w) < 1e-5) return true;
  return false;
}

// The sorted positions along a boundary line (component k == value).
std::vector<double> on_line(const std::vector<std::array<float, 3>>& pts, int k, float value, int along) {
  std::vector<double> r;
  for (auto& p : pts)
    if (p[k] == value) r.push_back(p[along]);
  std::sort(r.begin(), r.end());
  return r;
}

// n segments for level f: all equal, or n - 2 equal and two equal shorter ones.
void expect_edge(const std::vector<double>& p, float level, int spacing) {
  const uint32_t n = segments(level, spacing);
  ASSERT_EQ(p.size(), n + 1) << "level " << level << " spacing " << spacing;
  const double f = clamped(level, spacing);
  const double t = spacing == 0 || f == n ? 1.0 : (f - n + 2) / 2;
  const double full = 1.0 / (n - 2 + 2 * t);
  std::vector<double> len;
  for (uint32_t i = 0; i < n; ++i) len.push_back(p[i + 1] - p[i]);
  std::sort(len.begin(), len.end());
  if (n == 1) return;
  EXPECT_NEAR(len[0], t * full, 2e-6);
  EXPECT_NEAR(len[1], t * full, 2e-6);
  for (uint32_t i = 2; i < n; ++i) EXPECT_NEAR(len[i], full, 2e-6);
}

const float kGrid[] = {1.0f, 2.0f, 2.6f, 3.0f, 4.4f, 7.0f, 16.0f};

// The evaluation stage's buffer writes need vertexPipelineStoresAndAtomics,
// which Mosaic does not report (the stores work in every stage, but that
// feature waits for its own tests), so the validation layer is off here.
class TessellationPoints : public Tessellation {
 protected:
  TessellationPoints() { use_validation_ = false; }
};

}  // namespace

TEST_F(TessellationPoints, QuadDomainPointsForEverySpacing) {
  const char* names[3] = {"tess_coord_quads_equal.tese", "tess_coord_quads_fractional_even.tese",
                          "tess_coord_quads_fractional_odd.tese"};
  for (int sp = 0; sp < 3; ++sp)
    for (float a : kGrid)
      for (float b : {1.0f, 3.3f, 5.0f}) {
        Levels lv{{a, b, 2.0f, a}, {b, a}};
        auto pts = domain_points(names[sp], lv);
        SCOPED_TRACE(testing::Message() << "spacing " << sp << " levels " << a << ", " << b);
        // A level of 1 on an inner level counts as 1 + epsilon unless all are 1.
        auto inner_n = [&](float f) { return segments(f == 1.0f ? 1.001f : f, sp); };
        const bool all_one = segments(a, sp) == 1 && segments(b, sp) == 1 && segments(2.0f, sp) == 1;
        const uint32_t nu = all_one ? 1 : inner_n(b), nv = all_one ? 1 : inner_n(a);
        const uint32_t boundary = segments(a, sp) + segments(b, sp) + segments(2.0f, sp) + segments(a, sp);
        EXPECT_EQ(pts.size(), all_one ? 4 : (nu - 1) * (nv - 1) + boundary);
        expect_edge(on_line(pts, 0, 0.0f, 1), a, sp);     // u = 0: outer[0]
        expect_edge(on_line(pts, 1, 0.0f, 0), b, sp);     // v = 0: outer[1]
        expect_edge(on_line(pts, 0, 1.0f, 1), 2.0f, sp);  // u = 1: outer[2]
        expect_edge(on_line(pts, 1, 1.0f, 0), a, sp);     // v = 1: outer[3]
        if (sp == 0 && !all_one) {
          for (uint32_t i = 1; i < nu; ++i)
            for (uint32_t j = 1; j < nv; ++j) {
              EXPECT_TRUE(near_point(pts, double(i) / nu, double(j) / nv, 0)) << i << "," << j;
            }
        }
        for (auto& p : pts) EXPECT_EQ(p[2], 0.0f);
      }
}

TEST_F(TessellationPoints, TriangleDomainPointsForEverySpacing) {
  const char* names[3] = {"tess_coord_triangles_equal.tese", "tess_coord_triangles_fractional_even.tese",
                          "tess_coord_triangles_fractional_odd.tese"};
  for (int sp = 0; sp < 3; ++sp)
    for (float a : kGrid)
      for (float in : {1.0f, 2.0f, 3.5f, 6.0f}) {
        Levels lv{{a, 3.0f, 1.5f, 0}, {in, 0}};
        auto pts = domain_points(names[sp], lv);
        SCOPED_TRACE(testing::Message() << "spacing " << sp << " outer0 " << a << " inner " << in);
        const uint32_t o[3] = {segments(a, sp), segments(3.0f, sp), segments(1.5f, sp)};
        const bool single = o[0] == 1 && o[1] == 1 && o[2] == 1 && segments(in, sp) == 1;
        const uint32_t n = single ? 1 : segments(in == 1.0f ? 1.001f : in, sp);
        // Rings k >= 1 have n - 2k segments per edge (3(n - 2k) points), or the centre.
        uint32_t inner_points = 0;
        for (uint32_t k = 1; 2 * k <= n; ++k) inner_points += n == 2 * k ? 1 : 3 * (n - 2 * k);
        EXPECT_EQ(pts.size(), o[0] + o[1] + o[2] + inner_points);
        expect_edge(on_line(pts, 0, 0.0f, 2), a, sp);     // u = 0: outer[0]
        expect_edge(on_line(pts, 1, 0.0f, 0), 3.0f, sp);  // v = 0: outer[1]
        expect_edge(on_line(pts, 2, 0.0f, 1), 1.5f, sp);  // w = 0: outer[2]
        if (sp == 0)
          for (uint32_t k = 1; 2 * k <= n; ++k) {
            // Ring k: scale (n - 2k) / n about the centre.
            const double s = double(n - 2 * k) / n;
            EXPECT_TRUE(near_point(pts, 1.0 / 3 + s * 2 / 3, 1.0 / 3 - s / 3, 1.0 / 3 - s / 3)) << "ring " << k;
          }
        for (auto& p : pts) EXPECT_NEAR(p[0] + p[1] + p[2], 1.0f, 1e-6);
      }
}

TEST_F(TessellationPoints, IsolineDomainPoints) {
  for (float lines : {1.0f, 2.5f, 4.0f})
    for (float segs : kGrid) {
      Levels lv{{lines, segs, 0, 0}, {0, 0}};
      auto pts = domain_points("tess_coord_isolines_fractional_odd.tese", lv);
      const uint32_t nl = segments(lines, 0), ns = segments(segs, 2);
      ASSERT_EQ(pts.size(), nl * (ns + 1)) << lines << " " << segs;
      for (uint32_t j = 0; j < nl; ++j) expect_edge(on_line(pts, 1, float(double(j) / nl), 0), segs, 2);
    }
}

TEST_F(Tessellation, QuadPatchesCoverTheirRectangleAndCount) {
  // Two patches; the colour is vertex 1's as invocation 0 read it after the
  // barrier, blue = gl_PrimitiveID, alpha = gl_PatchVerticesIn (4).
  std::vector<Vertex> v;
  add_quad(v, 2, 3, 14, 20, 0.8f, 0.2f);
  add_quad(v, 16, 8, 30, 30, 0.4f, 0.6f);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 2, 3, 14, 20, Rgba{unorm8(0.8), unorm8(0.2), 0, 4});
  fill(want, 16, 8, 30, 30, Rgba{unorm8(0.4), unorm8(0.6), 1, 4});
  for (float level : {1.0f, 3.0f, 5.5f, 100.0f}) {  // 100: clamped to maxTessellationGenerationLevel
    Levels lv{{level, level, level, level}, {level, level}};
    uint64_t stats[5] = {};
    expect_image(draw(pipeline(Options{}), v, lv, stats), want);
    const uint32_t n = segments(level, 0);
    EXPECT_EQ(stats[0], 2u);              // input assembly: two patches
    EXPECT_EQ(stats[1], 0u);              // no geometry stage
    EXPECT_EQ(stats[2], 2u * 2 * n * n);  // an n x n grid of quads, two triangles each
    EXPECT_EQ(stats[3], 2u);              // control: one per patch
    EXPECT_EQ(stats[4], 2u * (n + 1) * (n + 1));  // evaluation: one per domain point
  }
}

TEST_F(Tessellation, LimitsAreWhatTheStagesCarry) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  const VkPhysicalDeviceLimits& l = props.limits;
  EXPECT_EQ(l.maxTessellationGenerationLevel, 64u);  // QuadPatchesCoverTheirRectangleAndCount clamps 100 to it
  EXPECT_EQ(l.maxTessellationPatchSize, 32u);
  // The spec's minimums (Limit Requirements) or more.
  EXPECT_GE(l.maxTessellationControlPerVertexInputComponents, 64u);
  EXPECT_GE(l.maxTessellationControlPerVertexOutputComponents, 64u);
  EXPECT_GE(l.maxTessellationControlPerPatchOutputComponents, 120u);
  EXPECT_GE(l.maxTessellationControlTotalOutputComponents, 2048u);
  EXPECT_GE(l.maxTessellationEvaluationInputComponents, 64u);
  EXPECT_GE(l.maxTessellationEvaluationOutputComponents, 64u);
}

TEST_F(Tessellation, OuterLevelZeroCullsThePatch) {
  std::vector<Vertex> v;
  add_quad(v, 2, 3, 14, 20, 0.8f, 0.2f);
  add_quad(v, 16, 8, 30, 30, 0.4f, 0.6f);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 2, 3, 14, 20, Rgba{unorm8(0.8), unorm8(0.2), 0, 4});
  Levels lv{{2, 2, 2, 2}, {2, 2}, 1};
  uint64_t stats[5] = {};
  expect_image(draw(pipeline(Options{}), v, lv, stats), want);
  EXPECT_EQ(stats[3], 2u);  // both patches ran the control stage
  EXPECT_EQ(stats[4], 9u);  // only the first was evaluated (3 x 3 points)
  EXPECT_EQ(stats[2], 8u);
}

TEST_F(Tessellation, TwentyInvocationsShareTheirOutputsAfterTheBarrier) {
  Options o;
  o.tesc = "tess_many.tesc";
  o.tese = "tess_many.tese";
  std::vector<Vertex> v;
  add_quad(v, 5, 5, 25, 27, 0, 0);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 5, 5, 25, 27, Rgba{210, 8, 0, 255});
  expect_image(draw(pipeline(o), v, Levels{}), want);
}

// The tessellation stages and state travel in the pre-rasterization library.
class TessellationLibraries : public Tessellation {
 protected:
  VkPhysicalDeviceGraphicsPipelineLibraryFeaturesEXT gpl_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_FEATURES_EXT};
  TessellationLibraries() {
    device_extensions_.push_back(VK_KHR_PIPELINE_LIBRARY_EXTENSION_NAME);
    device_extensions_.push_back(VK_EXT_GRAPHICS_PIPELINE_LIBRARY_EXTENSION_NAME);
    gpl_.graphicsPipelineLibrary = VK_TRUE;
    f13_.pNext = &gpl_;
  }
};

TEST_F(Tessellation, ThirtyTwoControlPointsAndInvocations) {
  Options o;
  o.tesc = "tess_32.tesc";
  o.tese = "tess_32.tese";
  o.patch_points = 32;
  std::vector<Vertex> v;
  add_quad(v, 6, 2, 22, 31, 0, 0);
  for (int i = 4; i < 32; ++i) v.push_back(at(0, 0, 0, i == 31 ? 0.6f : 0.0f));
  for (auto& x : v) x.color[0] = 1.0f / 255.0f;
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 6, 2, 22, 31, Rgba{32, unorm8(0.6), 0, 255});
  expect_image(draw(pipeline(o), v, Levels{}), want);
}

TEST_F(TessellationLibraries, CarryTheStages) {
  Options o;
  o.libraries = true;
  std::vector<Vertex> v;
  add_quad(v, 4, 4, 28, 12, 1.0f, 0.5f);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 4, 4, 28, 12, Rgba{255, unorm8(0.5), 0, 4});
  expect_image(draw(pipeline(o), v, Levels{{3, 3, 3, 3}, {3, 3}}), want);
}

namespace {
// Coverage of a triangle given in pixels whose edges pass through no pixel centre.
Image triangle_image(const double p[3][2], const Rgba& c) {
  Image img(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      double px = x + 0.5, py = y + 0.5;
      int pos = 0, neg = 0;
      for (int e = 0; e < 3; ++e) {
        const double* a = p[e];
        const double* b = p[(e + 1) % 3];
        double d = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
        pos += d > 0;
        neg += d < 0;
      }
      if (pos == 3 || neg == 3) img[size_t(y) * kSize + x] = c;
    }
  return img;
}
}  // namespace

TEST_F(Tessellation, TriangleWindingFollowsVertexOrderAndDomainOrigin) {
  // The evaluation stage maps the domain corners (1,0,0), (0,1,0), (0,0,1)
  // to p0, p1, p2. In the upper-left domain figure (v down) the corners in
  // that order, (u,v) = (1,0), (0,1), (0,0), run clockwise; in the lower-left
  // one counter-clockwise. Generated triangles run as VertexOrderCw / Ccw say
  // in the figure, so they keep the corners' orientation on screen exactly
  // when (Ccw == lower-left); front faces are counter-clockwise on screen.
  // Quarter-pixel corners: no pixel centre lies on an edge.
  const double p[3][2] = {{1.25, 2.25}, {30.25, 5.25}, {6.25, 28.25}};
  std::vector<Vertex> v = {at(p[0][0], p[0][1], 0.5f, 1.0f, 0.25f), at(p[1][0], p[1][1]), at(p[2][0], p[2][1])};
  const Image full = triangle_image(p, Rgba{unorm8(0.5), 255, unorm8(0.25), 255});
  const Image none(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  // p0 -> p1 -> p2 on screen (y down): counter-clockwise when the cross product is negative.
  const double area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
  for (bool lower_left : {false, true})
    for (bool ccw : {true, false}) {
      Options o;
      o.tesc = "tess_tri.tesc";
      o.tese = ccw ? "tess_tri_ccw.tese" : "tess_tri_cw.tese";
      o.patch_points = 3;
      o.cull = VK_CULL_MODE_BACK_BIT;
      o.lower_left = lower_left;
      const bool corners_ccw_in_domain = lower_left;
      const bool screen_ccw = area < 0;
      const bool front = (ccw == corners_ccw_in_domain) == screen_ccw;
      SCOPED_TRACE(testing::Message() << "lower_left " << lower_left << " ccw " << ccw);
      expect_image(draw(pipeline(o), v, Levels{{3.2f, 5.0f, 2.0f, 0}, {4.5f, 0}}), front ? full : none);
    }
}

TEST_F(Tessellation, IsolinesInPointMode) {
  // Points at (u, v) of the rectangle from pixel centre (2.5, 4.5) to (26.5, 28.5):
  // 3 lines (v = 0, 1/3, 2/3) of 4 segments (u = 0, 1/4, ...), one pixel each.
  Options o;
  o.tesc = "tess_tri.tesc";
  o.tese = "tess_iso_points.tese";
  o.patch_points = 3;
  std::vector<Vertex> v = {at(2.5, 4.5), at(0, 0), at(26.5, 22.5)};
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i <= 4; ++i)
      fill(want, 2 + 6 * i, 4 + 6 * j, 3 + 6 * i, 5 + 6 * j, Rgba{255, unorm8(i / 4.0), unorm8(j / 3.0), 255});
  uint64_t stats[5] = {};
  expect_image(draw(pipeline(o), v, Levels{{3, 4, 0, 0}, {0, 0}}, stats), want);
  EXPECT_EQ(stats[4], 15u);
  EXPECT_EQ(stats[2], 15u);  // one point per domain point
}

// With shaderTessellationAndGeometryPointSize enabled a point-mode evaluation
// stage must write gl_PointSize (VUID-VkGraphicsPipelineCreateInfo-TessellationEvaluation-07723).
class TessellationPointSize : public Tessellation {
 protected:
  TessellationPointSize() { f2_.features.shaderTessellationAndGeometryPointSize = VK_TRUE; }
};

TEST_F(TessellationPointSize, PointSizesInPointMode) {
  // Sizes 1, 3, 8: odd ones centred on pixel centres, the even one on a pixel
  // corner, so the squares' edges lie on pixel edges.
  Options o;
  o.tesc = "tess_tri.tesc";
  o.tese = "tess_point_size.tese";
  o.patch_points = 3;
  std::vector<Vertex> v = {at(0, 0), at(0, 0), at(0, 0)};
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 6, 6, 7, 7, Rgba{255, 0, 0, 255});
  fill(want, 15, 7, 18, 10, Rgba{0, 255, 0, 255});
  fill(want, 8, 18, 16, 26, Rgba{0, 0, 255, 255});
  expect_image(draw(pipeline(o), v, Levels{{1, 2, 0, 0}, {0, 0}}), want);
}

TEST_F(Tessellation, FragmentPrimitiveIdIsThePatchIndex) {
  // Without a geometry stage the fragment stage's gl_PrimitiveID is the
  // patch's (as the control stage's): blue = 0, 1, 2 for the three patches.
  Options o;
  o.frag = "primitive_id.frag";
  std::vector<Vertex> v;
  add_quad(v, 2, 3, 12, 14, 0.8f, 0.2f);
  add_quad(v, 16, 2, 30, 12, 0.4f, 0.6f);
  add_quad(v, 4, 18, 28, 30, 0.2f, 1.0f);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 2, 3, 12, 14, Rgba{unorm8(0.8), unorm8(0.2), 0, 255});
  fill(want, 16, 2, 30, 12, Rgba{unorm8(0.4), unorm8(0.6), 1, 255});
  fill(want, 4, 18, 28, 30, Rgba{unorm8(0.2), 255, 2, 255});
  expect_image(draw(pipeline(o), v, Levels{{3, 3, 3, 3}, {3, 3}}), want);
}

TEST_F(Tessellation, GeometryStageAfterTessellation) {
  Options o;
  o.geom = "tess_passthrough.geom";
  std::vector<Vertex> v;
  add_quad(v, 3, 6, 29, 22, 0.0f, 0.6f);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 3, 6, 29, 22, Rgba{0, 255, unorm8(0.6), 255});
  uint64_t stats[5] = {};
  expect_image(draw(pipeline(o), v, Levels{{4, 4, 4, 4}, {4, 4}}, stats), want);
  EXPECT_EQ(stats[1], 32u);  // one geometry invocation per triangle of the 4 x 4 grid
  EXPECT_EQ(stats[2], 32u);
  EXPECT_EQ(stats[4], 25u);
}

namespace {
// Moves the evaluation shader's domain, spacing and vertex order execution
// modes into the control shader (which SPIR-V and Vulkan allow).
void move_modes(std::vector<uint32_t>& tesc, std::vector<uint32_t>& tese) {
  const std::set<uint32_t> moved = {22, 24, 25, 1, 2, 3, 4, 5, 10};  // Triangles, Quads, Isolines, Spacing*, VertexOrder*, PointMode
  std::vector<uint32_t> modes, kept(tese.begin(), tese.begin() + 5);
  for (size_t i = 5; i < tese.size();) {
    const uint32_t n = tese[i] >> 16;
    if ((tese[i] & 0xffffu) == 16 && moved.count(tese[i + 2])) modes.push_back(tese[i + 2]);
    else kept.insert(kept.end(), tese.begin() + i, tese.begin() + i + n);
    i += n;
  }
  tese = kept;
  for (size_t i = 5; i < tesc.size(); i += tesc[i] >> 16)
    if ((tesc[i] & 0xffffu) == 16) {
      std::vector<uint32_t> add;
      for (uint32_t m : modes) add.insert(add.end(), {3u << 16 | 16u, tesc[i + 1], m});
      tesc.insert(tesc.begin() + i, add.begin(), add.end());
      return;
    }
}
}  // namespace

TEST_F(Tessellation, ExecutionModesOnTheControlShader) {
  std::vector<uint32_t> tesc = load_spirv("tess_quad.tesc"), tese = load_spirv("tess_quad.tese");
  move_modes(tesc, tese);
  Options o;
  o.tesc_words = &tesc;
  o.tese_words = &tese;
  std::vector<Vertex> v;
  add_quad(v, 2, 3, 14, 20, 0.8f, 0.2f);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 2, 3, 14, 20, Rgba{unorm8(0.8), unorm8(0.2), 0, 4});
  uint64_t stats[5] = {};
  expect_image(draw(pipeline(o), v, Levels{{3, 3, 3, 3}, {3, 3}}, stats), want);
  EXPECT_EQ(stats[2], 18u);  // still quads: 3 x 3 cells of two triangles
}

// Invalid usage the validation layer would report (so it is off here): an
// error result and no pipeline, never a crash.
class TessellationBadInput : public Tessellation {
 protected:
  TessellationBadInput() {
    use_validation_ = false;
    expect_success_ = false;
  }
  void expect_failure(const Options& o) {
    VkPipeline p = pipeline(o);
    EXPECT_NE(result_, VK_SUCCESS);
    EXPECT_EQ(p, VK_NULL_HANDLE);
  }
};

TEST_F(TessellationBadInput, TopologyAndStagesMustMatch) {
  Options o;
  o.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  expect_failure(o);  // tessellation without patches
  Options n;
  n.tessellation = false;
  expect_failure(n);  // patches without tessellation
}

TEST_F(TessellationBadInput, PatchSizeOutOfRange) {
  for (uint32_t points : {0u, 33u}) {
    Options o;
    o.patch_points = points;
    expect_failure(o);
  }
}

TEST_F(TessellationBadInput, NoDomainAnywhere) {
  std::vector<uint32_t> tesc = load_spirv("tess_quad.tesc"), tese = load_spirv("tess_quad.tese");
  std::vector<uint32_t> unused = tesc;
  move_modes(unused, tese);  // the modes leave the evaluation shader for a copy not used
  Options o;
  o.tesc_words = &tesc;
  o.tese_words = &tese;
  expect_failure(o);
}
