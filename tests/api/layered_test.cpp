// Layered rendering without multiview: a framebuffer with layers > 1 (or
// VkRenderingInfo::layerCount > 1) over 2D-array and cube views; the vertex
// stage (shaderOutputLayer) or a geometry stage writes gl_Layer and each
// primitive lands in that layer only. The shaders (shaders/layered.*) draw
// rectangle r (4 pixels right per r) into layer r (vertex stage) or
// layers - 1 - r (geometry stage), coloured by the fragment's gl_Layer,
// gl_PrimitiveID / 2 and r; the test computes every pixel of every layer:
// load-op clears in every layer, vkCmdClearAttachments only in its
// VkClearRect's layers, image layers outside the view untouched.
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

constexpr Rgba kClear{0, 0, 255, 255};      // load op clear colour
constexpr Rgba kBefore{255, 0, 255, 255};   // what the image held before the pass
constexpr Rgba kRectClear{0, 255, 0, 255};  // vkCmdClearAttachments colour

uint8_t unorm8(double v) { return uint8_t(std::lround(v * 255.0)); }

// layered.frag's colour: gl_Layer, gl_PrimitiveID / 2 and the rectangle.
Rgba color(uint32_t layer, uint32_t prim_half, uint32_t rect) {
  return {unorm8(layer / 8.0), unorm8(prim_half / 8.0), unorm8(rect / 8.0), 255};
}
// Rectangle r of layered.vert: x in [2 + 4r, 10 + 4r), y in [3, 13).
bool covered(uint32_t r, uint32_t x, uint32_t y) { return x >= 2 + 4 * r && x < 10 + 4 * r && y >= 3 && y < 13; }

VkClearValue clear_value(const Rgba& c) {
  VkClearValue v{};
  for (int i = 0; i < 4; ++i) v.color.float32[i] = c[i] / 255.0f;
  return v;
}

class Layered : public VkTest {
 protected:
  VkPhysicalDeviceFeatures2 f2_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceVulkan13Features f13_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkShaderModule vs_ = VK_NULL_HANDLE, gs_ = VK_NULL_HANDLE, fs_ = VK_NULL_HANDLE;
  VkShaderModule tcs_ = VK_NULL_HANDLE, tes_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  std::vector<VkPipeline> pipelines_;
  std::vector<VkImageView> views_;

