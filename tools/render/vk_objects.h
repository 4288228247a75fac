// Small Vulkan object helpers shared by the scene runner's passes: a device-
// local image with its view, a shader module, an image layout barrier.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

#include "tools/vkutil/driver.h"

namespace mosaic_tools {

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

// A 2D image of one level and layer, optimal tiling, with a view of `aspect`.
Image make_image(const Driver& d, VkFormat format, uint32_t w, uint32_t h, VkSampleCountFlagBits samples,
                 VkImageUsageFlags usage, VkImageAspectFlags aspect);
void destroy(const Driver& d, Image& i);

VkShaderModule make_module(const Driver& d, const std::vector<uint32_t>& code);

void image_barrier(VkCommandBuffer cb, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                   VkAccessFlags2 dst_access, uint32_t levels = 1, uint32_t layers = 1);

}  // namespace mosaic_tools
