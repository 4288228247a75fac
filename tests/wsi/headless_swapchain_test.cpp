// Swapchains on VK_EXT_headless_surface through the loader with the validation
// layer: surface queries, acquire/present loops in every present mode (FIFO is
// paced by the 60 Hz refresh, the others are not), acquire timeouts, presents
// waiting for their semaphores, recreation with oldSwapchain, and rejected
// create infos. No window system is needed.
#include "wsi/wsi_fixture.h"

namespace mosaic_test {
namespace {

class HeadlessSwapchain : public WsiTest {
 protected:
  void SetUp() override {
    WsiTest::SetUp();
    if (!HasFatalFailure()) make_headless_surface();
  }
};

TEST_F(HeadlessSwapchain, SurfaceQueries) {
  VkBool32 supported = VK_FALSE;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceSupportKHR(physical_, 0, surface_, &supported));
  EXPECT_TRUE(supported);

  VkSurfaceCapabilitiesKHR caps{};
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  EXPECT_GE(caps.minImageCount, 1u);
  EXPECT_GE(caps.maxImageCount, caps.minImageCount + 1);  // room for MAILBOX's extra image
  EXPECT_EQ(caps.currentExtent.width, 0xFFFFFFFFu);      // headless: the swapchain decides
  EXPECT_EQ(caps.currentExtent.height, 0xFFFFFFFFu);
  EXPECT_LE(caps.minImageExtent.width, 1u);
  EXPECT_GE(caps.maxImageExtent.width, 4096u);
  EXPECT_EQ(caps.maxImageArrayLayers, 1u);
  EXPECT_TRUE(caps.supportedUsageFlags & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
  EXPECT_TRUE(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  EXPECT_TRUE(caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR);
  EXPECT_TRUE(caps.supportedTransforms & caps.currentTransform);

  uint32_t n = 0;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &n, formats.data()));
  bool bgra = false;
  for (auto& f : formats) bgra |= f.format == VK_FORMAT_B8G8R8A8_UNORM && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  EXPECT_TRUE(bgra);
  uint32_t one = 1;
  VkSurfaceFormatKHR first;
  EXPECT_EQ(n > 1 ? VK_INCOMPLETE : VK_SUCCESS, vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &one, &first));

  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &n, nullptr));
  std::vector<VkPresentModeKHR> modes(n);
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &n, modes.data()));
  for (VkPresentModeKHR want : {VK_PRESENT_MODE_FIFO_KHR, VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    EXPECT_NE(std::find(modes.begin(), modes.end(), want), modes.end()) << "present mode " << want;

  // Device-group queries of VK_KHR_swapchain (Vulkan 1.1): one device, local presentation.
  uint32_t rects = 0;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDevicePresentRectanglesKHR(physical_, surface_, &rects, nullptr));
  ASSERT_EQ(rects, 1u);
  VkRect2D rect{};
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDevicePresentRectanglesKHR(physical_, surface_, &rects, &rect));
  EXPECT_EQ(rect.offset.x, 0);
  EXPECT_EQ(rect.offset.y, 0);
  EXPECT_EQ(rect.extent.width, caps.maxImageExtent.width);
  auto group_caps = reinterpret_cast<PFN_vkGetDeviceGroupPresentCapabilitiesKHR>(
      vkGetDeviceProcAddr(device_, "vkGetDeviceGroupPresentCapabilitiesKHR"));
  auto group_modes = reinterpret_cast<PFN_vkGetDeviceGroupSurfacePresentModesKHR>(
      vkGetDeviceProcAddr(device_, "vkGetDeviceGroupSurfacePresentModesKHR"));
  ASSERT_NE(group_caps, nullptr);
  ASSERT_NE(group_modes, nullptr);
  VkDeviceGroupPresentCapabilitiesKHR gc{VK_STRUCTURE_TYPE_DEVICE_GROUP_PRESENT_CAPABILITIES_KHR};
  ASSERT_EQ(VK_SUCCESS, group_caps(device_, &gc));
  EXPECT_EQ(gc.presentMask[0], 1u);
  EXPECT_EQ(gc.presentMask[1], 0u);
  EXPECT_EQ(gc.modes, VkDeviceGroupPresentModeFlagsKHR(VK_DEVICE_GROUP_PRESENT_MODE_LOCAL_BIT_KHR));
  VkDeviceGroupPresentModeFlagsKHR gm = 0;
  ASSERT_EQ(VK_SUCCESS, group_modes(device_, surface_, &gm));
  EXPECT_EQ(gm, VkDeviceGroupPresentModeFlagsKHR(VK_DEVICE_GROUP_PRESENT_MODE_LOCAL_BIT_KHR));

  // VK_KHR_get_surface_capabilities2 answers the same.
  auto caps2_fn = reinterpret_cast<PFN_vkGetPhysicalDeviceSurfaceCapabilities2KHR>(
      vkGetInstanceProcAddr(instance_, "vkGetPhysicalDeviceSurfaceCapabilities2KHR"));
  auto formats2_fn = reinterpret_cast<PFN_vkGetPhysicalDeviceSurfaceFormats2KHR>(
      vkGetInstanceProcAddr(instance_, "vkGetPhysicalDeviceSurfaceFormats2KHR"));
  ASSERT_NE(caps2_fn, nullptr);
  ASSERT_NE(formats2_fn, nullptr);
  VkPhysicalDeviceSurfaceInfo2KHR info{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SURFACE_INFO_2_KHR};
  info.surface = surface_;
  VkSurfaceCapabilities2KHR caps2{VK_STRUCTURE_TYPE_SURFACE_CAPABILITIES_2_KHR};
  ASSERT_EQ(VK_SUCCESS, caps2_fn(physical_, &info, &caps2));
  EXPECT_EQ(0, std::memcmp(&caps, &caps2.surfaceCapabilities, sizeof caps));
  uint32_t n2 = 0;
  ASSERT_EQ(VK_SUCCESS, formats2_fn(physical_, &info, &n2, nullptr));
  ASSERT_EQ(n2, uint32_t(formats.size()));
  std::vector<VkSurfaceFormat2KHR> formats2(n2, {VK_STRUCTURE_TYPE_SURFACE_FORMAT_2_KHR});
  ASSERT_EQ(VK_SUCCESS, formats2_fn(physical_, &info, &n2, formats2.data()));
  for (uint32_t i = 0; i < n2; ++i) {
    EXPECT_EQ(formats2[i].sType, VK_STRUCTURE_TYPE_SURFACE_FORMAT_2_KHR);
    EXPECT_EQ(formats2[i].surfaceFormat.format, formats[i].format);
  }
}