  Layered() {
    f2_.features.geometryShader = VK_TRUE;
    f2_.features.tessellationShader = VK_TRUE;
    f2_.pNext = &f12_;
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
    ASSERT_TRUE(f.shaderOutputLayer);
    auto module = [&](const char* name, VkShaderModule* out) {
      std::vector<uint32_t> code = load_spirv(name);
      ASSERT_FALSE(code.empty()) << name;
      VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
      VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, out));
    };
    module("layered.vert", &vs_);
    module("layered.geom", &gs_);
    module("layered.frag", &fs_);
    module("layered.tesc", &tcs_);
    module("layered.tese", &tes_);
    // One int at offset 0: the vertex stage's layer offset, the geometry stage's layer count.
    VkPushConstantRange pcr{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT, 0, 4};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 0, nullptr, 1, &pcr};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout_));
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : pipelines_) vkDestroyPipeline(device_, p, nullptr);
      for (VkImageView v : views_) vkDestroyImageView(device_, v, nullptr);
      vkDestroyPipelineLayout(device_, layout_, nullptr);
      for (VkShaderModule m : {vs_, gs_, fs_, tcs_, tes_}) vkDestroyShaderModule(device_, m, nullptr);
    }
    VkTest::TearDown();
  }

  VkImageView view(const TestImage& img, VkImageViewType type, uint32_t base, uint32_t count) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img.image;
    vci.viewType = type;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, base, count};
    VkImageView v = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, &v));
    views_.push_back(v);
    return v;
  }

  // Vertex and fragment stages, with the geometry stage when `geometry`, the
  // tessellation stages (triangle patches) when `tessellation`.
  VkPipeline make_pipeline(VkRenderPass pass, bool geometry, bool tessellation = false) {
    VkPipelineShaderStageCreateInfo stages[4] = {
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs_, "main"},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs_, "main"},
        {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_GEOMETRY_BIT, gs_, "main"},
        {}};
    if (tessellation) {
      stages[2] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                   VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, tcs_, "main"};
      stages[3] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                   VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, tes_, "main"};
    }
    VkPipelineTessellationStateCreateInfo ts{VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO};
    ts.patchControlPoints = 3;
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = tessellation ? VK_PRIMITIVE_TOPOLOGY_PATCH_LIST : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkViewport viewport{0, 0, float(kSize), float(kSize), 0, 1};
    VkRect2D scissor{{0, 0}, {kSize, kSize}};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1,
                                         &viewport, 1, &scissor};
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.lineWidth = 1.0f;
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
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, pass ? nullptr : &ri};
    gp.stageCount = tessellation ? 4 : geometry ? 3 : 2;
    gp.pStages = stages;
    gp.pTessellationState = tessellation ? &ts : nullptr;
    gp.pVertexInputState = &vi;
    gp.pInputAssemblyState = &ia;
    gp.pViewportState = &vp;
    gp.pRasterizationState = &rs;
    gp.pMultisampleState = &ms;
    gp.pColorBlendState = &cb;
    gp.layout = layout_;
    gp.renderPass = pass;
    VkPipeline p = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, &p));
    pipelines_.push_back(p);
    return p;
  }

  // One colour attachment (load op CLEAR, from TRANSFER_DST to TRANSFER_SRC), one subpass.
  VkRenderPass make_pass() {
    const VkPipelineStageFlags out = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    const VkAccessFlags write = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkAttachmentDescription att{0, kFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                                VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, 1, &ref, nullptr, nullptr, 0, nullptr};
    VkSubpassDependency deps[2] = {
        {VK_SUBPASS_EXTERNAL, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, out, VK_ACCESS_TRANSFER_WRITE_BIT, write, 0},
        {0, VK_SUBPASS_EXTERNAL, out, VK_PIPELINE_STAGE_TRANSFER_BIT, write, VK_ACCESS_TRANSFER_READ_BIT, 0}};
    VkRenderPassCreateInfo ci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, nullptr, 0, 1, &att, 1, &sub, 2, deps};
    VkRenderPass pass = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateRenderPass(device_, &ci, nullptr, &pass));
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
  TestImage filled_image(VkCommandBuffer cb, uint32_t layers, VkImageCreateFlags flags = 0) {
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.flags = flags;
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = kFormat;
    ici.extent = {kSize, kSize, 1};
    ici.mipLevels = 1;
    ici.arrayLayers = layers;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    TestImage img = make_image(ici);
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

  // A render pass instance over `view` with a framebuffer of `layers` layers,
  // drawing `layers` rectangles with the layer offset `offset`.
  void draw_pass(VkCommandBuffer cb, VkRenderPass pass, VkImageView view, uint32_t layers, int32_t offset,
                 VkFramebuffer* fb) {
    VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 1, &view, kSize, kSize,
                                layers};
    ASSERT_EQ(VK_SUCCESS, vkCreateFramebuffer(device_, &fci, nullptr, fb));
    VkClearValue cv = clear_value(kClear);
    VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, *fb, {{0, 0}, {kSize, kSize}},
                             1, &cv};
    vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, make_pipeline(pass, false));
    vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT, 0, 4, &offset);
    vkCmdDraw(cb, 6 * layers, 1, 0, 0);
  }
};

}  // namespace

// A 4-layer framebuffer over layers 1..4 of a 5-layer image: the vertex
// stage sends rectangle r to layer r (without a geometry stage gl_PrimitiveID
// is the primitive's index: 2r and 2r + 1); every layer is cleared by the load
// op; vkCmdClearAttachments with baseArrayLayer 1, layerCount 2 clears rows
// 10..11 of view layers 1 and 2 only; image layer 0 keeps its contents.
TEST_F(Layered, RenderPassVertexShaderLayerAndClearRects) {
  const uint32_t kLayers = 4;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers + 1);
  VkRenderPass pass = make_pass();
  VkFramebuffer fb = VK_NULL_HANDLE;
  draw_pass(cb, pass, view(img, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 1, kLayers), kLayers, 0, &fb);
  VkClearAttachment ca{VK_IMAGE_ASPECT_COLOR_BIT, 0, clear_value(kRectClear)};
  VkClearRect rect{{{0, 10}, {kSize, 2}}, 1, 2};
  vkCmdClearAttachments(cb, 1, &ca, 1, &rect);
  vkCmdEndRenderPass(cb);
  barrier(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
          VK_ACCESS_TRANSFER_READ_BIT, 0, 1);  // layer 0 is outside the pass's view
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers + 1, [](uint32_t il, uint32_t x, uint32_t y) {
    if (il == 0) return kBefore;
    const uint32_t l = il - 1;
    if ((l == 1 || l == 2) && (y == 10 || y == 11)) return kRectClear;
    return covered(l, x, y) ? color(l, l, l) : kClear;
  });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// Dynamic rendering with layerCount 4: the geometry stage sends rectangle r
// to layer 3 - r with gl_PrimitiveID = gl_PrimitiveIDIn + 2, which the
// fragment stage reads back.
TEST_F(Layered, DynamicRenderingGeometryShaderLayerAndPrimitiveId) {
  const uint32_t kLayers = 4;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers);
  barrier(cb, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
          VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT);
  VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  ca.imageView = view(img, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, kLayers);
  ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  ca.clearValue = clear_value(kClear);
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {kSize, kSize}};
  ri.layerCount = kLayers;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &ca;
  vkCmdBeginRendering(cb, &ri);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, make_pipeline(VK_NULL_HANDLE, true));
  int32_t layers = kLayers;
  vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT, 0, 4, &layers);
  vkCmdDraw(cb, 6 * kLayers, 1, 0, 0);
  vkCmdEndRendering(cb);
  barrier(cb, img, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
          VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [&](uint32_t l, uint32_t x, uint32_t y) {
    const uint32_t r = kLayers - 1 - l;
    return covered(r, x, y) ? color(l, r + 1, r) : kClear;
  });
}

