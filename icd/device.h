// VkDevice and VkQueue. Each queue runs submitted work on its own worker thread;
// the application thread never waits for rendering unless it asks to.
#pragma once
#include <atomic>
#include <bitset>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "icd/device_address.h"
#include "icd/instance.h"
#include "raster/thread_pool.h"

namespace mosaic {

struct CommandBuffer;
struct Device;
struct Fence;
struct Semaphore;

struct SemaphoreOp {
  Semaphore* semaphore;
  uint64_t value;  // timeline value; ignored for binary semaphores
};

// One VkSubmitInfo(2): waits, then command buffers in order, then signals.
struct SubmitBatch {
  std::vector<SemaphoreOp> waits;
  std::vector<CommandBuffer*> command_buffers;
  std::vector<SemaphoreOp> signals;
};

struct QueueJob {
  std::vector<SubmitBatch> batches;
  Fence* fence = nullptr;
};

struct Queue : DispatchableObject {
  Queue() : DispatchableObject(VK_OBJECT_TYPE_QUEUE) {}
  Device* device = nullptr;
  uint32_t family = 0, index = 0;
  VkDeviceQueueCreateFlags flags = 0;

  std::mutex mutex;
  std::condition_variable work_cv;  // a job arrived, or stop
  std::condition_variable idle_cv;  // the queue became idle
  std::deque<QueueJob> jobs;
  bool busy = false;
  bool stop = false;
  uint64_t submissions = 0;  // executed jobs, for MOSAIC_STATS
  // Steady-clock nanoseconds when the command buffer now executing began; 0: none (the watchdog reads it).
  std::atomic<uint64_t> running_since_ns{0};
  std::thread worker;

  void start();
  void shut_down();
  void push(QueueJob&& job);
  void wait_idle();

 private:
  void run();
  void execute(QueueJob& job);
};

struct Device : DispatchableObject {
  Device() : DispatchableObject(VK_OBJECT_TYPE_DEVICE) {}
  PhysicalDevice* physical = nullptr;
  uint32_t api_version = VK_API_VERSION_1_0;
  std::bitset<kDeviceExtensionCount + 1> enabled_extensions;
  static constexpr uint32_t kMaxQueues = 2;
  Queue queues[kMaxQueues];
  uint32_t queue_count = 0;

  // Fences, semaphores and events: one lock and one condition for all, so that a
  // wait on any of several objects needs nothing more.
  std::mutex sync_mutex;
  std::condition_variable sync_cv;

  std::atomic<uint64_t> allocated_bytes{0};

  // The engine's workers (MOSAIC_THREADS), shared by the device's queues.
  std::unique_ptr<raster::ThreadPool> workers;  // device memory in use, against the heap size

  DeviceAddressRegistry addresses;  // bufferDeviceAddress: what physical pointers may reach

  // VK_EXT_robustness2's robustBufferAccess2 enabled: vertex attributes are
  // bounds-checked against the binding's range rounded down to its stride.
  bool robust_buffer_access2 = false;
  // VK_EXT_custom_border_color: samplers with a custom border colour that exist
  // now, against maxCustomBorderColorSamplers.
  std::atomic<uint32_t> custom_border_samplers{0};

  // Lost device (icd/watchdog.h): non-zero once lost, for good. Shaders poll
  // it through abi::Resources::cancel and stop at their next loop iteration.
  std::atomic<uint32_t> lost{0};
  uint32_t watchdog_ms = 0;  // MOSAIC_WATCHDOG_MS; 0: no watchdog thread
  std::thread watchdog;
  std::mutex watchdog_mutex;
  std::condition_variable watchdog_cv;
  bool watchdog_stop = false;

  // VK_EXT_private_data / Vulkan 1.3 private data: (slot, object handle) -> value.
  std::mutex private_mutex;
  std::map<std::pair<uint64_t, uint64_t>, uint64_t> private_data;
};

// Waits on the device's sync condition until pred() or the absolute deadline;
// returns pred()'s final value. `lock` holds device->sync_mutex.
template <class Pred>
bool wait_until(Device* d, std::unique_lock<std::mutex>& lock, uint64_t timeout_ns, Pred pred) {
  if (timeout_ns == UINT64_MAX) {
    d->sync_cv.wait(lock, pred);
    return true;
  }
  // Clamped so that the deadline cannot overflow the clock.
  constexpr uint64_t kYear = 365ull * 24 * 3600 * 1000000000ull;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout_ns < kYear ? timeout_ns : kYear);
  return d->sync_cv.wait_until(lock, deadline, pred);
}

// Creates a non-dispatchable object with the call's or the device's callbacks.
template <class T>
VkResult create_object(VkDevice device, const VkAllocationCallbacks* pAllocator, T** out) {
  Device* dev = reinterpret_cast<Device*>(device);
  const VkAllocationCallbacks* alloc = choose_allocator(pAllocator, dev->allocator);
  T* obj = host_new<T>(alloc, VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!obj) MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "out of host memory creating an object");
  obj->allocator = alloc;
  *out = obj;
  return VK_SUCCESS;
}

template <class T>
void destroy_object(T* obj, const VkAllocationCallbacks* pAllocator) {
  if (obj) host_delete(choose_allocator(pAllocator, obj->allocator), obj);
}

}  // namespace mosaic
