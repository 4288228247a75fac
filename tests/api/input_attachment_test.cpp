// Input attachments: a render pass of two subpasses, the first writes a colour
// from the pixel position (and view) into attachment A, the second reads A at
// its own pixel (subpassLoad) and writes it rearranged into attachment B. Both
// are read back and compared with the colours the test computes. Under
// multiview both subpasses draw 2 views and the read is from the view's layer.
// Also a 4-sample input attachment read per sample (subpassInputMS), and the
// depth and stencil aspects of a depth/stencil attachment read as two input
// attachments (VkAttachmentReference2::aspectMask).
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

uint8_t unorm8(double v) { return uint8_t(std::lround(v * 255.0)); }

// input_write.frag at pixel (x, y) of view v: (FragCoord.xy / 32, 0.25 + 0.5 v, 1).
Rgba written(uint32_t x, uint32_t y, uint32_t v) {
  return {unorm8((x + 0.5) / 32.0), unorm8((y + 0.5) / 32.0), unorm8(0.25 + 0.5 * v), 255};
}

// input_read.frag of what it read: (g, r, 1 - b, 1), each from the 8-bit value.
Rgba rearranged(const Rgba& c) { return {c[1], c[0], unorm8(1.0 - c[2] / 255.0), 255}; }

class InputAttachment : public VkTest {
 protected:
  VkPhysicalDeviceVulkan11Features f11_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES};
  InputAttachment() {
    f11_.multiview = VK_TRUE;  // input_write.frag reads gl_ViewIndex
    device_features_chain_ = &f11_;
  }
  VkShaderModule vs_ = VK_NULL_HANDLE, write_fs_ = VK_NULL_HANDLE, read_fs_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout dsl_ = VK_NULL_HANDLE;
  VkPipelineLayout empty_layout_ = VK_NULL_HANDLE, read_layout_ = VK_NULL_HANDLE;

  void SetUp() override {
    VkTest::SetUp();
    if (HasFatalFailure()) return;
    auto module = [&](const char* name, VkShaderModule* out) {
      std::vector<uint32_t> code = load_spirv(name);
      ASSERT_FALSE(code.empty()) << name;
      VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
      VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, out));
    };
    module("fullscreen.vert", &vs_);
    module("input_write.frag", &write_fs_);
    module("input_read.frag", &read_fs_);
    VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl_));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &empty_layout_));
    plci.setLayoutCount = 1;
    plci.pSetLayouts = &dsl_;
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &read_layout_));
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      vkDestroyPipelineLayout(device_, read_layout_, nullptr);
      vkDestroyPipelineLayout(device_, empty_layout_, nullptr);
      vkDestroyDescriptorSetLayout(device_, dsl_, nullptr);
      for (VkShaderModule m : {vs_, write_fs_, read_fs_}) vkDestroyShaderModule(device_, m, nullptr);
    }
    VkTest::TearDown();
  }

  // Without multiview: 2D images; with it: 2-layer arrays and view mask 0b11 in both subpasses.
  void run(bool multiview);
};

}  // namespace

