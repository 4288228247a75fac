// VK_KHR_surface, VK_EXT_headless_surface and VK_KHR_get_surface_capabilities2:
// surface objects and what a swapchain on them may be. Every surface offers the
// same formats and present modes; only the current size depends on the window.
#include "icd/wsi.h"

#include "raster/format.h"

using namespace mosaic;

namespace mosaic {

// The usages every swapchain format has the format features for.
VkImageUsageFlags swapchain_usage_flags() {
  VkImageUsageFlags usage = ~0u;
  for (const VkSurfaceFormatKHR& f : kSurfaceFormats) {
    raster::FormatCaps c = raster::format_caps(raster::FormatId(f.format), false);
    VkImageUsageFlags u = 0;
    if (c.transfer) u |= VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    if (c.sampled) u |= VK_IMAGE_USAGE_SAMPLED_BIT;
    if (c.storage) u |= VK_IMAGE_USAGE_STORAGE_BIT;
    if (c.color_attachment) u |= VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    usage &= u;
  }
  return usage;
}

bool surface_platform_supported(const Surface* s) {
  switch (s->base.platform) {
    case VK_ICD_WSI_PLATFORM_HEADLESS:
    case VK_ICD_WSI_PLATFORM_XCB:
    case VK_ICD_WSI_PLATFORM_XLIB:
    case VK_ICD_WSI_PLATFORM_WAYLAND:
      return true;
    default:
      return false;
  }
}

VkResult surface_current_extent(const Surface* s, VkExtent2D* extent) {
  if (s->base.platform == VK_ICD_WSI_PLATFORM_HEADLESS) {
    *extent = {0xFFFFFFFFu, 0xFFFFFFFFu};
    return VK_SUCCESS;
  }
  if (s->base.platform == VK_ICD_WSI_PLATFORM_WAYLAND) {
    *extent = {0xFFFFFFFFu, 0xFFFFFFFFu};
    return wayland_surface_status(s);
  }
  VkResult r = VK_SUCCESS;
  std::unique_ptr<Presenter> p = make_x11_presenter(s, &r);
  if (!p) return r;
  if (!p->window_extent(extent)) MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "surface query: the window is gone");
  return VK_SUCCESS;
}

