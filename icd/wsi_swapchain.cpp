// VK_KHR_swapchain: creation (with the spec's errors for what a surface does not
// support), image acquisition with timeouts, and vkQueuePresentKHR. A present
// becomes a job on the presenting queue that waits for the present's semaphores
// and signals the image's `ready` fence, so it is ordered after the work
// submitted before it; the swapchain's thread then shows the image (run()).
#include "icd/wsi_swapchain.h"

#include <algorithm>
#include <cstdlib>

#include "icd/physical_device.h"

using namespace mosaic;

namespace {

// Surfaces with a live (not retired) swapchain: a second one is NATIVE_WINDOW_IN_USE.
std::mutex g_live_mutex;
std::vector<Swapchain*> g_live;

// Marks an image available again; the caller holds device->sync_mutex.
void release_image(Swapchain* sc, uint32_t index) {
  sc->images[index].state = SwapImageState::Available;
  sc->images[index].released = ++sc->release_count;
  sc->device->sync_cv.notify_all();
}

// Whether a swapchain of `extent` matches a window of `window` (which may take any size).
bool fits(VkExtent2D window, VkExtent2D extent) {
  if (window.width == 0xFFFFFFFFu) return true;
  return window.width == extent.width && window.height == extent.height;
}

template <class T, size_t N>
bool listed(const T (&list)[N], bool (*same)(const T&, const void*), const void* want) {
  for (const T& t : list)
    if (same(t, want)) return true;
  return false;
}

VkResult check_create_info(const VkSwapchainCreateInfoKHR* ci) {
  const Surface* s = surface_of(ci->surface);
  if (!surface_platform_supported(s)) MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "vkCreateSwapchainKHR: surface platform not supported");
  auto same_format = [](const VkSurfaceFormatKHR& f, const void* w) {
    auto* c = static_cast<const VkSwapchainCreateInfoKHR*>(w);
    return f.format == c->imageFormat && f.colorSpace == c->imageColorSpace;
  };
  auto same_mode = [](const VkPresentModeKHR& m, const void* w) {
    return m == static_cast<const VkSwapchainCreateInfoKHR*>(w)->presentMode;
  };
  if (!listed(kSurfaceFormats, +same_format, ci))
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: format %d / colour space %d not supported",
                int(ci->imageFormat), int(ci->imageColorSpace));
  if (!listed(kPresentModes, +same_mode, ci))
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: present mode %d not supported", int(ci->presentMode));
  if (ci->minImageCount > kMaxSwapchainImages)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: %u images exceed maxImageCount %u",
                ci->minImageCount, kMaxSwapchainImages);
  if (ci->imageExtent.width == 0 || ci->imageExtent.height == 0 || ci->imageExtent.width > kMaxSwapchainExtent ||
      ci->imageExtent.height > kMaxSwapchainExtent)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: extent %ux%u outside 1..%u",
                ci->imageExtent.width, ci->imageExtent.height, kMaxSwapchainExtent);
  if (ci->imageArrayLayers != 1)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: %u array layers (only 1)", ci->imageArrayLayers);
  if (ci->imageUsage & ~swapchain_usage_flags())
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: image usage 0x%x not supported", ci->imageUsage);
  if (ci->flags)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: flags 0x%x not supported", ci->flags);
  if (ci->preTransform != VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR ||
      ci->compositeAlpha != VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
    MOSAIC_FAIL(VK_ERROR_INITIALIZATION_FAILED, "vkCreateSwapchainKHR: only the identity transform and opaque alpha");
  return VK_SUCCESS;
}

