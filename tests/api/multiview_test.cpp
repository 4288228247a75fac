// multiview (VK_KHR_multiview, Vulkan 1.1): a subpass or dynamic rendering
// with a view mask draws every draw once per view, into the attachment layer
// of that view's index, with gl_ViewIndex set in both stages. The shaders
// (shaders/multiview.*) move a rectangle 4 pixels per view and colour it by
// view; every layer is read back and compared with what the test computes:
// drawn layers hold the clear colour and their view's rectangle, layers
// outside the mask keep what they held before. With a geometry stage or
// tessellation stages (multiviewGeometryShader, multiviewTessellationShader)
// those stages move the rectangle by gl_ViewIndex instead of the vertex stage.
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

constexpr Rgba kClear{0, 0, 255, 255};     // load op clear colour {0, 0, 1, 1}
constexpr Rgba kBefore{255, 0, 255, 255};  // what the image held before the pass {1, 0, 1, 1}
constexpr Rgba kRectClear{0, 255, 0, 255}; // vkCmdClearAttachments colour {0, 1, 0, 1}

uint8_t unorm8(double v) { return uint8_t(std::lround(v * 255.0)); }

// multiview.frag's colour for view v.
Rgba view_color(uint32_t v) { return {unorm8(v / 8.0), unorm8(1.0 - v / 8.0), unorm8(0.25), 255}; }

// multiview.vert's rectangle for view v: x in [2 + 4v, 10 + 4v), y in [3, 13).
bool covered(uint32_t v, uint32_t x, uint32_t y) { return x >= 2 + 4 * v && x < 10 + 4 * v && y >= 3 && y < 13; }

VkClearValue clear_value(const Rgba& c) {
  VkClearValue v{};
  for (int i = 0; i < 4; ++i) v.color.float32[i] = c[i] / 255.0f;
  return v;
}

class Multiview : public VkTest {
 protected:
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan11Features f11_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkShaderModule vs_ = VK_NULL_HANDLE, fs_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines_;
  std::vector<VkImageView> views_;
  std::vector<VkShaderModule> modules_;

  Multiview() {
    f2_.features.geometryShader = VK_TRUE;
    f2_.features.tessellationShader = VK_TRUE;
    f2_.pNext = &f11_;
    f11_.multiview = VK_TRUE;
    f11_.multiviewGeometryShader = VK_TRUE;
    f11_.multiviewTessellationShader = VK_TRUE;
    f11_.pNext = &f13_;
    f13_.dynamicRendering = VK_TRUE;
    device_features_chain_ = &f2_;
  }