// 30 frames in each mode. FIFO shows every image at a 60 Hz refresh, so the
// application is held back once the images are queued: at least (30 - images)
// refresh periods. IMMEDIATE and MAILBOX never wait for a refresh.
class PresentModes : public HeadlessSwapchain, public ::testing::WithParamInterface<VkPresentModeKHR> {};

TEST_P(PresentModes, AcquirePresentLoop) {
  const uint32_t kImages = 3, kFrames = 30;
  VkSwapchainKHR sc = make_swapchain(swapchain_info(64, 48, kImages, GetParam()));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  std::vector<VkImage> images = images_of(sc);
  ASSERT_GE(images.size(), kImages);
  VkSemaphore acquired[kImages], rendered[kImages];
  VkCommandBuffer cbs[kImages];
  VkFence done[kImages];
  for (uint32_t i = 0; i < kImages; ++i) {
    acquired[i] = make_semaphore();
    rendered[i] = make_semaphore();
    cbs[i] = allocate_command_buffer();
    done[i] = make_fence(true);
  }
  auto start = std::chrono::steady_clock::now();
  for (uint32_t f = 0; f < kFrames; ++f) {
    uint32_t k = f % kImages;
    float c = float(f) / kFrames;
    ASSERT_EQ(VK_SUCCESS, frame(sc, images, acquired[k], rendered[k], cbs[k], done[k], {{c, 0.5f, 1 - c, 1}}))
        << "frame " << f;
  }
  vkQueueWaitIdle(queue_);
  double elapsed = seconds_since(start);
  const double period = 1.0 / 60;
  if (GetParam() == VK_PRESENT_MODE_FIFO_KHR)
    EXPECT_GE(elapsed, 0.9 * (kFrames - images.size()) * period);
  else
    EXPECT_LT(elapsed, 0.5 * (kFrames - images.size()) * period);
}

INSTANTIATE_TEST_SUITE_P(All, PresentModes,
                         ::testing::Values(VK_PRESENT_MODE_FIFO_KHR, VK_PRESENT_MODE_MAILBOX_KHR,
                                           VK_PRESENT_MODE_IMMEDIATE_KHR));

