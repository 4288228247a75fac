// Geometry shaders end to end (32x32 RGBA8 target, dynamic rendering): each
// test draws with a geometry stage whose output covers axis-aligned
// rectangles with edges on pixel boundaries (or horizontal lines between
// them), so the test computes the exact image itself: points into squares
// with gl_PrimitiveIDIn, primitives skipped, instanced invocations, line
// strips cut by EndPrimitive, the strip winding rule under culling, the
// adjacency topologies (and primitive restart with them), and the
// pipeline-statistics counters of the geometry stage; through graphics
// pipeline libraries; 1024 output vertices and 1024 output components;
// gl_PointSize of the stage's points; and bad input (over the OutputVertices
// and total output components limits, adjacency without a geometry stage)
// giving errors. Triangle strips with adjacency: strip_adjacency_test.cpp.
#include <array>
#include <cmath>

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
// A vertex at framebuffer coordinates (x, y) in pixels (32 pixels = 2 in NDC).
Vertex at(float x, float y, float r = 0, float g = 0, float b = 0) {
  return {{x / 16.0f - 1.0f, y / 16.0f - 1.0f, 0.0f, 1.0f}, {r, g, b, 1.0f}};
}
uint8_t unorm8(double v) { return uint8_t(std::lround(v * 255.0)); }

void fill(Image& img, int x0, int y0, int x1, int y1, const Rgba& c) {
  for (int y = std::max(y0, 0); y < std::min(y1, int(kSize)); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, int(kSize)); ++x) img[size_t(y) * kSize + x] = c;
}

// geom_quad.geom's push constants.
struct Push {
  float half_size = 2.0f / 16.0f;  // 2 pixels
  uint32_t skip_odd = 0;
};

class GeometryShader : public VkTest {
 protected:
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  GeometryShader() {
    f2_.features.geometryShader = VK_TRUE;
    f2_.features.pipelineStatisticsQuery = VK_TRUE;
    f2_.pNext = &f13_;
    f13_.dynamicRendering = VK_TRUE;
    device_features_chain_ = &f2_;
  }
  VkShaderModule vs_ = VK_NULL_HANDLE, fs_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::vector<VkShaderModule> modules_;
  std::vector<VkPipeline> pipelines_;