  VkShaderModule module(const char* name) {
    std::vector<uint32_t> code = load_spirv(name);
    EXPECT_FALSE(code.empty()) << name;
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
    VkShaderModule m = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateShaderModule(device_, &ci, nullptr, &m));
    modules_.push_back(m);
    return m;
  }

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    VkPhysicalDeviceVulkan11Features f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
    vkGetPhysicalDeviceFeatures2(physical_, &f2);
    ASSERT_TRUE(f.multiview);
    EXPECT_TRUE(f.multiviewGeometryShader);
    EXPECT_TRUE(f.multiviewTessellationShader);
    VkPhysicalDeviceVulkan11Properties p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p};
    vkGetPhysicalDeviceProperties2(physical_, &p2);
    EXPECT_GE(p.maxMultiviewViewCount, 6u);
    EXPECT_GE(p.maxMultiviewInstanceIndex, (1u << 27) - 1);
    auto module = [&](const char* name, VkShaderModule* out) {
      std::vector<uint32_t> code = load_spirv(name);
      ASSERT_FALSE(code.empty()) << name;
      VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
      VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, out));
    };
    module("multiview.vert", &vs_);
    module("multiview.frag", &fs_);
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      vkDestroyShaderModule(device_, vs_, nullptr);
      vkDestroyShaderModule(device_, fs_, nullptr);
      for (VkShaderModule m : modules_) vkDestroyShaderModule(device_, m, nullptr);
    }
    VkTest::TearDown();
  }

  // A 2D array view of `count` layers from `base`.
  VkImageView array_view(const TestImage& img, uint32_t base, uint32_t count) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, base, count};
    VkImageView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, &v));
    views_.push_back(v);
    return v;
  }

  // For subpass 0 of `pass`, or for dynamic rendering with `view_mask` when
  // `pass` is null; `middle`: a geometry or tessellation stages, `vs` replacing multiview.vert.
  VkPipeline make_pipeline(VkRenderPass pass, uint32_t view_mask,
                           const std::vector<VkPipelineShaderStageCreateInfo>& middle = {},
                           VkShaderModule vs = VK_NULL_HANDLE) {
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.viewMask = view_mask;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &kFormat;
    VkPipeline p = mosaic_test::make_vertexless_pipeline(device_, vs ? vs : vs_, fs_, layout_, kSize, pass, 0, &ri,
                                                         VK_SAMPLE_COUNT_1_BIT, nullptr, middle);
    pipelines_.push_back(p);
    return p;
  }

  // One colour attachment, one subpass with `view_mask`; through vkCreateRenderPass
  // (VkRenderPassMultiviewCreateInfo) or vkCreateRenderPass2. It starts in
  // `initial` (TRANSFER_DST: the image was filled before) and ends in TRANSFER_SRC.
  VkRenderPass make_pass(bool pass2, uint32_t view_mask, VkImageLayout initial) {
    VkRenderPass pass = VK_NULL_HANDLE;
    const VkImageLayout color = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, final = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    const VkPipelineStageFlags out = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    const VkAccessFlags write = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    if (!pass2) {
      VkAttachmentDescription att{0, kFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                                  VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                  VK_ATTACHMENT_STORE_OP_DONT_CARE, initial, final};
      VkAttachmentReference ref{0, color};
      VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, 1, &ref, nullptr, nullptr, 0, nullptr};
      VkSubpassDependency deps[2] = {
          {VK_SUBPASS_EXTERNAL, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, out, VK_ACCESS_TRANSFER_WRITE_BIT, write, 0},
          {0, VK_SUBPASS_EXTERNAL, out, VK_PIPELINE_STAGE_TRANSFER_BIT, write, VK_ACCESS_TRANSFER_READ_BIT, 0}};
      const uint32_t correlation = view_mask;
      VkRenderPassMultiviewCreateInfo mv{VK_STRUCTURE_TYPE_RENDER_PASS_MULTIVIEW_CREATE_INFO, nullptr, 1, &view_mask,
                                         0, nullptr, 1, &correlation};
      VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, &mv, 0, 1, &att, 1, &sub, 2, deps};
      EXPECT_EQ(VK_SUCCESS, vkCreateRenderPass(device_, &ci, nullptr, &pass));
      return pass;
    }
    VkAttachmentDescription2 att{VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, kFormat,
                                 VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE,
                                 VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE, initial, final};
    VkAttachmentReference2 ref{VK_STRUCTURE_TYPE_ATTACHMENT_REFERENCE_2, nullptr, 0, color, VK_IMAGE_ASPECT_COLOR_BIT};
    VkSubpassDescription2 sub{VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.viewMask = view_mask;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkSubpassDependency2 deps[2] = {
        {VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, VK_SUBPASS_EXTERNAL, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, out,
         VK_ACCESS_TRANSFER_WRITE_BIT, write, 0, 0},
        {VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, 0, VK_SUBPASS_EXTERNAL, out, VK_PIPELINE_STAGE_TRANSFER_BIT,
         write, VK_ACCESS_TRANSFER_READ_BIT, 0, 0}};
    VkRenderPassCreateInfo2 ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO_2};
    ci.attachmentCount = 1;
    ci.pAttachments = &att;
    ci.subpassCount = 1;
    ci.pSubpasses = &sub;
    ci.dependencyCount = 2;
    ci.pDependencies = deps;
    EXPECT_EQ(VK_SUCCESS, vkCreateRenderPass2(device_, &ci, nullptr, &pass));
    return pass;
  }

  void barrier(VkCommandBuffer cb, const TestImage& img, VkImageLayout from, VkImageLayout to,
               VkPipelineStageFlags src_stage, VkAccessFlags src, VkPipelineStageFlags dst_stage, VkAccessFlags dst,
               uint32_t base_layer = 0, uint32_t layers = VK_REMAINING_ARRAY_LAYERS) {
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.srcAccessMask = src;
    b.dstAccessMask = dst;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = img.image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, base_layer, layers};
    vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
  }

  // An array image whose every layer holds kBefore, left in TRANSFER_DST_OPTIMAL.
  TestImage filled_image(VkCommandBuffer cb, uint32_t layers) {
    TestImage img = make_image_2d(kFormat, kSize, kSize,
                                  VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                      VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                  1, layers);
    barrier(cb, img, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
            VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    VkClearColorValue c = clear_value(kBefore).color;
    VkImageSubresourceRange r{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
    vkCmdClearColorImage(cb, img.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &c, 1, &r);
    return img;
  }

  // Copies every layer of `img` (in TRANSFER_SRC_OPTIMAL by then) into a buffer.
  TestBuffer copy_layers(VkCommandBuffer cb, const TestImage& img) {
    uint32_t layers = img.info.arrayLayers;
    TestBuffer out = make_buffer(VkDeviceSize(layers) * kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers}, {0, 0, 0}, {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
    return out;
  }

  // Every pixel of every layer against `want(layer, x, y)`.
  template <class F>
  void check_layers(const TestBuffer& out, uint32_t layers, F want) {
    for (uint32_t l = 0; l < layers; ++l)
      for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
          Rgba w = want(l, x, y);
          const uint8_t* px = out.data + ((size_t(l) * kSize + y) * kSize + x) * 4;
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(px[c], w[c]) << "layer " << l << " pixel " << x << "," << y << " channel " << c;
        }
  }

  // Dynamic rendering with `mask` into a `layers`-layer image that held
  // kBefore (cleared per view), one draw of the rectangle with `pipeline`;
  // returns every layer's contents.
  TestBuffer render_dynamic(uint32_t layers, uint32_t mask, VkPipeline pipeline) {
    VkCommandBuffer cb = begin_commands();
    TestImage img = filled_image(cb, layers);
    barrier(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
            VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = array_view(img, 0, layers);
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    ca.clearValue = clear_value(kClear);
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {kSize, kSize}};
    ri.layerCount = 1;
    ri.viewMask = mask;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    vkCmdBeginRendering(cb, &ri);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    vkCmdDraw(cb, 6, 1, 0, 0);
    vkCmdEndRendering(cb);
    barrier(cb, img, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
            VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    TestBuffer out = copy_layers(cb, img);
    submit_and_wait(cb);
    return out;
  }

  // Begins a pass over `view` (framebuffer of one layer, as multiview requires)
  // and binds the pipeline.
  void begin_pass(VkCommandBuffer cb, VkRenderPass pass, VkImageView view, VkFramebuffer* fb) {
    VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 1, &view, kSize, kSize, 1};
    ASSERT_EQ(VK_SUCCESS, vkCreateFramebuffer(device_, &fci, nullptr, fb));
    VkClearValue cv = clear_value(kClear);
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, *fb, {{0, 0}, {kSize, kSize}},
                             1, &cv};
    vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, make_pipeline(pass, 0));
  }
};

