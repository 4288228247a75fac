// Multiple viewports (multiViewport, maxViewports 16) and gl_ViewportIndex
// written by the geometry, vertex and tessellation evaluation stages
// (shaderOutputViewportIndex) and read by the fragment stage. Each primitive
// uses the viewport transform, the depth range and the scissor of its
// provoking vertex's gl_ViewportIndex. The shaders (shaders/viewport*) draw
// quads over an NDC rectangle; the test maps that rectangle through each
// viewport itself, clips it to the viewport and the scissor, and computes
// every pixel's colour (red: the fragment's gl_ViewportIndex + 1, green: the
// index the stage wrote + 1) and depth (minDepth + (maxDepth - minDepth) * z,
// clamped to the viewport's range with depth clamping).
#include <algorithm>
#include <array>
#include <cstring>
#include <functional>

#include "api/graphics_util.h"

using mosaic_test::load_spirv;
using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

constexpr uint32_t kSize = 64;
constexpr VkFormat kColor = VK_FORMAT_R8G8B8A8_UNORM;
constexpr VkFormat kDepth = VK_FORMAT_D32_SFLOAT;
constexpr float kClearDepth = 0.875f;
using Rgba = std::array<uint8_t, 4>;

// The shaders' push constants: NDC rectangle (x0, y0, x1, y1), depth, first viewport index.
struct Push {
  float rect[4];
  float z;
  int32_t first;
};

// What the test expects: colour and depth per pixel, rows top to bottom.
struct Expected {
  std::vector<Rgba> color = std::vector<Rgba>(kSize * kSize, Rgba{0, 0, 0, 0});
  std::vector<float> depth = std::vector<float>(kSize * kSize, kClearDepth);

  // A quad over NDC rectangle `r` at depth `z` into viewport `v` and scissor
  // `s`: the pixels whose centre lies inside the mapped rectangle, the
  // viewport and the scissor (the rectangles' edges lie on pixel boundaries).
  void quad(const VkViewport& v, const VkRect2D& s, const float r[4], float z, uint32_t fragment_index,
            uint32_t written_index, bool clamp = false) {
    auto map = [](double o, double extent, double ndc) { return o + (ndc + 1.0) * extent / 2.0; };
    const double xa = map(v.x, v.width, r[0]), xb = map(v.x, v.width, r[2]);
    const double ya = map(v.y, v.height, r[1]), yb = map(v.y, v.height, r[3]);
    const double x0 = std::max(std::min(xa, xb), std::min<double>(v.x, v.x + v.width));
    const double x1 = std::min(std::max(xa, xb), std::max<double>(v.x, v.x + v.width));
    const double y0 = std::max(std::min(ya, yb), std::min<double>(v.y, v.y + v.height));
    const double y1 = std::min(std::max(ya, yb), std::max<double>(v.y, v.y + v.height));
    double d = double(v.minDepth) + (double(v.maxDepth) - double(v.minDepth)) * z;
    if (clamp) d = std::clamp<double>(d, std::min(v.minDepth, v.maxDepth), std::max(v.minDepth, v.maxDepth));
    for (int y = 0; y < int(kSize); ++y)
      for (int x = 0; x < int(kSize); ++x) {
        const double cx = x + 0.5, cy = y + 0.5;
        if (!(cx > x0 && cx < x1 && cy > y0 && cy < y1)) continue;
        if (x < s.offset.x || x >= s.offset.x + int(s.extent.width) || y < s.offset.y ||
            y >= s.offset.y + int(s.extent.height))
          continue;
        color[y * kSize + x] = {uint8_t(fragment_index + 1), uint8_t(written_index + 1), 0, 255};
        depth[y * kSize + x] = float(d);
      }
  }
};

// A 16 x 16 cell of the 4 x 4 grid over the target.
VkViewport cell(uint32_t i, float min_depth = 0.0f, float max_depth = 1.0f) {
  return {float(16 * (i % 4)), float(16 * (i / 4)), 16.0f, 16.0f, min_depth, max_depth};
}

