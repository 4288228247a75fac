// imagelessFramebuffer: a framebuffer created with VK_FRAMEBUFFER_CREATE_IMAGELESS_BIT
// gets its image views at vkCmdBeginRenderPass (VkRenderPassAttachmentBeginInfo).
// One framebuffer, two passes, two images: each pass must clear (load op) and
// clear a rectangle (vkCmdClearAttachments) of the image given at its begin.
#include "api/vk_fixture.h"

using mosaic_test::TestBuffer;
using mosaic_test::TestImage;
using mosaic_test::VkTest;

namespace {

class ImagelessFramebuffer : public VkTest {
 protected:
  VkPhysicalDeviceVulkan12Features f12_{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  ImagelessFramebuffer() {
    f12_.imagelessFramebuffer = VK_TRUE;
    device_features_chain_ = &f12_;
  }
};

constexpr uint32_t kSize = 16;
constexpr VkFormat kFormat = VK_FORMAT_R8G8B8A8_UNORM;

}  // namespace

TEST_F(ImagelessFramebuffer, ViewsComeFromTheBeginInfo) {
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  TestImage img[2] = {make_image_2d(kFormat, kSize, kSize, usage), make_image_2d(kFormat, kSize, kSize, usage)};
  VkImageView view[2];
  for (int i = 0; i < 2; ++i) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = img[i].image;
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = kFormat;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(device_, &vci, nullptr, &view[i]));
  }
  VkAttachmentDescription att{0, kFormat, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                              VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                              VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
                              VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, 1, &ref, nullptr, nullptr, 0, nullptr};
  VkSubpassDependency dep{0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                          VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                          VK_ACCESS_TRANSFER_READ_BIT, 0};
  VkRenderPassCreateInfo rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, nullptr, 0, 1, &att, 1, &sub, 1, &dep};
  VkRenderPass pass;
  VK_CHECK(vkCreateRenderPass(device_, &rpci, nullptr, &pass));

  VkFramebufferAttachmentImageInfo ai{VK_STRUCTURE_TYPE_FRAMEBUFFER_ATTACHMENT_IMAGE_INFO};
  ai.usage = usage;
  ai.width = ai.height = kSize;
  ai.layerCount = 1;
  ai.viewFormatCount = 1;
  ai.pViewFormats = &kFormat;
  VkFramebufferAttachmentsCreateInfo fai{VK_STRUCTURE_TYPE_FRAMEBUFFER_ATTACHMENTS_CREATE_INFO, nullptr, 1, &ai};
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, &fai, VK_FRAMEBUFFER_CREATE_IMAGELESS_BIT,
                              pass, 1, nullptr, kSize, kSize, 1};
  VkFramebuffer fb;
  VK_CHECK(vkCreateFramebuffer(device_, &fci, nullptr, &fb));

  TestBuffer out = make_buffer(2 * kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  const float clear[2][4] = {{1, 0, 0, 1}, {0, 0, 1, 1}};
  const float rect_color[2][4] = {{0, 1, 0, 1}, {1, 1, 1, 1}};
  const VkRect2D rects[2] = {{{2, 3}, {5, 4}}, {{8, 1}, {7, 9}}};
  VkCommandBuffer cb = begin_commands();
  for (int i = 0; i < 2; ++i) {
    VkRenderPassAttachmentBeginInfo abi{VK_STRUCTURE_TYPE_RENDER_PASS_ATTACHMENT_BEGIN_INFO, nullptr, 1, &view[i]};
    VkClearValue cv;
    std::memcpy(cv.color.float32, clear[i], 16);
    VkRenderPassBeginInfo rpbi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, &abi, pass, fb, {{0, 0}, {kSize, kSize}}, 1,
                               &cv};
    vkCmdBeginRenderPass(cb, &rpbi, VK_SUBPASS_CONTENTS_INLINE);
    VkClearAttachment ca{VK_IMAGE_ASPECT_COLOR_BIT, 0, {}};
    std::memcpy(ca.clearValue.color.float32, rect_color[i], 16);
    VkClearRect cr{rects[i], 0, 1};
    vkCmdClearAttachments(cb, 1, &ca, 1, &cr);
    vkCmdEndRenderPass(cb);
    VkBufferImageCopy region{VkDeviceSize(i) * kSize * kSize * 4, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1},
                             {0, 0, 0}, {kSize, kSize, 1}};
    vkCmdCopyImageToBuffer(cb, img[i].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
  }
  submit_and_wait(cb);

  for (int i = 0; i < 2; ++i)
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x) {
        const VkRect2D& r = rects[i];
        bool in = int32_t(x) >= r.offset.x && x < r.offset.x + r.extent.width && int32_t(y) >= r.offset.y &&
                  y < r.offset.y + r.extent.height;
        const float* want = in ? rect_color[i] : clear[i];
        const uint8_t* px = out.data + ((size_t(i) * kSize + y) * kSize + x) * 4;
        for (int c = 0; c < 4; ++c)
          ASSERT_EQ(px[c], uint8_t(want[c] * 255.0f)) << "image " << i << " pixel " << x << "," << y << " channel " << c;
      }
  vkDestroyFramebuffer(device_, fb, nullptr);
  vkDestroyRenderPass(device_, pass, nullptr);
  for (VkImageView v : view) vkDestroyImageView(device_, v, nullptr);
}