// What a drawn layer of view v holds: the clear colour and the view's rectangle.
Rgba drawn(uint32_t v, uint32_t x, uint32_t y) { return covered(v, x, y) ? view_color(v) : kClear; }

}  // namespace

// vkCreateRenderPass with VkRenderPassMultiviewCreateInfo: 4 views into 4
// layers; a vkCmdClearAttachments after the draw clears its rectangle in every view.
TEST_F(Multiview, RenderPassFourViewsAndClearAttachments) {
  const uint32_t kLayers = 4;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers);
  VkRenderPass pass = make_pass(false, 0b1111, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  VkFramebuffer fb = VK_NULL_HANDLE;
  begin_pass(cb, pass, array_view(img, 0, kLayers), &fb);
  vkCmdDraw(cb, 6, 1, 0, 0);
  VkClearAttachment ca{VK_IMAGE_ASPECT_COLOR_BIT, 0, clear_value(kRectClear)};
  VkClearRect rect{{{0, 10}, {kSize, 2}}, 0, 1};  // rows 10 and 11
  vkCmdClearAttachments(cb, 1, &ca, 1, &rect);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) {
    return y == 10 || y == 11 ? kRectClear : drawn(l, x, y);
  });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// vkCreateRenderPass2 with view mask 0b101 over a view of layers 1..3 of a
