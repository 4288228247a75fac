// Input attachments: a render pass of two subpasses, the first writes a colour
// from the pixel position (and view) into attachment A, the second reads A at
// its own pixel (subpassLoad) and writes it rearranged into attachment B. Both
// are read back and compared with the colours the test computes. Under
// multiview both subpasses draw 2 views and the read is from the view's layer.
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