class Viewports : public VkTest {
 protected:
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  enum Module { kIndexVert, kPointVert, kGeom, kTesc, kTese, kFrag, kModules };
  VkShaderModule modules_[kModules] = {};
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines_;
  TestImage color_, depth_;
  VkImageView color_view_ = VK_NULL_HANDLE, depth_view_ = VK_NULL_HANDLE;

  Viewports() {
    f2_.features.multiViewport = VK_TRUE;
    f2_.features.geometryShader = VK_TRUE;
    f2_.features.tessellationShader = VK_TRUE;
    f2_.features.depthClamp = VK_TRUE;
    f2_.pNext = &f12_;
    f12_.shaderOutputViewportIndex = VK_TRUE;
    f12_.shaderOutputLayer = VK_TRUE;
    f12_.pNext = &f13_;
    f13_.dynamicRendering = VK_TRUE;
    device_features_chain_ = &f2_;
  }

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    VkPhysicalDeviceVulkan12Features f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
    vkGetPhysicalDeviceFeatures2(physical_, &f2);
    ASSERT_TRUE(f2.features.multiViewport);
    ASSERT_TRUE(f.shaderOutputViewportIndex);
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(physical_, &props);
    ASSERT_EQ(props.limits.maxViewports, 16u);
    const char* names[kModules] = {"viewport_index.vert", "viewport_point.vert", "viewport.geom",
                                   "viewport.tesc",       "viewport.tese",       "viewport.frag"};
    for (int m = 0; m < kModules; ++m) {
      std::vector<uint32_t> code = load_spirv(names[m]);
      ASSERT_FALSE(code.empty()) << names[m];
      VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
      VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &modules_[m]));
    }
    VkPushConstantRange pcr{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT, 0, sizeof(Push)};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 0, nullptr, 1, &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
    color_ = make_image_2d(kColor, kSize, kSize, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    depth_ = make_image_2d(kDepth, kSize, kSize,
                           VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    auto view = [&](VkImage img, VkFormat f, VkImageAspectFlags aspect, VkImageView* out) {
      VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
      vci.image = img;
      vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
      vci.format = f;
      vci.subresourceRange = {aspect, 0, 1, 0, 1};
      VK_CHECK(vkCreateImageView(device_, &vci, nullptr, out));
    };
    view(color_.image, kColor, VK_IMAGE_ASPECT_COLOR_BIT, &color_view_);
    view(depth_.image, kDepth, VK_IMAGE_ASPECT_DEPTH_BIT, &depth_view_);
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      vkDestroyImageView(device_, color_view_, nullptr);
      vkDestroyImageView(device_, depth_view_, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      for (VkShaderModule m : modules_) vkDestroyShaderModule(device_, m, nullptr);
    }
    VkTest::TearDown();
  }

  enum class Stages { kVertex, kGeometry, kTessellation };
  struct PipelineDesc {
    Stages stages = Stages::kVertex;
    // Static state: the counts, and the arrays unless dynamic (then null).
    uint32_t viewport_count = 0, scissor_count = 0;
    const VkViewport* viewports = nullptr;
    const VkRect2D* scissors = nullptr;
    std::vector<VkDynamicState> dynamic;
    bool depth_clamp = false;
  };

  // Depth test ALWAYS with writes, one colour attachment, dynamic rendering.
  VkPipeline make_pipeline(const PipelineDesc& d) {
    VkPipeline p = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, create_pipeline(d, &p));
    pipelines_.push_back(p);
    return p;
  }
  VkResult create_pipeline(const PipelineDesc& d, VkPipeline* out) {
    auto stage = [&](VkShaderStageFlagBits s, Module m) {
      return VkPipelineShaderStageCreateInfo{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, s,
                                             modules_[m], "main"};
    };
    std::vector<VkPipelineShaderStageCreateInfo> stages = {stage(VK_SHADER_STAGE_FRAGMENT_BIT, kFrag)};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    if (d.stages == Stages::kGeometry) {
      stages.push_back(stage(VK_SHADER_STAGE_VERTEX_BIT, kPointVert));
      stages.push_back(stage(VK_SHADER_STAGE_GEOMETRY_BIT, kGeom));
      ia.topology = VK_PRIMITIVE_TOPOLOGY_POINT_LIST;
    } else {
      stages.push_back(stage(VK_SHADER_STAGE_VERTEX_BIT, kIndexVert));
    }
    VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    ts.patchControlPoints = 3;
    if (d.stages == Stages::kTessellation) {
      stages.push_back(stage(VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, kTesc));
      stages.push_back(stage(VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, kTese));
      ia.topology = VK_PRIMITIVE_TOPOLOGY_PATCH_LIST;
    }
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0,
                                         d.viewport_count, d.viewports, d.scissor_count, d.scissors};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.depthClampEnable = d.depth_clamp;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_ALWAYS;
    VkPipelineColorBlendAttachmentState cba{};
    cba.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &cba;
    VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO, nullptr, 0,
                                         uint32_t(d.dynamic.size()), d.dynamic.data()};
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &kColor;
    ri.depthAttachmentFormat = kDepth;
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &ri};
    gp.stageCount = uint32_t(stages.size());
    gp.pStages = stages.data();
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pTessellationState = d.stages == Stages::kTessellation ? &ts : nullptr;
    gp.pViewportState = &vp;
    gp.pRasterizationState = &rs;
    gp.pMultisampleState = &ms;
    gp.pDepthStencilState = &ds;
    gp.pColorBlendState = &cb;
    gp.pDynamicState = &dyn;
    gp.layout = layout_;
    return vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, out);
  }

  void push(VkCommandBuffer cb, const float rect[4], float z, int32_t first) {
    Push p{{rect[0], rect[1], rect[2], rect[3]}, z, first};
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT, 0, sizeof(p), &p);
  }

  void barrier(VkCommandBuffer cb, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
               VkPipelineStageFlags src_stage, VkAccessFlags src, VkPipelineStageFlags dst_stage, VkAccessFlags dst) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = src;
    b.dstAccessMask = dst;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {aspect, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
  }

  // Records `draw` in one dynamic rendering instance over the colour (cleared
  // to 0) and depth (cleared to kClearDepth) targets and compares both with `want`.
  void render_and_check(const std::function<void(VkCommandBuffer)>& draw, const Expected& want) {
    constexpr VkPipelineStageFlags kTests =
        VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    VkCommandBuffer cb = begin_commands();
    barrier(cb, color_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
            VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0,
            VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
    barrier(cb, depth_.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
            VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, kTests,
            VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = color_view_;
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    da.imageView = depth_view_;
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    da.clearValue.depthStencil = {kClearDepth, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {kSize, kSize}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    ri.pDepthAttachment = &da;
    vkCmdBeginRendering(cb, &ri);
    draw(cb);
    vkCmdEndRendering(cb);
    barrier(cb, color_.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    barrier(cb, depth_.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kTests, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    TestBuffer out = make_buffer(2 * kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkBufferImageCopy cr{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, color_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &cr);
    VkBufferImageCopy dr{kSize * kSize * 4, 0, 0, {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, depth_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &dr);
    submit_and_wait(cb);
    int bad = 0;
    for (uint32_t i = 0; i < kSize * kSize && bad < 8; ++i) {
      const uint8_t* px = out.data + i * 4;
      float d;
      std::memcpy(&d, out.data + kSize * kSize * 4 + i * 4, 4);
      const Rgba& w = want.color[i];
      if (std::equal(w.begin(), w.end(), px) && d == want.depth[i]) continue;
      ++bad;
      ADD_FAILURE() << "pixel " << i % kSize << "," << i / kSize << ": colour " << int(px[0]) << " " << int(px[1])
                    << " " << int(px[2]) << " " << int(px[3]) << ", depth " << d << "; expected " << int(w[0]) << " "
                    << int(w[1]) << " " << int(w[2]) << " " << int(w[3]) << ", depth " << want.depth[i];
    }
  }
};

// Invalid usage the validation layer would stop, checked without it.
class ViewportsInvalid : public Viewports {
 protected:
  ViewportsInvalid() { use_validation_ = false; }
};

}  // namespace

// A geometry stage emits one quad per viewport index 0..15 into a 4 x 4 grid
// of static viewports (odd ones flipped: negative height), each with its own
// depth range and its own scissor, some reaching into the neighbouring cells
// (the viewport still bounds the quad, which extends past it in NDC).
TEST_F(Viewports, GeometryShaderSixteenViewportsAndScissors) {
  VkViewport vps[16];
  VkRect2D scs[16];
  for (uint32_t i = 0; i < 16; ++i) {
    vps[i] = cell(i, float(i) / 32.0f, 1.0f - float(i) / 64.0f);
    if (i % 2) {
      vps[i].y += 16.0f;
      vps[i].height = -16.0f;
    }
    const int32_t x = int32_t(16 * (i % 4) + i % 3), y = std::max(0, int32_t(16 * (i / 4)) - 2 + int32_t(i % 4));
    scs[i] = {{x, y}, {9 + i % 8, 14 + i % 5}};
  }
  PipelineDesc d;
  d.stages = Stages::kGeometry;
  d.viewport_count = d.scissor_count = 16;
  d.viewports = vps;
  d.scissors = scs;
  VkPipeline p = make_pipeline(d);
  const float rect[4] = {-0.5f, -1.25f, 1.5f, 0.5f};
  const float z = 0.5f;
  Expected want;
  for (uint32_t i = 0; i < 16; ++i) want.quad(vps[i], scs[i], rect, z, i, i);
  render_and_check(
      [&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        push(cb, rect, z, 0);
        vkCmdDraw(cb, 1, 1, 0, 0);
      },
      want);
}

// The vertex stage writes gl_ViewportIndex (quad q into viewport q); counts
// and arrays are dynamic (VIEWPORT_WITH_COUNT, SCISSOR_WITH_COUNT): six
// overlapping viewports (one flipped, its own scissors), the quads land in
// API order; then two new viewports with counts of 2 for a second draw over
// the first.
TEST_F(Viewports, VertexShaderViewportIndexDynamicCounts) {
  PipelineDesc d;
  d.dynamic = {VK_DYNAMIC_STATE_VIEWPORT_WITH_COUNT, VK_DYNAMIC_STATE_SCISSOR_WITH_COUNT};
  VkPipeline p = make_pipeline(d);
  VkViewport vps[6];
  VkRect2D scs[6];
  for (uint32_t i = 0; i < 6; ++i) {
    vps[i] = {float(7 * i), float(4 * i), 24.0f, 20.0f, 0.0f, 1.0f};
    scs[i] = i >= 2 && i < 5 ? VkRect2D{{int32_t(7 * i + 2), int32_t(4 * i + 3)}, {15, 12}} : VkRect2D{{0, 0}, {kSize, kSize}};
  }
  vps[4] = {40.0f, 34.0f, 20.0f, -30.0f, 0.25f, 0.5f};
  const VkViewport second[2] = {{2.0f, 40.0f, 20.0f, 20.0f, 0.5f, 1.0f}, {50.0f, 0.0f, 14.0f, 60.0f, 1.0f, 0.0f}};
  const VkRect2D second_sc[2] = {{{0, 44}, {64, 10}}, {{52, 10}, {64, 20}}};
  const float full[4] = {-1.0f, -1.0f, 1.0f, 1.0f}, half[4] = {-1.0f, -1.0f, 0.5f, 0.0f};
  Expected want;
  for (uint32_t q = 0; q < 6; ++q) want.quad(vps[q], scs[q], full, 0.25f, q, q);
  for (uint32_t q = 0; q < 2; ++q) want.quad(second[q], second_sc[q], half, 0.75f, q, q);
  render_and_check(
      [&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        vkCmdSetViewportWithCount(cb, 6, vps);
        vkCmdSetScissorWithCount(cb, 6, scs);
        push(cb, full, 0.25f, 0);
        vkCmdDraw(cb, 6 * 6, 1, 0, 0);
        vkCmdSetViewportWithCount(cb, 2, second);
        vkCmdSetScissorWithCount(cb, 2, second_sc);
        push(cb, half, 0.75f, 0);
        vkCmdDraw(cb, 2 * 6, 1, 0, 0);
      },
      want);
}

// Each viewport's depth range (VK_DYNAMIC_STATE_VIEWPORT / SCISSOR with the
// pipeline's count of 4, set in pieces by first index; a reversed range among
// them): the top half of each quad at z = 0.25 without depth clamping, the
// bottom half at z = 1.5 with depth clamping, which clamps to the viewport's
// own range. The dynamic viewports stay set across the second pipeline's bind.
TEST_F(Viewports, DepthRangePerViewportAndClamp) {
  const float ranges[4][2] = {{0.0f, 0.5f}, {0.25f, 0.75f}, {0.75f, 0.25f}, {0.5f, 0.5f}};
  VkViewport vps[4];
  VkRect2D scs[4];
  for (uint32_t i = 0; i < 4; ++i) {
    vps[i] = {float(32 * (i % 2)), float(32 * (i / 2)), 32.0f, 32.0f, ranges[i][0], ranges[i][1]};
    scs[i] = {{int32_t(32 * (i % 2)), int32_t(32 * (i / 2))}, {32, 32}};
  }
  PipelineDesc d;
  d.viewport_count = d.scissor_count = 4;
  d.dynamic = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipeline plain = make_pipeline(d);
  d.depth_clamp = true;
  VkPipeline clamped = make_pipeline(d);
  const float top[4] = {-1.0f, -1.0f, 1.0f, 0.0f}, bottom[4] = {-1.0f, 0.0f, 1.0f, 1.0f};
  Expected want;
  for (uint32_t q = 0; q < 4; ++q) want.quad(vps[q], scs[q], top, 0.25f, q, q);
  for (uint32_t q = 0; q < 4; ++q) want.quad(vps[q], scs[q], bottom, 1.5f, q, q, true);
  render_and_check(
      [&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, plain);
        vkCmdSetViewport(cb, 2, 2, vps + 2);
        vkCmdSetViewport(cb, 0, 2, vps);
        vkCmdSetScissor(cb, 1, 3, scs + 1);
        vkCmdSetScissor(cb, 0, 1, scs);
        push(cb, top, 0.25f, 0);
        vkCmdDraw(cb, 4 * 6, 1, 0, 0);
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, clamped);
        push(cb, bottom, 1.5f, 0);
        vkCmdDraw(cb, 4 * 6, 1, 0, 0);
      },
      want);
}

// The tessellation evaluation stage, the last pre-rasterization stage, writes
// gl_ViewportIndex = 3 - patch / 2 (quad q in viewport 3 - q); the vertex
// stage's own gl_ViewportIndex (q) must not be what decides.
TEST_F(Viewports, TessellationEvaluationViewportIndex) {
  VkViewport vps[4];
  VkRect2D scs[4];
  for (uint32_t i = 0; i < 4; ++i) {
    vps[i] = {float(32 * (i % 2)), float(32 * (i / 2)), 32.0f, 32.0f, 0.0f, 1.0f};
    scs[i] = {{int32_t(32 * (i % 2) + 2 * i), int32_t(32 * (i / 2))}, {24, 30}};
  }
  PipelineDesc d;
  d.stages = Stages::kTessellation;
  d.viewport_count = d.scissor_count = 4;
  d.viewports = vps;
  d.scissors = scs;
  VkPipeline p = make_pipeline(d);
  const float rect[4] = {-1.0f, -0.5f, 0.5f, 1.0f};
  Expected want;
  for (uint32_t q = 0; q < 4; ++q) want.quad(vps[3 - q], scs[3 - q], rect, 0.5f, 3 - q, 3 - q);
  render_and_check(
      [&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        push(cb, rect, 0.5f, 0);
        vkCmdDraw(cb, 4 * 6, 1, 0, 0);
      },
      want);
}

// gl_ViewportIndex at or past the viewport count (the spec leaves the result
// undefined): Mosaic uses viewport 0 and its scissor, and the fragment stage
// reads 0; nothing is drawn outside, nothing crashes (ASan).
TEST_F(Viewports, ViewportIndexOutOfRange) {
  VkViewport vps[2] = {cell(5), cell(10)};
  VkRect2D scs[2] = {{{18, 20}, {10, 30}}, {{0, 0}, {kSize, kSize}}};
  PipelineDesc d;
  d.viewport_count = d.scissor_count = 2;
  d.viewports = vps;
  d.scissors = scs;
  VkPipeline p = make_pipeline(d);
  const float rect[4] = {-1.0f, -1.0f, 1.0f, 1.0f};
  Expected want;
  want.quad(vps[1], scs[1], rect, 0.5f, 1, 1);
  want.quad(vps[0], scs[0], rect, 0.5f, 0, 2);
  want.quad(vps[0], scs[0], rect, 0.5f, 0, 20);
  render_and_check(
      [&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        push(cb, rect, 0.5f, 1);
        vkCmdDraw(cb, 2 * 6, 1, 0, 0);  // indices 1 and 2
        push(cb, rect, 0.5f, 20);
        vkCmdDraw(cb, 6, 1, 0, 0);
      },
      want);
}

// More viewports than maxViewports fail pipeline creation with an error;
// vkCmdSetViewport / vkCmdSetScissor past the last viewport drop what lies
// beyond it, and the draw that follows still uses the valid ones.
TEST_F(ViewportsInvalid, BeyondMaxViewports) {
  VkViewport vps[17];
  VkRect2D scs[17];
  for (uint32_t i = 0; i < 17; ++i) {
    vps[i] = cell(i % 16);
    scs[i] = {{0, 0}, {kSize, kSize}};
  }
  PipelineDesc d;
  d.viewport_count = d.scissor_count = 17;
  d.viewports = vps;
  d.scissors = scs;
  VkPipeline bad = VK_NULL_HANDLE;
  EXPECT_NE(VK_SUCCESS, create_pipeline(d, &bad));
  EXPECT_EQ(bad, VK_NULL_HANDLE);
  d.viewport_count = d.scissor_count = 2;
  d.viewports = nullptr;
  d.scissors = nullptr;
  d.dynamic = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipeline p = make_pipeline(d);
  const float rect[4] = {-1.0f, -1.0f, 1.0f, 1.0f};
  Expected want;
  want.quad(vps[3], scs[0], rect, 0.5f, 0, 0);
  want.quad(vps[6], scs[0], rect, 0.5f, 1, 1);
  render_and_check(
      [&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p);
        vkCmdSetViewport(cb, 14, 5, vps);  // 14, 15 set; the rest dropped
        vkCmdSetViewport(cb, 40, 2, vps);  // all dropped
        vkCmdSetScissor(cb, 15, 3, scs);
        vkCmdSetViewport(cb, 0, 1, &vps[3]);
        vkCmdSetViewport(cb, 1, 1, &vps[6]);
        vkCmdSetScissor(cb, 0, 2, scs);
        push(cb, rect, 0.5f, 0);
        vkCmdDraw(cb, 2 * 6, 1, 0, 0);
      },
      want);
}