// 4-layer image: views 0 and 2 draw into image layers 1 and 3; layers 0 and 2
// (outside the view, and the view's layer 1 outside the mask) keep their contents.
TEST_F(Multiview, RenderPass2MaskWithGapAndViewBaseLayer) {
  const uint32_t kLayers = 4;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers);
  VkRenderPass pass = make_pass(true, 0b101, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  VkFramebuffer fb = VK_NULL_HANDLE;
  begin_pass(cb, pass, array_view(img, 1, 3), &fb);
  vkCmdDraw(cb, 6, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  barrier(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
          VK_ACCESS_TRANSFER_READ_BIT, 0, 1);  // layer 0 is outside the pass's view
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) {
    return l == 1 ? drawn(0, x, y) : l == 3 ? drawn(2, x, y) : kBefore;
  });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// Dynamic rendering with VkRenderingInfo::viewMask 0b110: layers 1 and 2 are
// cleared and drawn, layer 0 keeps its contents.
TEST_F(Multiview, DynamicRenderingViewMask) {
  const uint32_t kLayers = 3, kMask = 0b110;
  TestBuffer out = render_dynamic(kLayers, kMask, make_pipeline(VK_NULL_HANDLE, kMask));
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) { return l == 0 ? kBefore : drawn(l, x, y); });
}

// multiviewGeometryShader: the geometry stage moves the rectangle by gl_ViewIndex.
TEST_F(Multiview, GeometryStagePerView) {
  const uint32_t kLayers = 4, kMask = 0b1101;
  std::vector<VkPipelineShaderStageCreateInfo> gs = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                                                      VK_SHADER_STAGE_GEOMETRY_BIT, module("multiview.geom"), "main"}};
  TestBuffer out = render_dynamic(kLayers, kMask, make_pipeline(VK_NULL_HANDLE, kMask, gs, module("multiview_base.vert")));
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) { return l == 1 ? kBefore : drawn(l, x, y); });
}

// multiviewTessellationShader: both tessellation stages read gl_ViewIndex
// (the control stage's levels and patch constant, the evaluation stage's move).
TEST_F(Multiview, TessellationStagesPerView) {
  const uint32_t kLayers = 3, kMask = 0b111;
  std::vector<VkPipelineShaderStageCreateInfo> ts = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT,
       module("multiview.tesc"), "main"},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT,
       module("multiview.tese"), "main"}};
  TestBuffer out = render_dynamic(kLayers, kMask, make_pipeline(VK_NULL_HANDLE, kMask, ts, module("multiview_base.vert")));
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) { return drawn(l, x, y); });
}

// An occlusion query inside a 2-view subpass uses 2 consecutive queries
// (how the counts are split among them is the implementation's): both
// become available and together count every view's samples (80 pixels each).
TEST_F(Multiview, OcclusionQueryUsesOneQueryPerView) {
  const uint32_t kLayers = 2;
  VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO, nullptr, 0, VK_QUERY_TYPE_OCCLUSION, 2};
  VkQueryPool qp;
  VK_CHECK(vkCreateQueryPool(device_, &qci, nullptr, &qp));
  VkCommandBuffer cb = begin_commands();
  vkCmdResetQueryPool(cb, qp, 0, 2);
  TestImage img = filled_image(cb, kLayers);
  VkRenderPass pass = make_pass(false, 0b11, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  VkFramebuffer fb = VK_NULL_HANDLE;
  begin_pass(cb, pass, array_view(img, 0, kLayers), &fb);
  vkCmdBeginQuery(cb, qp, 0, 0);
  vkCmdDraw(cb, 6, 1, 0, 0);
  vkCmdEndQuery(cb, qp, 0);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  uint64_t r[2][2] = {};
  ASSERT_EQ(VK_SUCCESS, vkGetQueryPoolResults(device_, qp, 0, 2, sizeof(r), r, sizeof(r[0]),
                                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WITH_AVAILABILITY_BIT));
  EXPECT_EQ(r[0][1], 1u);
  EXPECT_EQ(r[1][1], 1u);
  EXPECT_EQ(r[0][0] + r[1][0], 2u * 8 * 10);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) { return drawn(l, x, y); });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
  vkDestroyQueryPool(device_, qp, nullptr);
}