  VkShaderModule module(const char* name, uint32_t output_vertices = 0) {
    std::vector<uint32_t> code = load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    // OpExecutionMode %main OutputVertices n, optionally replaced (bad-input tests).
    for (size_t i = 5; output_vertices && i < code.size(); i += code[i] >> 16)
      if ((code[i] & 0xffffu) == 16 && code[i + 2] == 26) code[i + 3] = output_vertices;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateShaderModule(device_, &ci, nullptr, &m), VK_SUCCESS);
    modules_.push_back(m);
    return m;
  }

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    vs_ = module("geom.vert");
    fs_ = module("geom.frag");
    VkPushConstantRange pcr{VK_SHADER_STAGE_GEOMETRY_BIT, 0, 8};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 0, nullptr, 1, &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      for (VkShaderModule m : modules_) vkDestroyShaderModule(device_, m, nullptr);
    }
    VkTest::TearDown();
  }

  // `libraries`: as two graphics pipeline libraries (vertex input + pre-rasterization
  // with the geometry stage; fragment shader + output) linked into the pipeline.
  // Bad-input tests: `gs` null leaves the geometry stage out, `output_vertices`
  // replaces its OutputVertices, and `result_` gets what creation returned.
  VkResult result_ = VK_SUCCESS;
  bool expect_success_ = true;
  VkPipeline pipeline(const char* gs, VkPrimitiveTopology topo, VkCullModeFlags cull = VK_CULL_MODE_NONE,
                      bool restart = false, bool libraries = false, uint32_t output_vertices = 0) {
    VkPipelineShaderStageCreateInfo stages[3] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs_, "main"},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_GEOMETRY_BIT,
         gs ? module(gs, output_vertices) : VK_NULL_HANDLE, "main"},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs_, "main"}};
    if (!gs) stages[1] = stages[2];
    VkVertexInputBindingDescription vb{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va[2] = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
                                               {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, 16}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0, 1,
                                            &vb, 2, va};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = topo;
    ia.primitiveRestartEnable = restart;
    VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
    VkRect2D scissor{{0, 0}, {kSize, kSize}};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                         &viewport, 1, &scissor};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.lineWidth = 1.0f;
    rs.cullMode = cull;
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
    gp.stageCount = gs ? 3 : 2;
    gp.pStages = stages;
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pViewportState = &vp;
    gp.pRasterizationState = &rs;
    gp.pMultisampleState = &ms;
    gp.pColorBlendState = &cb;
    gp.layout = layout_;
    VkPipeline p = VK_NULL_HANDLE;
    if (libraries) {
      // As in graphics_pipeline_library_test: the attachment formats only in the
      // fragment parts and (ignored) blend / depth states everywhere, which the
      // validation layer (1.3.239) wants.
      VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
      gp.pDepthStencilState = &ds;
      VkGraphicsPipelineLibraryCreateInfoEXT part{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_LIBRARY_CREATE_INFO_EXT};
      gp.pNext = &part;
      gp.flags = VK_PIPELINE_CREATE_LIBRARY_BIT_KHR;
      VkPipeline libs[2] = {};
      part.flags = VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT |
                   VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT;
      gp.stageCount = 2;
      EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &libs[0]), VK_SUCCESS);
      part.flags = VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT |
                   VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT;
      gp.stageCount = 1;
      gp.pStages = stages + 2;
      part.pNext = &ri;
      EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &libs[1]), VK_SUCCESS);
      VkPipelineLibraryCreateInfoKHR li{VK_STRUCTURE_TYPE_PIPELINE_LIBRARY_CREATE_INFO_KHR, nullptr, 2, libs};
      VkGraphicsPipelineCreateInfo link{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &li};
      link.layout = layout_;
      link.pColorBlendState = &cb;
      link.pDepthStencilState = &ds;
      EXPECT_EQ(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &link, nullptr, &p), VK_SUCCESS);
      pipelines_.insert(pipelines_.end(), libs, libs + 2);  // the validation layer reads them at draws
    } else {
      result_ = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &p);
      if (expect_success_) {
        EXPECT_EQ(result_, VK_SUCCESS);
      }
    }
    pipelines_.push_back(p);
    return p;
  }

  // Draws `verts` (through `indices` when given) and reads the image back;
  // `stats` (3 values) gets GEOMETRY_SHADER_INVOCATIONS, _PRIMITIVES and CLIPPING_INVOCATIONS.
  Image draw(VkPipeline p, const std::vector<Vertex>& verts, Push push = {}, const std::vector<uint32_t>& indices = {},
             uint64_t* stats = nullptr) {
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
    TestBuffer ib = make_buffer(std::max<size_t>(indices.size(), 1) * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    if (!indices.empty()) std::memcpy(ib.data, indices.data(), indices.size() * 4);
    TestBuffer out = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkQueryPool qp = VK_NULL_HANDLE;
    if (stats) {
      VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      qci.queryType = VK_QUERY_TYPE_PIPELINE_STATISTICS;
      qci.queryCount = 1;
      qci.pipelineStatistics = VK_QUERY_PIPELINE_STATISTIC_GEOMETRY_SHADER_INVOCATIONS_BIT |
                               VK_QUERY_PIPELINE_STATISTIC_GEOMETRY_SHADER_PRIMITIVES_BIT |
                               VK_QUERY_PIPELINE_STATISTIC_CLIPPING_INVOCATIONS_BIT;
      EXPECT_EQ(vkCreateQueryPool(device_, &qci, nullptr, &qp), VK_SUCCESS);
    }
    VkCommandBuffer cb = begin_commands();
    if (qp) vkCmdResetQueryPool(cb, qp, 0, 1);
    mosaic_test::begin_color_rendering(cb, img.image, view, kSize);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_GEOMETRY_BIT, 0, sizeof(push), &push);
    VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cb, 0, 1, &vb.buffer, &zero);
    if (qp) vkCmdBeginQuery(cb, qp, 0, 0);
    if (indices.empty()) {
      vkCmdDraw(cb, uint32_t(verts.size()), 1, 0, 0);
    } else {
      vkCmdBindIndexBuffer(cb, ib.buffer, 0, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cb, uint32_t(indices.size()), 1, 0, 0, 0);
    }
    if (qp) vkCmdEndQuery(cb, qp, 0);
    mosaic_test::end_color_rendering(cb, img.image);
    VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
    submit_and_wait(cb);
    if (qp) {
      EXPECT_EQ(vkGetQueryPoolResults(device_, qp, 0, 1, 3 * 8, stats, 8, VK_QUERY_RESULT_64_BIT), VK_SUCCESS);
      vkDestroyQueryPool(device_, qp, nullptr);
    }
    vkDestroyImageView(device_, view, nullptr);
    Image result(size_t(kSize) * kSize);
    std::memcpy(result.data(), out.data, result.size() * 4);
    return result;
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