// The tessellation evaluation stage writes gl_Layer (shaderOutputLayer):
// rectangle r's two triangle patches go to layer 3 - r, not the vertex
// stage's layer r; the fragment stage's gl_PrimitiveID is the patch index
// (2r, 2r + 1).
TEST_F(Layered, TessellationEvaluationLayerAndPrimitiveId) {
  const uint32_t kLayers = 4;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers);
  VkRenderPass pass = make_pass();
  VkFramebuffer fb = VK_NULL_HANDLE;
  VkImageView v = view(img, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, kLayers);
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 1, &v, kSize, kSize,
                              kLayers};
  ASSERT_EQ(VK_SUCCESS, vkCreateFramebuffer(device_, &fci, nullptr, &fb));
  VkClearValue cv = clear_value(kClear);
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, {{0, 0}, {kSize, kSize}},
                           1, &cv};
  vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, make_pipeline(pass, false, true));
  int32_t offset = 0;
  vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_GEOMETRY_BIT, 0, 4, &offset);
  vkCmdDraw(cb, 6 * kLayers, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [&](uint32_t l, uint32_t x, uint32_t y) {
    const uint32_t r = kLayers - 1 - l;
    return covered(r, x, y) ? color(l, r, r) : kClear;
  });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// A cube view as a 6-layer framebuffer: one rectangle per face.
TEST_F(Layered, CubeViewFaces) {
  const uint32_t kLayers = 6;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers, VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT);
  VkRenderPass pass = make_pass();
  VkFramebuffer fb = VK_NULL_HANDLE;
  draw_pass(cb, pass, view(img, VK_IMAGE_VIEW_TYPE_CUBE, 0, kLayers), kLayers, 0, &fb);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) {
    return covered(l, x, y) ? color(l, l, l) : kClear;
  });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// gl_Layer past the framebuffer's layers: the spec leaves the layers'
// contents undefined; the draw must still complete without writing outside
// the image (ASan), and a following pass renders normally.
TEST_F(Layered, LayerOutOfRange) {
  const uint32_t kLayers = 2;
  VkCommandBuffer cb = begin_commands();
  TestImage img = filled_image(cb, kLayers);
  VkRenderPass pass = make_pass();
  VkFramebuffer fb[2] = {};
  VkImageView v = view(img, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, kLayers);
  draw_pass(cb, pass, v, kLayers, 1000, &fb[0]);  // layers 1000, 1001
  vkCmdEndRenderPass(cb);
  barrier(cb, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
          VK_PIPELINE_STAGE_TRANSFER_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  draw_pass(cb, pass, v, kLayers, 0, &fb[1]);
  vkCmdEndRenderPass(cb);
  TestBuffer out = copy_layers(cb, img);
  submit_and_wait(cb);
  check_layers(out, kLayers, [](uint32_t l, uint32_t x, uint32_t y) {
    return covered(l, x, y) ? color(l, l, l) : kClear;
  });
  for (VkFramebuffer f : fb) vkDestroyFramebuffer(device_, f, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}

// A 2D-array view of the 4 depth slices of a 3D image (2D_ARRAY_COMPATIBLE)
// as a 4-layer framebuffer: slice r gets rectangle r.
TEST_F(Layered, SlicesOf3DImage) {
  const uint32_t kSlices = 4;
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.flags = VK_IMAGE_CREATE_2D_ARRAY_COMPATIBLE_BIT;
  ici.imageType = VK_IMAGE_TYPE_3D;
  ici.format = kFormat;
  ici.extent = {kSize, kSize, kSlices};
  ici.mipLevels = 1;
  ici.arrayLayers = 1;
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  TestImage img = make_image(ici);
  VkCommandBuffer cb = begin_commands();
  barrier(cb, img, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
          0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
  VkRenderPass pass = make_pass();
  VkFramebuffer fb = VK_NULL_HANDLE;
  draw_pass(cb, pass, view(img, VK_IMAGE_VIEW_TYPE_2D_ARRAY, 0, kSlices), kSlices, 0, &fb);
  vkCmdEndRenderPass(cb);
  TestBuffer out = make_buffer(VkDeviceSize(kSlices) * kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, kSlices}};
  vkCmdCopyImageToBuffer(cb, img.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
  submit_and_wait(cb);
  check_layers(out, kSlices, [](uint32_t l, uint32_t x, uint32_t y) {
    return covered(l, x, y) ? color(l, l, l) : kClear;
  });
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
}