// A 4-sample multiview subpass with a resolve attachment: both views are
// resolved, each into its own layer (the rectangle's edges lie on pixel
// boundaries, so every pixel is fully covered or not at all).
TEST_F(Multiview, ResolveEveryView) {
  const uint32_t kLayers = 2, kMask = 0b11;
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = kFormat;
  ici.extent = {kSize, kSize, 1};
  ici.mipLevels = 1;
  ici.arrayLayers = kLayers;
  ici.samples = VK_SAMPLE_COUNT_4_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  TestImage ms = make_image(ici);
  TestImage single = make_image_2d(kFormat, kSize, kSize,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, 1, kLayers);
  VkImageView views[2] = {array_view(ms, 0, kLayers), array_view(single, 0, kLayers)};
  VkAttachmentDescription2 atts[2] = {
      {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, kFormat, VK_SAMPLE_COUNT_4_BIT,
       VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
       VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL},
      {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, kFormat, VK_SAMPLE_COUNT_1_BIT,
       VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
       VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL}};
  VkAttachmentReference2 refs[2] = {
      {VK_STRUCTURE_TYPE_ATTACHMENT_REFERENCE_2, nullptr, 0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
       VK_IMAGE_ASPECT_COLOR_BIT},
      {VK_STRUCTURE_TYPE_ATTACHMENT_REFERENCE_2, nullptr, 1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
       VK_IMAGE_ASPECT_COLOR_BIT}};
  VkSubpassDescription2 sub{VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.viewMask = kMask;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &refs[0];
  sub.pResolveAttachments = &refs[1];
  VkSubpassDependency2 dep{VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, 0, VK_SUBPASS_EXTERNAL,
                           VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0, 0};
  VkRenderPassCreateInfo2 rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO_2};
  rpci.attachmentCount = 2;
  rpci.pAttachments = atts;
  rpci.subpassCount = 1;
  rpci.pSubpasses = &sub;
  rpci.dependencyCount = 1;
  rpci.pDependencies = &dep;
  VkRenderPass pass;
  VK_CHECK(vkCreateRenderPass2(device_, &rpci, nullptr, &pass));
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 2, views, kSize, kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fci, nullptr, &fb));
  VkPipeline pipe =
      mosaic_test::make_vertexless_pipeline(device_, vs_, fs_, layout_, kSize, pass, 0, nullptr, VK_SAMPLE_COUNT_4_BIT);
  pipelines_.push_back(pipe);
  VkCommandBuffer cb = begin_commands();
  VkClearValue cv[2] = {clear_value(kClear), {}};
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, {{0, 0}, {kSize, kSize}}, 2, cv};
  vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
  vkCmdDraw(cb, 6, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, single);
  submit_and_wait(cb);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) { return drawn(l, x, y); });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// Invalid usage the validation layer would report (so it is off): a view mask
// with more views than the attachment has layers (and a bit past
// maxMultiviewViewCount) draws the views that exist and nothing else, without
// writing past the image.
class MultiviewInvalid : public Multiview {
 protected:
  MultiviewInvalid() { use_validation_ = false; }
};

TEST_F(MultiviewInvalid, MoreViewsThanLayers) {
  const uint32_t kLayers = 2;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers);
  VkRenderPass pass = make_pass(true, 0x80000007u, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  VkFramebuffer fb = VK_NULL_HANDLE;
  begin_pass(cb, pass, array_view(img, 0, kLayers), &fb);
  vkCmdDraw(cb, 6, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) { return drawn(l, x, y); });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}