// Five points, colours from their index; squares of 4x4 pixels around them.
const int kPoints[5][2] = {{4, 4}, {12, 6}, {20, 20}, {27, 10}, {8, 26}};
std::vector<Vertex> five_points() {
  std::vector<Vertex> v;
  for (int i = 0; i < 5; ++i) v.push_back(at(float(kPoints[i][0]), float(kPoints[i][1]), 0.2f * float(i + 1), 1.0f, 0.5f));
  return v;
}
Rgba point_color(int i) { return {unorm8(0.2 * (i + 1)), 255, unorm8(0.5), uint8_t(i)}; }  // alpha: gl_PrimitiveIDIn

}  // namespace

TEST_F(GeometryShader, PointsBecomeSquaresWithPrimitiveIds) {
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int i = 0; i < 5; ++i) fill(want, kPoints[i][0] - 2, kPoints[i][1] - 2, kPoints[i][0] + 2, kPoints[i][1] + 2, point_color(i));
  expect_image(draw(pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST), five_points()), want);
}

// The geometry stage travels in the pre-rasterization library.
class GeometryShaderLibraries : public GeometryShader {
 protected:
  VkPhysicalDeviceGraphicsPipelineLibraryFeaturesEXT gpl_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_FEATURES_EXT};
  GeometryShaderLibraries() {
    device_extensions_.push_back(VK_KHR_PIPELINE_LIBRARY_EXTENSION_NAME);
    device_extensions_.push_back(VK_EXT_GRAPHICS_PIPELINE_LIBRARY_EXTENSION_NAME);
    gpl_.graphicsPipelineLibrary = VK_TRUE;
    f13_.pNext = &gpl_;
  }
};

TEST_F(GeometryShaderLibraries, PointsBecomeSquares) {
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int i = 0; i < 5; ++i) fill(want, kPoints[i][0] - 2, kPoints[i][1] - 2, kPoints[i][0] + 2, kPoints[i][1] + 2, point_color(i));
  VkPipeline p = pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, true);
  expect_image(draw(p, five_points()), want);
}

TEST_F(GeometryShader, OddPrimitivesEmitNothingAndAreCounted) {
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int i = 0; i < 5; i += 2) fill(want, kPoints[i][0] - 2, kPoints[i][1] - 2, kPoints[i][0] + 2, kPoints[i][1] + 2, point_color(i));
  Push push;
  push.skip_odd = 1;
  uint64_t stats[3] = {};
  expect_image(draw(pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST), five_points(), push, {}, stats), want);
  EXPECT_EQ(stats[0], 5u);  // geometry invocations: one per point
  EXPECT_EQ(stats[1], 6u);  // three 4-vertex strips of two triangles
  EXPECT_EQ(stats[2], 6u);  // clipping sees the geometry stage's triangles
}