void InputAttachment::run(bool multiview) {
  const uint32_t layers = multiview ? 2 : 1;
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  TestImage img[2] = {make_image_2d(kFormat, kSize, kSize, usage | VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT, 1, layers),
                      make_image_2d(kFormat, kSize, kSize, usage, 1, layers)};
  VkImageView view[2];
  for (int i = 0; i < 2; ++i) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img[i].image;
    vci.viewType = multiview ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, layers};
    VK_CHECK(vkCreateImageView(device_, &vci, nullptr, &view[i]));
  }
  VkAttachmentDescription att{0, kFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                              VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                              VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
                              VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
  VkAttachmentDescription atts[2] = {att, att};
  VkAttachmentReference a_out{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkAttachmentReference a_in{0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkAttachmentReference b_out{1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subs[2] = {
      {0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, 1, &a_out, nullptr, nullptr, 0, nullptr},
      {0, VK_PIPELINE_BIND_POINT_GRAPHICS, 1, &a_in, 1, &b_out, nullptr, nullptr, 0, nullptr}};
  const VkPipelineStageFlags out = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubpassDependency deps[2] = {
      {0, 1, out, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
       VK_ACCESS_INPUT_ATTACHMENT_READ_BIT, VK_DEPENDENCY_BY_REGION_BIT},
      {1, VK_SUBPASS_EXTERNAL, out, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
       VK_ACCESS_TRANSFER_READ_BIT, 0}};
  const uint32_t masks[2] = {0b11, 0b11};
  VkRenderPassMultiviewCreateInfo mv{VK_STRUCTURE_TYPE_RENDER_PASS_MULTIVIEW_CREATE_INFO, nullptr, 2, masks};
  VkRenderPassCreateInfo rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, multiview ? &mv : nullptr, 0, 2, atts, 2,
                              subs, 2, deps};
  VkRenderPass pass;
  VK_CHECK(vkCreateRenderPass(device_, &rpci, nullptr, &pass));
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 2, view, kSize, kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fci, nullptr, &fb));
  VkPipeline write = mosaic_test::make_vertexless_pipeline(device_, vs_, write_fs_, empty_layout_, kSize, pass, 0);
  VkPipeline read = mosaic_test::make_vertexless_pipeline(device_, vs_, read_fs_, read_layout_, kSize, pass, 1);

  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, 1};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
  VkDescriptorPool dp;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dp));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dp, 1, &dsl_};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  VkDescriptorImageInfo dii{VK_NULL_HANDLE, view[0], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1,
                         VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, &dii};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);

  const VkDeviceSize image_bytes = VkDeviceSize(layers) * kSize * kSize * 4;
  TestBuffer result = make_buffer(2 * image_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandBuffer cb = begin_commands();
  VkClearValue clears[2] = {};  // black: a read of the wrong texel or none shows
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, {{0, 0}, {kSize, kSize}}, 2,
                           clears};
  vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, write);
  vkCmdDraw(cb, 3, 1, 0, 0);
  vkCmdNextSubpass(cb, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, read);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, read_layout_, 0, 1, &set, 0, nullptr);
  vkCmdDraw(cb, 3, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  for (uint32_t i = 0; i < 2; ++i) {
    VkBufferImageCopy region{i * image_bytes, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, layers}, {0, 0, 0},
                             {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, img[i].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, result.buffer, 1, &region);
  }
  submit_and_wait(cb);

  for (uint32_t i = 0; i < 2; ++i)
    for (uint32_t l = 0; l < layers; ++l)
      for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
          Rgba want = i == 0 ? written(x, y, l) : rearranged(written(x, y, l));
          const uint8_t* px = result.data + i * image_bytes + ((size_t(l) * kSize + y) * kSize + x) * 4;
          for (int c = 0; c < 4; ++c)
            ASSERT_EQ(px[c], want[c]) << "attachment " << i << " layer " << l << " pixel " << x << "," << y
                                      << " channel " << c;
        }
  vkDestroyDescriptorPool(device_, dp, nullptr);
  vkDestroyPipeline(device_, write, nullptr);
  vkDestroyPipeline(device_, read, nullptr);
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
  for (VkImageView v : view) vkDestroyImageView(device_, v, nullptr);
}

TEST_F(InputAttachment, SecondSubpassReadsWhatTheFirstWrote) { run(false); }
TEST_F(InputAttachment, MultiviewReadsTheViewsLayer) { run(true); }

namespace {

// Colour attachment formats and usages of the tests below.
VkImageCreateInfo image_info(VkFormat f, VkSampleCountFlagBits samples, VkImageUsageFlags usage) {
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = f;
  ici.extent = {kSize, kSize, 1};
  ici.mipLevels = 1;
  ici.arrayLayers = 1;
  ici.samples = samples;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = usage;
  return ici;
}

VkAttachmentReference2 ref2(uint32_t a, VkImageLayout layout, VkImageAspectFlags aspect) {
  return {VK_STRUCTURE_TYPE_ATTACHMENT_REFERENCE_2, nullptr, a, layout, aspect};
}

}  // namespace