TEST_F(HeadlessSwapchain, AcquireTimeouts) {
  VkSwapchainKHR sc = make_swapchain(swapchain_info(16, 16, 2, VK_PRESENT_MODE_IMMEDIATE_KHR));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  ASSERT_EQ(images_of(sc).size(), 2u);
  VkFence f0 = make_fence(false), f1 = make_fence(false), f2 = make_fence(false);
  uint32_t i0 = 9, i1 = 9, i2 = 9;
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, VK_NULL_HANDLE, f0, &i0));
  // The second through vkAcquireNextImage2KHR.
  VkAcquireNextImageInfoKHR ai{VK_STRUCTURE_TYPE_ACQUIRE_NEXT_IMAGE_INFO_KHR};
  ai.swapchain = sc;
  ai.timeout = 1'000'000'000ull;
  ai.fence = f1;
  ai.deviceMask = 1;
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImage2KHR(device_, &ai, &i1));
  EXPECT_NE(i0, i1);
  // The acquire fences signal once the images are the application's.
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &f0, VK_TRUE, 1'000'000'000ull));
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &f1, VK_TRUE, 1'000'000'000ull));
  // Both images are acquired: nothing to hand out.
  EXPECT_EQ(VK_NOT_READY, vkAcquireNextImageKHR(device_, sc, 0, VK_NULL_HANDLE, f2, &i2));
  auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(VK_TIMEOUT, vkAcquireNextImageKHR(device_, sc, 30'000'000ull, VK_NULL_HANDLE, f2, &i2));
  EXPECT_GE(seconds_since(start), 0.029);
  EXPECT_EQ(VK_NOT_READY, vkGetFenceStatus(device_, f2));

  // Presented (no semaphores), image i0 comes back.
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &i0;
  // The images were never rendered to; move them to PRESENT_SRC first.
  VkCommandBuffer cb = begin_commands();
  std::vector<VkImage> images = images_of(sc);
  for (VkImage img : images) record_clear(cb, img, {{0, 0, 0, 1}});
  submit_and_wait(cb);
  VkResult result = VK_ERROR_UNKNOWN;
  pi.pResults = &result;
  ASSERT_EQ(VK_SUCCESS, vkQueuePresentKHR(queue_, &pi));
  EXPECT_EQ(VK_SUCCESS, result);
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, VK_NULL_HANDLE, f2, &i2));
  EXPECT_EQ(i2, i0);
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &f2, VK_TRUE, 1'000'000'000ull));
  pi.pImageIndices = &i1;
  EXPECT_EQ(VK_SUCCESS, vkQueuePresentKHR(queue_, &pi));
  pi.pImageIndices = &i2;
  EXPECT_EQ(VK_SUCCESS, vkQueuePresentKHR(queue_, &pi));
}