TEST_F(GeometryShader, InstancedInvocations) {
  std::vector<Vertex> v = {at(4, 6, 0.4f), at(4, 20, 0.8f)};
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int p = 0; p < 2; ++p)
    for (int i = 0; i < 4; ++i) {
      int cx = 4 + 4 * i, cy = p == 0 ? 6 : 20;
      fill(want, cx - 1, cy - 1, cx + 1, cy + 1, Rgba{unorm8(p == 0 ? 0.4 : 0.8), uint8_t(i), 0, uint8_t(p)});
    }
  expect_image(draw(pipeline("geom_invocations.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST), v), want);
}

TEST_F(GeometryShader, LineStripsCutByEndPrimitive) {
  // Points on a pixel boundary in x and a pixel centre in y: each line covers
  // pixels x-3 .. x+2 of its row (the line's half-pixel band ends on pixel edges).
  const int pts[2][2] = {{10, 3}, {20, 17}};
  std::vector<Vertex> v;
  for (auto& p : pts) v.push_back(at(float(p[0]), float(p[1]) + 0.5f, 1.0f, 0.5f, 0.25f));
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (auto& p : pts)
    for (int row = 0; row < 2; ++row)
      fill(want, p[0] - 3, p[1] + 4 * row, p[0] + 3, p[1] + 4 * row + 1, Rgba{255, unorm8(0.5), unorm8(0.25), 255});
  expect_image(draw(pipeline("geom_lines.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST), v), want);
}

TEST_F(GeometryShader, TriangleStripWindingUnderCulling) {
  // Both triangles of each square face the same way, so exactly one cull mode keeps the whole square.
  std::vector<Vertex> v = {at(8, 8, 1.0f)};
  Image full(size_t(kSize) * kSize, Rgba{0, 0, 0, 0}), empty = full;
  fill(full, 6, 6, 10, 10, Rgba{255, 0, 0, 0});
  Image front = draw(pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_FRONT_BIT), v);
  Image back = draw(pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_BACK_BIT), v);
  const bool front_kept = front == full;
  expect_image(front, front_kept ? full : empty);
  expect_image(back, front_kept ? empty : full);
}

TEST_F(GeometryShader, TriangleListWithAdjacencyDeliversAllSixVertices) {
  // Per primitive: decoys at 0, 2, 4; the rectangle's corners at 1 and 3; its colour at 5.
  std::vector<Vertex> v;
  const int rects[2][4] = {{2, 3, 9, 12}, {15, 18, 30, 29}};
  for (int p = 0; p < 2; ++p) {
    const int* r = rects[p];
    v.push_back(at(0, 0, 0.1f));
    v.push_back(at(float(r[0]), float(r[1])));
    v.push_back(at(31, 0, 0.1f));
    v.push_back(at(float(r[2]), float(r[3])));
    v.push_back(at(0, 31, 0.1f));
    v.push_back(at(0, 0, p == 0 ? 0.6f : 0.2f, 0.4f, 1.0f));
  }
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int p = 0; p < 2; ++p)
    fill(want, rects[p][0], rects[p][1], rects[p][2], rects[p][3], Rgba{unorm8(p == 0 ? 0.6 : 0.2), unorm8(0.4), 255, 255});
  expect_image(draw(pipeline("geom_adj_tri.geom", VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST_WITH_ADJACENCY), v), want);
}

namespace {
// Lines with adjacency as geom_adj_line.geom draws them: the rectangle from
// vertex 0 to vertex 3 of each primitive in vertex 2's colour, alpha = primitive id.
void add_line_prim(Image& want, const std::vector<Vertex>& v, const uint32_t idx[4], uint32_t id) {
  auto px = [](float ndc) { return int(std::lround((ndc + 1.0f) * 16.0f)); };
  const Vertex &a = v[idx[0]], &b = v[idx[3]], &c = v[idx[2]];
  fill(want, px(a.pos[0]), px(a.pos[1]), px(b.pos[0]), px(b.pos[1]),
       Rgba{unorm8(c.color[0]), unorm8(c.color[1]), unorm8(c.color[2]), uint8_t(id)});
}
std::vector<Vertex> line_vertices() {
  // Rectangles from v_i to v_i+3 must not overlap: corners step right and down.
  std::vector<Vertex> v;
  for (int i = 0; i < 9; ++i) v.push_back(at(float(3 * i), float(3 * i), 0.1f * float(i + 1), 0.5f, 0.75f));
  return v;
}
}  // namespace

TEST_F(GeometryShader, LineListWithAdjacency) {
  std::vector<Vertex> v = line_vertices();
  v.resize(8);
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  const uint32_t p0[4] = {0, 1, 2, 3}, p1[4] = {4, 5, 6, 7};
  add_line_prim(want, v, p0, 0);
  add_line_prim(want, v, p1, 1);
  expect_image(draw(pipeline("geom_adj_line.geom", VK_PRIMITIVE_TOPOLOGY_LINE_LIST_WITH_ADJACENCY), v), want);
}

TEST_F(GeometryShader, LineStripWithAdjacencyAndRestart) {
  // Indices 0-4 (two primitives), restart, 5-8 (one): gl_PrimitiveIDIn runs on across the restart.
  std::vector<Vertex> v = line_vertices();
  std::vector<uint32_t> idx = {0, 1, 2, 3, 4, 0xffffffffu, 5, 6, 7, 8};
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  const uint32_t p0[4] = {0, 1, 2, 3}, p1[4] = {1, 2, 3, 4}, p2[4] = {5, 6, 7, 8};
  add_line_prim(want, v, p0, 0);
  add_line_prim(want, v, p1, 1);
  add_line_prim(want, v, p2, 2);
  expect_image(draw(pipeline("geom_adj_line.geom", VK_PRIMITIVE_TOPOLOGY_LINE_STRIP_WITH_ADJACENCY,
                             VK_CULL_MODE_NONE, true), v, Push{}, idx), want);
}

// Invalid usage the validation layer would report (so it is off here): an
// error result and no pipeline, never a crash.
class GeometryShaderBadInput : public GeometryShader {
 protected:
  GeometryShaderBadInput() {
    use_validation_ = false;
    expect_success_ = false;
  }
};

TEST_F(GeometryShaderBadInput, OutputVerticesOverTheLimit) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  const uint32_t limit = props.limits.maxGeometryOutputVertices;
  EXPECT_EQ(limit, 1024u);  // lavapipe's
  VkPipeline p = pipeline("geom_1024_points.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, limit + 1);
  EXPECT_NE(result_, VK_SUCCESS);
  EXPECT_EQ(p, VK_NULL_HANDLE);
  p = pipeline("geom_1024_points.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, limit);
  EXPECT_EQ(result_, VK_SUCCESS);  // the limit itself is fine
  EXPECT_NE(p, VK_NULL_HANDLE);
}

TEST_F(GeometryShaderBadInput, TotalOutputComponentsOverTheLimit) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical_, &props);
  EXPECT_EQ(props.limits.maxGeometryTotalOutputComponents, 1024u);
  // Mosaic counts the Location variables' components (9 here), not the
  // built-ins: 114 x 9 is over 1024, 113 x 9 is not.
  VkPipeline p = pipeline("geom_total_components.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false,
                          false, 114);
  EXPECT_NE(result_, VK_SUCCESS);
  EXPECT_EQ(p, VK_NULL_HANDLE);
  p = pipeline("geom_total_components.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, 113);
  EXPECT_EQ(result_, VK_SUCCESS);
  // geom_quad.geom's 4 components: 256 vertices fit, 257 do not.
  p = pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, 257);
  EXPECT_NE(result_, VK_SUCCESS);
  p = pipeline("geom_quad.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, 256);
  EXPECT_EQ(result_, VK_SUCCESS);
}

// Adjacency topologies need the geometryShader feature, not a geometry stage:
// without one the main primitives are drawn (Render.AdjacencyWithoutGeometryStage).
TEST_F(GeometryShaderBadInput, AdjacencyWithoutGeometryStage) {
  EXPECT_NE(pipeline(nullptr, VK_PRIMITIVE_TOPOLOGY_LINE_LIST_WITH_ADJACENCY), VK_NULL_HANDLE);
  EXPECT_EQ(result_, VK_SUCCESS);
  EXPECT_NE(pipeline(nullptr, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP_WITH_ADJACENCY), VK_NULL_HANDLE);
  EXPECT_EQ(result_, VK_SUCCESS);
}

TEST_F(GeometryShader, ThousandTwentyFourVerticesOfOneComponent) {
  fs_ = module("geom_one_float.frag");
  uint64_t stats[3] = {};
  VkPipeline p = pipeline("geom_1024_values.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, 1024);
  draw(p, {at(0, 0), at(1, 1)}, Push{}, {}, stats);
  EXPECT_EQ(stats[0], 2u);
  EXPECT_EQ(stats[1], 2048u);  // every vertex of both invocations is a point
}

// The validation layer counts gl_PerVertex's 7 components into
// maxGeometryTotalOutputComponents (lavapipe and Mosaic count the Location
// variables), so 1024 positioned points run without it.
class GeometryShaderUnvalidated : public GeometryShader {
 protected:
  GeometryShaderUnvalidated() { use_validation_ = false; }
};

TEST_F(GeometryShaderUnvalidated, ThousandTwentyFourOutputVertices) {
  // One input point, 1024 points out: every pixel, its value from its index.
  fs_ = module("geom_one_float.frag");
  Image want(size_t(kSize) * kSize);
  for (int i = 0; i < 1024; ++i) want[size_t(i)] = Rgba{uint8_t((i * 7) % 251 + 1), 255, 0, 255};
  uint64_t stats[3] = {};
  VkPipeline p = pipeline("geom_1024_points.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST, VK_CULL_MODE_NONE, false, false, 1024);
  expect_image(draw(p, {at(0, 0)}, Push{}, {}, stats), want);
  EXPECT_EQ(stats[0], 1u);
  EXPECT_EQ(stats[1], 1024u);
}

TEST_F(GeometryShader, TotalOutputComponentsAtTheLimit) {
  // 64 vertices of two vec4s and a float: the first two rows, the rest untouched.
  fs_ = module("geom_two_vec4.frag");
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  for (int i = 0; i < 64; ++i) want[size_t(i)] = Rgba{uint8_t(i), uint8_t(127 - i), unorm8(0.875), 255};
  // Two input points: two lanes' vertex lists (the second's points lie on the first's).
  expect_image(draw(pipeline("geom_total_components.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST), {at(0, 0), at(1, 1)}),
               want);
}

// With shaderTessellationAndGeometryPointSize enabled a points stage must write
// gl_PointSize (VUID-VkGraphicsPipelineCreateInfo-Geometry-07725), so only here.
class GeometryShaderPointSize : public GeometryShader {
 protected:
  GeometryShaderPointSize() { f2_.features.shaderTessellationAndGeometryPointSize = VK_TRUE; }
};

TEST_F(GeometryShaderPointSize, PointSizesOfTheGeometryStage) {
  // Sizes 1, 3, 8 (by primitive id): odd sizes centred on a pixel centre, the
  // even one on a pixel corner, so every square's edges lie on pixel edges.
  std::vector<Vertex> v = {at(10.5f, 6.5f, 1.0f), at(20.5f, 8.5f, 0.0f, 1.0f), at(12, 22, 0.0f, 0.0f, 1.0f),
                           at(27.5f, 27.5f, 1.0f, 1.0f)};
  Image want(size_t(kSize) * kSize, Rgba{0, 0, 0, 0});
  fill(want, 10, 6, 11, 7, Rgba{255, 0, 0, 255});
  fill(want, 19, 7, 22, 10, Rgba{0, 255, 0, 255});
  fill(want, 8, 18, 16, 26, Rgba{0, 0, 255, 255});
  fill(want, 27, 27, 28, 28, Rgba{255, 255, 0, 255});  // primitive 3: size 1 again
  expect_image(draw(pipeline("geom_point_size.geom", VK_PRIMITIVE_TOPOLOGY_POINT_LIST), v), want);
}