// Subpass 0 writes input_write.frag's colour into samples 1 and 2 of a
// 4-sample attachment (sample mask 0b0110; samples 0 and 3 keep the clear
// colour); subpass 1 reads each sample with subpassLoad(u, s).
TEST_F(InputAttachment, MultisampledInputAttachment) {
  TestImage a = make_image(image_info(kFormat, VK_SAMPLE_COUNT_4_BIT,
                                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT));
  TestImage b = make_image(image_info(kFormat, VK_SAMPLE_COUNT_1_BIT,
                                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT));
  VkImageView view[2];
  for (int i = 0; i < 2; ++i) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = i == 0 ? a.image : b.image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &vci, nullptr, &view[i]));
  }
  VkAttachmentDescription2 atts[2] = {
      {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, kFormat, VK_SAMPLE_COUNT_4_BIT,
       VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
       VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL},
      {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, kFormat, VK_SAMPLE_COUNT_1_BIT,
       VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
       VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL}};
  VkAttachmentReference2 a_out = ref2(0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_ASPECT_COLOR_BIT);
  VkAttachmentReference2 a_in = ref2(0, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_ASPECT_COLOR_BIT);
  VkAttachmentReference2 b_out = ref2(1, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_ASPECT_COLOR_BIT);
  VkSubpassDescription2 subs[2] = {{VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2}, {VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2}};
  subs[0].pipelineBindPoint = subs[1].pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subs[0].colorAttachmentCount = 1;
  subs[0].pColorAttachments = &a_out;
  subs[1].inputAttachmentCount = 1;
  subs[1].pInputAttachments = &a_in;
  subs[1].colorAttachmentCount = 1;
  subs[1].pColorAttachments = &b_out;
  const VkPipelineStageFlags out = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubpassDependency2 deps[2] = {
      {VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, 0, 1, out, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT,
       VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_INPUT_ATTACHMENT_READ_BIT, VK_DEPENDENCY_BY_REGION_BIT, 0},
      {VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, 1, VK_SUBPASS_EXTERNAL, out, VK_PIPELINE_STAGE_TRANSFER_BIT,
       VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0, 0}};
  VkRenderPassCreateInfo2 rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO_2};
  rpci.attachmentCount = 2;
  rpci.pAttachments = atts;
  rpci.subpassCount = 2;
  rpci.pSubpasses = subs;
  rpci.dependencyCount = 2;
  rpci.pDependencies = deps;
  VkRenderPass pass;
  VK_CHECK(vkCreateRenderPass2(device_, &rpci, nullptr, &pass));
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 2, view, kSize, kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fci, nullptr, &fb));
  const VkSampleMask mask = 0b0110;
  VkPipeline write = mosaic_test::make_vertexless_pipeline(device_, vs_, write_fs_, empty_layout_, kSize, pass, 0,
                                                           nullptr, VK_SAMPLE_COUNT_4_BIT, &mask);
  VkShaderModule ms_fs;
  std::vector<uint32_t> code = load_spirv("input_read_ms.frag");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &ms_fs));
  VkPipeline read = mosaic_test::make_vertexless_pipeline(device_, vs_, ms_fs, read_layout_, kSize, pass, 1);

  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, 1};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
  VkDescriptorPool dp;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dp));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dp, 1, &dsl_};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  VkDescriptorImageInfo dii{VK_NULL_HANDLE, view[0], VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1,
                         VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, &dii};
  vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);

  TestBuffer result = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandBuffer cb = begin_commands();
  const Rgba clear{51, 102, 153, 204};
  VkClearValue clears[2] = {};
  for (int c = 0; c < 4; ++c) clears[0].color.float32[c] = clear[c] / 255.0f;
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, {{0, 0}, {kSize, kSize}}, 2,
                           clears};
  vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, write);
  vkCmdDraw(cb, 3, 1, 0, 0);
  vkCmdNextSubpass(cb, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, read);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, read_layout_, 0, 1, &set, 0, nullptr);
  vkCmdDraw(cb, 3, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
  vkCmdCopyImageToBuffer(cb, b.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, result.buffer, 1, &region);
  submit_and_wait(cb);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const Rgba in = written(x, y, 0);
      const Rgba want{clear[0], in[1], in[0], clear[2]};  // samples 0 (r), 1 (g), 2 (r), 3 (b)
      const uint8_t* px = result.data + (size_t(y) * kSize + x) * 4;
      for (int c = 0; c < 4; ++c) ASSERT_EQ(px[c], want[c]) << "pixel " << x << "," << y << " channel " << c;
    }
  vkDestroyDescriptorPool(device_, dp, nullptr);
  vkDestroyPipeline(device_, write, nullptr);
  vkDestroyPipeline(device_, read, nullptr);
  vkDestroyShaderModule(device_, ms_fs, nullptr);
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
  for (VkImageView v : view) vkDestroyImageView(device_, v, nullptr);
}