VkResult create_images(Swapchain* sc, const VkSwapchainCreateInfoKHR* ci, uint32_t count) {
  sc->images.resize(count);
  for (SwapImage& si : sc->images) {
    Image* img = host_new<Image>(sc->allocator, VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
    if (!img) return VK_ERROR_OUT_OF_HOST_MEMORY;
    img->allocator = sc->allocator;
    si.image = img;
    img->format = ci->imageFormat;
    img->extent = {ci->imageExtent.width, ci->imageExtent.height, 1};
    img->usage = ci->imageUsage;
    if (!compute_image_layout(img)) return VK_ERROR_INITIALIZATION_FAILED;
    img->data = static_cast<uint8_t*>(std::aligned_alloc(kMinMemoryAlignment, img->size));
    if (!img->data) MOSAIC_FAIL(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkCreateSwapchainKHR: no memory for the images");
    si.ready = host_new<Fence>(sc->allocator, VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
    if (!si.ready) return VK_ERROR_OUT_OF_HOST_MEMORY;
    si.ready->allocator = sc->allocator;
  }
  return VK_SUCCESS;
}

void destroy_swapchain(Swapchain* sc) {
  if (sc->thread.joinable()) {
    {
      std::lock_guard<std::mutex> lock(sc->device->sync_mutex);
      sc->stop = true;
      sc->device->sync_cv.notify_all();
    }
    sc->thread.join();
  }
  {
    std::lock_guard<std::mutex> lock(g_live_mutex);
    g_live.erase(std::remove(g_live.begin(), g_live.end(), sc), g_live.end());
  }
  for (SwapImage& si : sc->images) {
    if (si.image) std::free(si.image->data);
    host_delete(sc->allocator, si.image);
    host_delete(sc->allocator, si.ready);
  }
  host_delete(sc->allocator, sc);
}

}  // namespace

namespace mosaic {

void Swapchain::run() {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(1000000000ull / kRefreshHz);
  std::unique_lock<std::mutex> lock(device->sync_mutex);
  auto front_ready = [&] { return !queued.empty() && images[queued.front()].ready->signaled; };
  for (;;) {
    device->sync_cv.wait(lock, [&] { return front_ready() || (stop && queued.empty()); });
    if (!front_ready()) return;  // stopping, and every present has been handled
    uint32_t index = queued.front();
    queued.pop_front();
    // FIFO and MAILBOX show at the next refresh. In MAILBOX a newer image that
    // becomes ready meanwhile replaces this one, which is released unshown.
    if (mode != VK_PRESENT_MODE_IMMEDIATE_KHR) {
      while (device->sync_cv.wait_until(lock, next_refresh, [&] {
        return stop || (mode == VK_PRESENT_MODE_MAILBOX_KHR && front_ready());
      })) {
        if (stop) break;
        release_image(this, index);
        index = queued.front();
        queued.pop_front();
      }
    }
    const auto shown_at = Clock::now();
    if (presenter) {
      lock.unlock();  // the image is Queued: nobody else touches it
      const Image* img = images[index].image;
      presenter->show(img->data + img->planes[0].offset, extent.width, extent.height, img->planes[0].row_pitch[0]);
      lock.lock();
    }
    ++shown;
    next_refresh = shown_at + period;
    release_image(this, index);
  }
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateSwapchainKHR(VkDevice device, const VkSwapchainCreateInfoKHR* pCreateInfo,
                                                         const VkAllocationCallbacks* pAllocator,
                                                         VkSwapchainKHR* pSwapchain) {
  if (VkResult r = check_create_info(pCreateInfo)) return r;
  Surface* surface = surface_of(pCreateInfo->surface);
  auto* old = reinterpret_cast<Swapchain*>(pCreateInfo->oldSwapchain);
  {
    std::lock_guard<std::mutex> lock(g_live_mutex);
    for (Swapchain* s : g_live)
      if (s->surface == surface && s != old && !s->retired)
        MOSAIC_FAIL(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR, "vkCreateSwapchainKHR: the surface has a swapchain already");
  }
  VkResult result = VK_SUCCESS;
  std::unique_ptr<Presenter> presenter;
  if (surface->base.platform != VK_ICD_WSI_PLATFORM_HEADLESS) {
    presenter = make_presenter(surface, pCreateInfo->presentMode, &result);
    if (!presenter) return result;
    VkExtent2D e;
    if (!presenter->window_extent(&e)) MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "vkCreateSwapchainKHR: the window is gone");
  }
  Swapchain* sc;
  if (VkResult r = create_object(device, pAllocator, &sc)) return r;
  sc->device = from_handle<Device>(device);
  sc->surface = surface;
  sc->mode = pCreateInfo->presentMode;
  sc->format = pCreateInfo->imageFormat;
  sc->extent = pCreateInfo->imageExtent;
  sc->presenter = std::move(presenter);
  try {
    result = create_images(sc, pCreateInfo, std::max(pCreateInfo->minImageCount, kMinSwapchainImages));
    if (result == VK_SUCCESS) {
      std::lock_guard<std::mutex> lock(g_live_mutex);
      g_live.push_back(sc);
      sc->thread = std::thread([sc] { sc->run(); });
    }
  } catch (const std::exception&) {
    result = VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  if (result != VK_SUCCESS) {
    destroy_swapchain(sc);
    return result;
  }
  if (old) {
    // The old swapchain gives up the window: acquiring from it is now OUT_OF_DATE.
    std::lock_guard<std::mutex> lock(sc->device->sync_mutex);
    old->retired = true;
    sc->device->sync_cv.notify_all();
  }
  *pSwapchain = reinterpret_cast<VkSwapchainKHR>(sc);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySwapchainKHR(VkDevice, VkSwapchainKHR swapchain,
                                                      const VkAllocationCallbacks*) {
  if (swapchain) destroy_swapchain(reinterpret_cast<Swapchain*>(swapchain));
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetSwapchainImagesKHR(VkDevice, VkSwapchainKHR swapchain, uint32_t* pCount,
                                                            VkImage* pImages) {
  auto* sc = reinterpret_cast<Swapchain*>(swapchain);
  std::vector<VkImage> handles;
  for (const SwapImage& si : sc->images) handles.push_back(to_handle<VkImage>(si.image));
  return fill_array(pCount, pImages, handles.data(), uint32_t(handles.size()));
}

static VkResult acquire(Swapchain* sc, uint64_t timeout, VkSemaphore semaphore, VkFence fence, uint32_t* pIndex) {
  if (sc->presenter) {
    VkExtent2D e;
    if (!sc->presenter->window_extent(&e)) MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "vkAcquireNextImageKHR: the window is gone");
    if (!fits(e, sc->extent))
      MOSAIC_FAIL(VK_ERROR_OUT_OF_DATE_KHR, "vkAcquireNextImageKHR: the window is %ux%u, the swapchain %ux%u", e.width,
                  e.height, sc->extent.width, sc->extent.height);
  }
  Device* dev = sc->device;
  std::unique_lock<std::mutex> lock(dev->sync_mutex);
  if (sc->retired) MOSAIC_FAIL(VK_ERROR_OUT_OF_DATE_KHR, "vkAcquireNextImageKHR: the swapchain was replaced");
  int64_t pick = -1;
  auto available = [&] {
    pick = -1;
    for (size_t i = 0; i < sc->images.size(); ++i)
      if (sc->images[i].state == SwapImageState::Available &&
          (pick < 0 || sc->images[i].released < sc->images[size_t(pick)].released))
        pick = int64_t(i);
    return pick >= 0 || sc->retired;
  };
  if (!wait_until(dev, lock, timeout, available)) return timeout == 0 ? VK_NOT_READY : VK_TIMEOUT;
  if (pick < 0) MOSAIC_FAIL(VK_ERROR_OUT_OF_DATE_KHR, "vkAcquireNextImageKHR: the swapchain was replaced");
  sc->images[size_t(pick)].state = SwapImageState::Acquired;
  // The image holds no pending work once available, so the signals are immediate.
  if (auto* s = from_handle<Semaphore>(semaphore)) s->value = 1;
  if (auto* f = from_handle<Fence>(fence)) f->signaled = true;
  dev->sync_cv.notify_all();
  *pIndex = uint32_t(pick);
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_AcquireNextImageKHR(VkDevice, VkSwapchainKHR swapchain, uint64_t timeout,
                                                          VkSemaphore semaphore, VkFence fence, uint32_t* pImageIndex) {
  return acquire(reinterpret_cast<Swapchain*>(swapchain), timeout, semaphore, fence, pImageIndex);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_AcquireNextImage2KHR(VkDevice, const VkAcquireNextImageInfoKHR* pInfo,
                                                           uint32_t* pImageIndex) {
  return acquire(reinterpret_cast<Swapchain*>(pInfo->swapchain), pInfo->timeout, pInfo->semaphore, pInfo->fence,
                 pImageIndex);
}

// Errors outrank SUBOPTIMAL, which outranks SUCCESS.
static VkResult worse(VkResult a, VkResult b) {
  if (a < 0) return a;
  if (b < 0) return b;
  return a != VK_SUCCESS ? a : b;
}

static VkResult present_one(Queue* q, Swapchain* sc, uint32_t index, const VkPresentInfoKHR* info, bool waits) {
  VkResult r = VK_SUCCESS;
  if (sc->presenter) {
    VkExtent2D e;
    if (!sc->presenter->window_extent(&e))
      r = VK_ERROR_SURFACE_LOST_KHR;
    else if (!fits(e, sc->extent))
      r = VK_SUBOPTIMAL_KHR;  // shown clipped to the window; the next acquire is OUT_OF_DATE
  }
  if (index >= sc->images.size()) MOSAIC_FAIL(VK_ERROR_OUT_OF_DATE_KHR, "vkQueuePresentKHR: no image %u", index);
  Device* dev = sc->device;
  SwapImage& si = sc->images[index];
  QueueJob job;
  job.batches.resize(1);
  if (waits)
    for (uint32_t k = 0; k < info->waitSemaphoreCount; ++k)
      job.batches[0].waits.push_back({from_handle<Semaphore>(info->pWaitSemaphores[k]), 0});
  job.fence = si.ready;
  {
    std::lock_guard<std::mutex> lock(dev->sync_mutex);
    if (si.state != SwapImageState::Acquired)
      MOSAIC_FAIL(VK_ERROR_OUT_OF_DATE_KHR, "vkQueuePresentKHR: image %u was not acquired", index);
    if (sc->retired && r == VK_SUCCESS) r = VK_ERROR_OUT_OF_DATE_KHR;
    si.state = SwapImageState::Queued;
    si.ready->signaled = false;
    sc->queued.push_back(index);
  }
  q->push(std::move(job));
  return r;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_QueuePresentKHR(VkQueue queue, const VkPresentInfoKHR* pPresentInfo) {
  Queue* q = from_handle<Queue>(queue);
  VkResult overall = VK_SUCCESS;
  try {
    for (uint32_t i = 0; i < pPresentInfo->swapchainCount; ++i) {
      auto* sc = reinterpret_cast<Swapchain*>(pPresentInfo->pSwapchains[i]);
      // The first swapchain's job waits for the semaphores; later ones follow it on the queue.
      VkResult r = present_one(q, sc, pPresentInfo->pImageIndices[i], pPresentInfo, i == 0);
      if (pPresentInfo->pResults) pPresentInfo->pResults[i] = r;
      overall = worse(overall, r);
    }
  } catch (const std::bad_alloc&) {
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  return overall;
}
