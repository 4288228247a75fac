// A device with VK_KHR_swapchain on an instance with the surface extensions,
// and helpers that render one frame into a swapchain image and present it.
#pragma once
#include "api/vk_fixture.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace mosaic_test {

class WsiTest : public VkTest {
 protected:
  WsiTest() {
    instance_extensions_ = {"VK_KHR_surface", "VK_EXT_headless_surface", "VK_KHR_get_surface_capabilities2"};
    device_extensions_ = {"VK_KHR_swapchain"};
  }

  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  std::vector<VkSwapchainKHR> swapchains_;
  std::vector<VkSemaphore> semaphores_;

  void make_headless_surface() {
    VkHeadlessSurfaceCreateInfoEXT ci{VK_STRUCTURE_TYPE_HEADLESS_SURFACE_CREATE_INFO_EXT};
    auto create = reinterpret_cast<PFN_vkCreateHeadlessSurfaceEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateHeadlessSurfaceEXT"));
    ASSERT_NE(create, nullptr);
    ASSERT_EQ(VK_SUCCESS, create(instance_, &ci, nullptr, &surface_));
  }

  VkSwapchainCreateInfoKHR swapchain_info(uint32_t w, uint32_t h, uint32_t images, VkPresentModeKHR mode) const {
    VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    ci.surface = surface_;
    ci.minImageCount = images;
    ci.imageFormat = VK_FORMAT_B8G8R8A8_UNORM;
    ci.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    ci.imageExtent = {w, h};
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR;
    ci.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    ci.presentMode = mode;
    ci.clipped = VK_TRUE;
    return ci;
  }

  VkSwapchainKHR make_swapchain(const VkSwapchainCreateInfoKHR& ci) {
    VkSwapchainKHR sc = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateSwapchainKHR(device_, &ci, nullptr, &sc));
    if (sc) swapchains_.push_back(sc);
    return sc;
  }

  std::vector<VkImage> images_of(VkSwapchainKHR sc) {
    uint32_t n = 0;
    EXPECT_EQ(VK_SUCCESS, vkGetSwapchainImagesKHR(device_, sc, &n, nullptr));
    std::vector<VkImage> v(n);
    EXPECT_EQ(VK_SUCCESS, vkGetSwapchainImagesKHR(device_, sc, &n, v.data()));
    return v;
  }

  VkSemaphore make_semaphore(const void* chain = nullptr) {
    VkSemaphoreCreateInfo ci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO, chain};
    VkSemaphore s = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateSemaphore(device_, &ci, nullptr, &s));
    semaphores_.push_back(s);
    return s;
  }

  // Records: image UNDEFINED -> clear to `color` -> PRESENT_SRC.
  void record_clear(VkCommandBuffer cb, VkImage image, VkClearColorValue color) {
    VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
    b.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = range;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr,
                         1, &b);
    vkCmdClearColorImage(cb, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &color, 1, &range);
    b.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    b.dstAccessMask = 0;
    b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0,
                         nullptr, 1, &b);
  }

  // Acquire (semaphore), clear, submit (waits on the acquire, signals `rendered`),
  // present (waits on `rendered`). Returns the present's result.
  VkResult frame(VkSwapchainKHR sc, const std::vector<VkImage>& images, VkSemaphore acquired, VkSemaphore rendered,
                 VkCommandBuffer cb, VkFence done, VkClearColorValue color, uint32_t* index_out = nullptr) {
    // The previous use of this command buffer and these semaphores is finished first.
    EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &done, VK_TRUE, 5'000'000'000ull));
    uint32_t index = 0;
    VkResult r = vkAcquireNextImageKHR(device_, sc, 5'000'000'000ull, acquired, VK_NULL_HANDLE, &index);
    if (r != VK_SUCCESS) return r;
    if (index_out) *index_out = index;
    vkResetFences(device_, 1, &done);
    vkResetCommandBuffer(cb, 0);
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cb, &bi);
    record_clear(cb, images[index], color);
    vkEndCommandBuffer(cb);
    VkPipelineStageFlags stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &acquired;
    si.pWaitDstStageMask = &stage;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cb;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &rendered;
    EXPECT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 1, &si, done));
    VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &rendered;
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc;
    pi.pImageIndices = &index;
    return vkQueuePresentKHR(queue_, &pi);
  }

  VkCommandBuffer allocate_command_buffer() {
    VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cai.commandPool = pool_;
    cai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cai.commandBufferCount = 1;
    VkCommandBuffer cb = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkAllocateCommandBuffers(device_, &cai, &cb));
    return cb;
  }

  VkFence make_fence(bool signaled) {
    VkFenceCreateInfo ci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    if (signaled) ci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
    VkFence f = VK_NULL_HANDLE;
    EXPECT_EQ(VK_SUCCESS, vkCreateFence(device_, &ci, nullptr, &f));
    fences_.push_back(f);
    return f;
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkSwapchainKHR sc : swapchains_) vkDestroySwapchainKHR(device_, sc, nullptr);
      for (VkSemaphore s : semaphores_) vkDestroySemaphore(device_, s, nullptr);
      for (VkFence f : fences_) vkDestroyFence(device_, f, nullptr);
    }
    if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    VkTest::TearDown();
  }

  std::vector<VkFence> fences_;
};

inline double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace mosaic_test