// A present waits for its semaphores: the image is not shown (and so not
// available again) until the submission that signals them has run, and that
// submission waits here for the host.
TEST_F(HeadlessSwapchain, PresentWaitsForSemaphores) {
  VkSwapchainKHR sc = make_swapchain(swapchain_info(16, 16, 2, VK_PRESENT_MODE_IMMEDIATE_KHR));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  std::vector<VkImage> images = images_of(sc);
  VkSemaphoreTypeCreateInfo tl{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
  tl.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
  VkSemaphore gate = make_semaphore(&tl), acquired = make_semaphore(), rendered = make_semaphore();
  VkFence fence = make_fence(false);
  uint32_t a = 0, b = 0;
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, acquired, VK_NULL_HANDLE, &a));
  VkCommandBuffer cb = allocate_command_buffer();
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  vkBeginCommandBuffer(cb, &bi);
  record_clear(cb, images[a], {{1, 0, 0, 1}});
  vkEndCommandBuffer(cb);
  VkSemaphore waits[2] = {acquired, gate};
  VkPipelineStageFlags stages[2] = {VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT};
  uint64_t wait_values[2] = {0, 1};
  VkTimelineSemaphoreSubmitInfo tsi{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
  tsi.waitSemaphoreValueCount = 2;
  tsi.pWaitSemaphoreValues = wait_values;
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO, &tsi};
  si.waitSemaphoreCount = 2;
  si.pWaitSemaphores = waits;
  si.pWaitDstStageMask = stages;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cb;
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &rendered;
  ASSERT_EQ(VK_SUCCESS, vkQueueSubmit(queue_, 1, &si, VK_NULL_HANDLE));
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &rendered;
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &a;
  ASSERT_EQ(VK_SUCCESS, vkQueuePresentKHR(queue_, &pi));
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, VK_NULL_HANDLE, fence, &b));
  EXPECT_NE(a, b);
  uint32_t c = 9;
  VkFence unused = make_fence(false);
  EXPECT_EQ(VK_TIMEOUT, vkAcquireNextImageKHR(device_, sc, 50'000'000ull, VK_NULL_HANDLE, unused, &c));
  VkSemaphoreSignalInfo sig{VK_STRUCTURE_TYPE_SEMAPHORE_SIGNAL_INFO};
  sig.semaphore = gate;
  sig.value = 1;
  ASSERT_EQ(VK_SUCCESS, vkSignalSemaphore(device_, &sig));
  VkFence fence2 = make_fence(false);
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 2'000'000'000ull, VK_NULL_HANDLE, fence2, &c));
  EXPECT_EQ(c, a);
  vkWaitForFences(device_, 1, &fence, VK_TRUE, 1'000'000'000ull);
  vkWaitForFences(device_, 1, &fence2, VK_TRUE, 1'000'000'000ull);
  vkQueueWaitIdle(queue_);
  vkFreeCommandBuffers(device_, pool_, 1, &cb);
}

// A new size means a new swapchain made with oldSwapchain: the old one is then
// out of date for acquiring, and an image acquired before can still be presented.
TEST_F(HeadlessSwapchain, RecreateForResize) {
  VkSwapchainKHR old = make_swapchain(swapchain_info(64, 64, 2, VK_PRESENT_MODE_FIFO_KHR));
  ASSERT_NE(old, VK_NULL_HANDLE);
  std::vector<VkImage> old_images = images_of(old);
  VkSemaphore acquired = make_semaphore(), rendered = make_semaphore();
  VkFence done = make_fence(true);
  VkCommandBuffer cb = allocate_command_buffer();
  ASSERT_EQ(VK_SUCCESS, frame(old, old_images, acquired, rendered, cb, done, {{0, 1, 0, 1}}));
  uint32_t kept = 0;
  VkFence af = make_fence(false);
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, old, 1'000'000'000ull, VK_NULL_HANDLE, af, &kept));
  ASSERT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &af, VK_TRUE, 1'000'000'000ull));

  VkSwapchainCreateInfoKHR ci = swapchain_info(32, 24, 3, VK_PRESENT_MODE_FIFO_KHR);
  ci.oldSwapchain = old;
  VkSwapchainKHR sc = make_swapchain(ci);
  ASSERT_NE(sc, VK_NULL_HANDLE);
  uint32_t index = 0;  // (acquiring from `old` now is OUT_OF_DATE: HeadlessSwapchainBadInput)

  std::vector<VkImage> images = images_of(sc);
  ASSERT_GE(images.size(), 3u);
  // The new images are 32x24: a copy of the whole of one into a buffer gives 32x24 texels.
  for (int f = 0; f < 4; ++f)
    ASSERT_EQ(VK_SUCCESS, frame(sc, images, acquired, rendered, cb, done, {{1, 1, 0, 1}}, &index));
  vkWaitForFences(device_, 1, &done, VK_TRUE, 5'000'000'000ull);
  TestBuffer buf = make_buffer(32 * 24 * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  std::memset(buf.data, 0, 32 * 24 * 4);
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, VK_NULL_HANDLE, af = make_fence(false), &index));
  vkWaitForFences(device_, 1, &af, VK_TRUE, 1'000'000'000ull);
  VkCommandBuffer copy = begin_commands();
  record_clear(copy, images[index], {{0, 0, 1, 1}});  // blue: B8G8R8A8 bytes ff 00 00 ff
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.oldLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  b.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  b.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = images[index];
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(copy, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr,
                       1, &b);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {32, 24, 1};
  vkCmdCopyImageToBuffer(copy, images[index], VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, buf.buffer, 1, &region);
  b.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  b.newLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  b.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  b.dstAccessMask = 0;
  vkCmdPipelineBarrier(copy, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0, 0, nullptr, 0,
                       nullptr, 1, &b);
  submit_and_wait(copy);
  const uint8_t blue[4] = {0xff, 0, 0, 0xff};
  EXPECT_EQ(0, std::memcmp(buf.data, blue, 4));
  EXPECT_EQ(0, std::memcmp(buf.data + (32 * 24 - 1) * 4, blue, 4));

  // Images acquired from the retired swapchain may still be presented.
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  VkSwapchainKHR both[2] = {old, sc};
  uint32_t indices[2] = {kept, index};
  VkResult results[2] = {VK_ERROR_UNKNOWN, VK_ERROR_UNKNOWN};
  pi.swapchainCount = 2;
  pi.pSwapchains = both;
  pi.pImageIndices = indices;
  pi.pResults = results;
  // The old image was acquired but never rendered: move it to PRESENT_SRC.
  VkCommandBuffer prep = begin_commands();
  record_clear(prep, old_images[kept], {{0, 0, 0, 1}});
  submit_and_wait(prep);
  EXPECT_EQ(VK_ERROR_OUT_OF_DATE_KHR, vkQueuePresentKHR(queue_, &pi));
  EXPECT_EQ(VK_ERROR_OUT_OF_DATE_KHR, results[0]);
  EXPECT_EQ(VK_SUCCESS, results[1]);
  vkQueueWaitIdle(queue_);
}

// Without the validation layer: what the spec says a driver returns for a
// swapchain it cannot make, and that the surface can have one swapchain at a time.
class HeadlessSwapchainBadInput : public HeadlessSwapchain {
 protected:
  HeadlessSwapchainBadInput() { use_validation_ = false; }
};

TEST_F(HeadlessSwapchainBadInput, UnsupportedParametersAreRejected) {
  auto expect_rejected = [&](VkSwapchainCreateInfoKHR ci, const char* what) {
    VkSwapchainKHR sc = VK_NULL_HANDLE;
    EXPECT_EQ(VK_ERROR_INITIALIZATION_FAILED, vkCreateSwapchainKHR(device_, &ci, nullptr, &sc)) << what;
    EXPECT_EQ(sc, VK_NULL_HANDLE) << what;
  };
  VkSwapchainCreateInfoKHR good = swapchain_info(32, 32, 2, VK_PRESENT_MODE_FIFO_KHR);
  VkSwapchainCreateInfoKHR ci = good;
  ci.imageFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
  expect_rejected(ci, "format");
  ci = good;
  ci.imageColorSpace = VK_COLOR_SPACE_DISPLAY_P3_NONLINEAR_EXT;
  expect_rejected(ci, "colour space");
  ci = good;
  ci.presentMode = VK_PRESENT_MODE_SHARED_DEMAND_REFRESH_KHR;
  expect_rejected(ci, "present mode");
  ci = good;
  ci.imageUsage |= VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  expect_rejected(ci, "usage");
  ci = good;
  ci.imageArrayLayers = 2;
  expect_rejected(ci, "array layers");
  ci = good;
  ci.minImageCount = 1000;
  expect_rejected(ci, "image count");
  ci = good;
  ci.imageExtent = {0, 32};
  expect_rejected(ci, "zero extent");
  ci = good;
  ci.imageExtent = {100000, 32};
  expect_rejected(ci, "huge extent");
  ci = good;
  ci.preTransform = VK_SURFACE_TRANSFORM_ROTATE_90_BIT_KHR;
  expect_rejected(ci, "transform");

  VkSwapchainKHR first = make_swapchain(good);
  ASSERT_NE(first, VK_NULL_HANDLE);
  VkSwapchainKHR second = VK_NULL_HANDLE;
  EXPECT_EQ(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR, vkCreateSwapchainKHR(device_, &good, nullptr, &second));
  // Replacing it (oldSwapchain) is fine, and then the retired one is not in the way.
  ci = good;
  ci.oldSwapchain = first;
  second = make_swapchain(ci);
  EXPECT_NE(second, VK_NULL_HANDLE);
  // The retired swapchain hands out no more images.
  uint32_t index = 0;
  VkFence fence = make_fence(false);
  EXPECT_EQ(VK_ERROR_OUT_OF_DATE_KHR, vkAcquireNextImageKHR(device_, first, 0, VK_NULL_HANDLE, fence, &index));
  EXPECT_EQ(VK_NOT_READY, vkGetFenceStatus(device_, fence));
  EXPECT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, second, 0, VK_NULL_HANDLE, fence, &index));
  EXPECT_EQ(VK_SUCCESS, vkWaitForFences(device_, 1, &fence, VK_TRUE, 1'000'000'000ull));
}

}  // namespace
}  // namespace mosaic_test
