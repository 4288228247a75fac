// VkSwapchainKHR: images owned by the swapchain, and a presentation thread that
// shows presented images in the order and at the pace of the present mode.
// Image states and the request queue are guarded by the device's sync_mutex and
// announced on its sync_cv, like fences and semaphores (icd/sync.h), so that
// acquire, present and the presentation thread need no lock of their own.
#pragma once
#include <chrono>
#include <deque>
#include <thread>
#include <vector>

#include "icd/resource.h"
#include "icd/sync.h"
#include "icd/wsi.h"

namespace mosaic {

enum class SwapImageState : uint8_t {
  Available,  // the application may acquire it
  Acquired,   // the application owns it
  Queued,     // presented: waiting for its semaphores, the refresh, or on screen now
};

struct SwapImage {
  Image* image = nullptr;
  Fence* ready = nullptr;  // signalled by the queue once the present's waits are done
  SwapImageState state = SwapImageState::Available;
  uint64_t released = 0;  // when it last became available: acquire hands out the oldest
};

struct Swapchain : Object {
  Swapchain() : Object(VK_OBJECT_TYPE_SWAPCHAIN_KHR) {}
  Device* device = nullptr;
  Surface* surface = nullptr;
  VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent = {};
  std::vector<SwapImage> images;
  std::unique_ptr<Presenter> presenter;  // null for headless surfaces

  // Guarded by device->sync_mutex.
  std::deque<uint32_t> queued;  // presented image indices, oldest first
  bool retired = false;         // replaced by a newer swapchain (oldSwapchain)
  bool stop = false;            // being destroyed: drain the queue, then end
  uint64_t release_count = 0;
  uint64_t shown = 0;           // images put on screen
  std::chrono::steady_clock::time_point next_refresh{};

  std::thread thread;
  void run();  // the presentation thread
};

}  // namespace mosaic