// Subpass 0 gives a D32_SFLOAT_S8_UINT attachment depth 0.25 / stencil 7
// (load op) and depth 0.75 / stencil 200 in the left half
// (vkCmdClearAttachments); subpass 1 reads its depth aspect (subpassInput)
// and its stencil aspect (usubpassInput) as two input attachments.
TEST_F(InputAttachment, DepthAndStencilInputAttachments) {
  const VkFormat ds_format = VK_FORMAT_D32_SFLOAT_S8_UINT;
  TestImage ds = make_image(image_info(ds_format, VK_SAMPLE_COUNT_1_BIT,
                                       VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_INPUT_ATTACHMENT_BIT));
  TestImage b = make_image(image_info(kFormat, VK_SAMPLE_COUNT_1_BIT,
                                      VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT));
  auto make_view = [&](VkImage img, VkFormat f, VkImageAspectFlags aspect) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = f;
    vci.subresourceRange = {aspect, 0, 1, 0, 1};
    VkImageView v;
    EXPECT_EQ(VK_SUCCESS, vkCreateImageView(device_, &vci, nullptr, &v));
    return v;
  };
  VkImageView fb_views[2] = {make_view(b.image, kFormat, VK_IMAGE_ASPECT_COLOR_BIT),
                             make_view(ds.image, ds_format, VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT)};
  VkImageView depth_view = make_view(ds.image, ds_format, VK_IMAGE_ASPECT_DEPTH_BIT);
  VkImageView stencil_view = make_view(ds.image, ds_format, VK_IMAGE_ASPECT_STENCIL_BIT);
  const VkImageLayout ro = VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL;
  VkAttachmentDescription2 atts[2] = {
      {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, kFormat, VK_SAMPLE_COUNT_1_BIT,
       VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
       VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL},
      {VK_STRUCTURE_TYPE_ATTACHMENT_DESCRIPTION_2, nullptr, 0, ds_format, VK_SAMPLE_COUNT_1_BIT,
       VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_ATTACHMENT_LOAD_OP_CLEAR,
       VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED, ro}};
  VkAttachmentReference2 color = ref2(0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_ASPECT_COLOR_BIT);
  VkAttachmentReference2 depth = ref2(1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, 0);
  VkAttachmentReference2 inputs[2] = {ref2(1, ro, VK_IMAGE_ASPECT_DEPTH_BIT), ref2(1, ro, VK_IMAGE_ASPECT_STENCIL_BIT)};
  VkSubpassDescription2 subs[2] = {{VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2}, {VK_STRUCTURE_TYPE_SUBPASS_DESCRIPTION_2}};
  subs[0].pipelineBindPoint = subs[1].pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subs[0].colorAttachmentCount = 1;
  subs[0].pColorAttachments = &color;
  subs[0].pDepthStencilAttachment = &depth;
  subs[1].inputAttachmentCount = 2;
  subs[1].pInputAttachments = inputs;
  subs[1].colorAttachmentCount = 1;
  subs[1].pColorAttachments = &color;
  VkSubpassDependency2 deps[2] = {
      {VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, 0, 1, VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
       VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
       VK_ACCESS_INPUT_ATTACHMENT_READ_BIT, VK_DEPENDENCY_BY_REGION_BIT, 0},
      {VK_STRUCTURE_TYPE_SUBPASS_DEPENDENCY_2, nullptr, 1, VK_SUBPASS_EXTERNAL,
       VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
       VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, 0, 0}};
  VkRenderPassCreateInfo2 rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO_2};
  rpci.attachmentCount = 2;
  rpci.pAttachments = atts;
  rpci.subpassCount = 2;
  rpci.pSubpasses = subs;
  rpci.dependencyCount = 2;
  rpci.pDependencies = deps;
  VkRenderPass pass;
  VK_CHECK(vkCreateRenderPass2(device_, &rpci, nullptr, &pass));
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, 2, fb_views, kSize, kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fci, nullptr, &fb));

  VkDescriptorSetLayoutBinding bindings[2] = {
      {0, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {1, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 2, bindings};
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &dsl));
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl};
  VkPipelineLayout layout;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &layout));
  VkShaderModule ds_fs;
  std::vector<uint32_t> code = load_spirv("input_read_ds.frag");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VK_CHECK(vkCreateShaderModule(device_, &smci, nullptr, &ds_fs));
  VkPipeline read = mosaic_test::make_vertexless_pipeline(device_, vs_, ds_fs, layout, kSize, pass, 1);
  VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, 2};
  VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &ps};
  VkDescriptorPool dp;
  VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &dp));
  VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dp, 1, &dsl};
  VkDescriptorSet set;
  VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set));
  VkDescriptorImageInfo dii[2] = {{VK_NULL_HANDLE, depth_view, ro}, {VK_NULL_HANDLE, stencil_view, ro}};
  VkWriteDescriptorSet w[2] = {
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, &dii[0]},
      {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 1, 0, 1, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT, &dii[1]}};
  vkUpdateDescriptorSets(device_, 2, w, 0, nullptr);

  TestBuffer result = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  VkCommandBuffer cb = begin_commands();
  VkClearValue clears[2] = {};
  clears[1].depthStencil = {0.25f, 7};
  VkRenderPassBeginInfo bi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, {{0, 0}, {kSize, kSize}}, 2,
                           clears};
  vkCmdBeginRenderPass(cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
  VkClearAttachment ca{VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, 0, {}};
  ca.clearValue.depthStencil = {0.75f, 200};
  VkClearRect rect{{{0, 0}, {kSize / 2, kSize}}, 0, 1};
  vkCmdClearAttachments(cb, 1, &ca, 1, &rect);
  vkCmdNextSubpass(cb, VK_SUBPASS_CONTENTS_INLINE);
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, read);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
  vkCmdDraw(cb, 3, 1, 0, 0);
  vkCmdEndRenderPass(cb);
  VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {kSize, kSize, 1}};
  vkCmdCopyImageToBuffer(cb, b.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, result.buffer, 1, &region);
  submit_and_wait(cb);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      const bool left = x < kSize / 2;
      const Rgba want{unorm8(left ? 0.75 : 0.25), uint8_t(left ? 200 : 7), unorm8(0.5), 255};
      const uint8_t* px = result.data + (size_t(y) * kSize + x) * 4;
      for (int c = 0; c < 4; ++c) ASSERT_EQ(px[c], want[c]) << "pixel " << x << "," << y << " channel " << c;
    }
  vkDestroyDescriptorPool(device_, dp, nullptr);
  vkDestroyPipeline(device_, read, nullptr);
  vkDestroyShaderModule(device_, ds_fs, nullptr);
  vkDestroyPipelineLayout(device_, layout, nullptr);
  vkDestroyDescriptorSetLayout(device_, dsl, nullptr);
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
  for (VkImageView v : {fb_views[0], fb_views[1], depth_view, stencil_view}) vkDestroyImageView(device_, v, nullptr);
}