std::unique_ptr<Presenter> make_presenter(const Surface* s, VkPresentModeKHR mode, VkResult* result) {
  if (s->base.platform == VK_ICD_WSI_PLATFORM_WAYLAND)
    return make_wayland_presenter(s, mode == VK_PRESENT_MODE_FIFO_KHR, result);
  return make_x11_presenter(s, result);
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateHeadlessSurfaceEXT(VkInstance instance,
                                                               const VkHeadlessSurfaceCreateInfoEXT*,
                                                               const VkAllocationCallbacks* pAllocator,
                                                               VkSurfaceKHR* pSurface) {
  auto* inst = from_handle<Instance>(instance);
  Surface* s = host_new<Surface>(choose_allocator(pAllocator, inst->allocator), VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!s) MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateHeadlessSurfaceEXT: out of host memory");
  s->headless.base.platform = VK_ICD_WSI_PLATFORM_HEADLESS;
  *pSurface = reinterpret_cast<VkSurfaceKHR>(s);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySurfaceKHR(VkInstance instance, VkSurfaceKHR surface,
                                                    const VkAllocationCallbacks* pAllocator) {
  auto* inst = from_handle<Instance>(instance);
  host_delete(choose_allocator(pAllocator, inst->allocator), surface_of(surface));
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceSurfaceSupportKHR(VkPhysicalDevice, uint32_t queueFamilyIndex,
                                                                         VkSurfaceKHR surface, VkBool32* pSupported) {
  *pSupported = queueFamilyIndex == 0 && surface_platform_supported(surface_of(surface));
  return VK_SUCCESS;
}

static VkResult surface_capabilities(const Surface* s, VkSurfaceCapabilitiesKHR* caps) {
  if (!surface_platform_supported(s))
    MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "surface query: platform %d is not supported", int(s->base.platform));
  VkExtent2D current;
  if (VkResult r = surface_current_extent(s, &current)) return r;
  caps->minImageCount = kMinSwapchainImages;
  caps->maxImageCount = kMaxSwapchainImages;
  caps->currentExtent = current;
  caps->minImageExtent = {1, 1};
  caps->maxImageExtent = {kMaxSwapchainExtent, kMaxSwapchainExtent};
  caps->maxImageArrayLayers = 1;
  caps->supportedTransforms = VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR;
  caps->currentTransform = VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR;
  caps->supportedCompositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  caps->supportedUsageFlags = swapchain_usage_flags();
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceSurfaceCapabilitiesKHR(VkPhysicalDevice, VkSurfaceKHR surface,
                                                                              VkSurfaceCapabilitiesKHR* pCaps) {
  return surface_capabilities(surface_of(surface), pCaps);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceSurfaceCapabilities2KHR(
    VkPhysicalDevice, const VkPhysicalDeviceSurfaceInfo2KHR* pInfo, VkSurfaceCapabilities2KHR* pCaps) {
  return surface_capabilities(surface_of(pInfo->surface), &pCaps->surfaceCapabilities);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceSurfaceFormatsKHR(VkPhysicalDevice, VkSurfaceKHR,
                                                                         uint32_t* pCount,
                                                                         VkSurfaceFormatKHR* pFormats) {
  return fill_array(pCount, pFormats, kSurfaceFormats, uint32_t(std::size(kSurfaceFormats)));
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceSurfaceFormats2KHR(VkPhysicalDevice,
                                                                          const VkPhysicalDeviceSurfaceInfo2KHR*,
                                                                          uint32_t* pCount,
                                                                          VkSurfaceFormat2KHR* pFormats) {
  const uint32_t n = uint32_t(std::size(kSurfaceFormats));
  if (!pFormats) {
    *pCount = n;
    return VK_SUCCESS;
  }
  // The application's sType and pNext stay; only the format is written.
  uint32_t written = *pCount < n ? *pCount : n;
  for (uint32_t i = 0; i < written; ++i) pFormats[i].surfaceFormat = kSurfaceFormats[i];
  *pCount = written;
  return written < n ? VK_INCOMPLETE : VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDeviceSurfacePresentModesKHR(VkPhysicalDevice, VkSurfaceKHR,
                                                                              uint32_t* pCount,
                                                                              VkPresentModeKHR* pModes) {
  return fill_array(pCount, pModes, kPresentModes, uint32_t(std::size(kPresentModes)));
}

// One device, one rectangle: the whole window (or, headless, as large as a swapchain may be).
VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetPhysicalDevicePresentRectanglesKHR(VkPhysicalDevice, VkSurfaceKHR surface,
                                                                            uint32_t* pCount, VkRect2D* pRects) {
  VkExtent2D e;
  if (VkResult r = surface_current_extent(surface_of(surface), &e)) return r;
  if (e.width == 0xFFFFFFFFu) e = {kMaxSwapchainExtent, kMaxSwapchainExtent};
  VkRect2D rect{{0, 0}, e};
  return fill_array(pCount, pRects, &rect, 1);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetDeviceGroupPresentCapabilitiesKHR(
    VkDevice, VkDeviceGroupPresentCapabilitiesKHR* pCaps) {
  for (uint32_t& m : pCaps->presentMask) m = 0;
  pCaps->presentMask[0] = 1;
  pCaps->modes = VK_DEVICE_GROUP_PRESENT_MODE_LOCAL_BIT_KHR;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetDeviceGroupSurfacePresentModesKHR(VkDevice, VkSurfaceKHR,
                                                                           VkDeviceGroupPresentModeFlagsKHR* pModes) {
  *pModes = VK_DEVICE_GROUP_PRESENT_MODE_LOCAL_BIT_KHR;
  return VK_SUCCESS;
}
