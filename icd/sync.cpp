// Host-side synchronization entry points and the helpers the queue workers use.
#include "icd/sync.h"

#include "icd/watchdog.h"

using namespace mosaic;

namespace mosaic {

void signal_fence(Device* d, Fence* f) {
  std::lock_guard<std::mutex> lock(d->sync_mutex);
  f->signaled = true;
  d->sync_cv.notify_all();
}

void signal_semaphore(Device* d, const SemaphoreOp& op) {
  std::lock_guard<std::mutex> lock(d->sync_mutex);
  Semaphore* s = op.semaphore;
  if (s->type == VK_SEMAPHORE_TYPE_BINARY)
    s->value = 1;
  else if (op.value > s->value)
    s->value = op.value;
  d->sync_cv.notify_all();
}

void wait_semaphore(Device* d, const SemaphoreOp& op) {
  std::unique_lock<std::mutex> lock(d->sync_mutex);
  Semaphore* s = op.semaphore;
  if (s->type == VK_SEMAPHORE_TYPE_BINARY) {
    d->sync_cv.wait(lock, [&] { return s->value != 0 || device_lost(d); });
    s->value = 0;  // a binary wait consumes the signal
  } else {
    d->sync_cv.wait(lock, [&] { return s->value >= op.value || device_lost(d); });
  }
}

void set_event(Device* d, Event* e, bool set) {
  std::lock_guard<std::mutex> lock(d->sync_mutex);
  e->set = set;
  d->sync_cv.notify_all();
}

void wait_event(Device* d, Event* e) {
  std::unique_lock<std::mutex> lock(d->sync_mutex);
  d->sync_cv.wait(lock, [&] { return e->set || device_lost(d); });
}

}  // namespace mosaic

static Device* dev_of(VkDevice h) { return from_handle<Device>(h); }

// ---- Fences

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateFence(VkDevice device, const VkFenceCreateInfo* pCreateInfo,
                                                  const VkAllocationCallbacks* pAllocator, VkFence* pFence) {
  Fence* f;
  if (VkResult r = create_object(device, pAllocator, &f)) return r;
  f->signaled = pCreateInfo->flags & VK_FENCE_CREATE_SIGNALED_BIT;
  *pFence = to_handle<VkFence>(f);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyFence(VkDevice, VkFence fence, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Fence>(fence), pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_ResetFences(VkDevice device, uint32_t count, const VkFence* pFences) {
  Device* dev = dev_of(device);
  std::lock_guard<std::mutex> lock(dev->sync_mutex);
  for (uint32_t i = 0; i < count; ++i) from_handle<Fence>(pFences[i])->signaled = false;
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetFenceStatus(VkDevice device, VkFence fence) {
  Device* dev = dev_of(device);
  std::lock_guard<std::mutex> lock(dev->sync_mutex);
  if (device_lost(dev)) return VK_ERROR_DEVICE_LOST;
  return from_handle<Fence>(fence)->signaled ? VK_SUCCESS : VK_NOT_READY;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_WaitForFences(VkDevice device, uint32_t count, const VkFence* pFences,
                                                    VkBool32 waitAll, uint64_t timeout) {
  Device* dev = dev_of(device);
  std::unique_lock<std::mutex> lock(dev->sync_mutex);
  auto done = [&] {
    for (uint32_t i = 0; i < count; ++i) {
      bool s = from_handle<Fence>(pFences[i])->signaled;
      if (waitAll && !s) return false;
      if (!waitAll && s) return true;
    }
    return bool(waitAll);
  };
  bool ok = wait_until(dev, lock, timeout, [&] { return done() || device_lost(dev); });
  if (device_lost(dev)) return VK_ERROR_DEVICE_LOST;
  return ok ? VK_SUCCESS : VK_TIMEOUT;
}

// ---- Semaphores

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateSemaphore(VkDevice device, const VkSemaphoreCreateInfo* pCreateInfo,
                                                      const VkAllocationCallbacks* pAllocator,
                                                      VkSemaphore* pSemaphore) {
  Semaphore* s;
  if (VkResult r = create_object(device, pAllocator, &s)) return r;
  if (auto* t = find_in_chain<VkSemaphoreTypeCreateInfo>(pCreateInfo->pNext,
                                                         VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO)) {
    s->type = t->semaphoreType;
    if (s->type == VK_SEMAPHORE_TYPE_TIMELINE) s->value = t->initialValue;
  }
  *pSemaphore = to_handle<VkSemaphore>(s);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroySemaphore(VkDevice, VkSemaphore semaphore,
                                                   const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Semaphore>(semaphore), pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetSemaphoreCounterValue(VkDevice device, VkSemaphore semaphore,
                                                               uint64_t* pValue) {
  Device* dev = dev_of(device);
  std::lock_guard<std::mutex> lock(dev->sync_mutex);
  *pValue = from_handle<Semaphore>(semaphore)->value;
  return device_lost(dev) ? VK_ERROR_DEVICE_LOST : VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_SignalSemaphore(VkDevice device, const VkSemaphoreSignalInfo* pInfo) {
  signal_semaphore(dev_of(device), {from_handle<Semaphore>(pInfo->semaphore), pInfo->value});
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_WaitSemaphores(VkDevice device, const VkSemaphoreWaitInfo* pInfo,
                                                     uint64_t timeout) {
  Device* dev = dev_of(device);
  std::unique_lock<std::mutex> lock(dev->sync_mutex);
  bool any = pInfo->flags & VK_SEMAPHORE_WAIT_ANY_BIT;
  auto done = [&] {
    for (uint32_t i = 0; i < pInfo->semaphoreCount; ++i) {
      bool s = from_handle<Semaphore>(pInfo->pSemaphores[i])->value >= pInfo->pValues[i];
      if (!any && !s) return false;
      if (any && s) return true;
    }
    return !any;
  };
  bool ok = wait_until(dev, lock, timeout, [&] { return done() || device_lost(dev); });
  if (device_lost(dev)) return VK_ERROR_DEVICE_LOST;
  return ok ? VK_SUCCESS : VK_TIMEOUT;
}

// ---- Events

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateEvent(VkDevice device, const VkEventCreateInfo*,
                                                  const VkAllocationCallbacks* pAllocator, VkEvent* pEvent) {
  Event* e;
  if (VkResult r = create_object(device, pAllocator, &e)) return r;
  *pEvent = to_handle<VkEvent>(e);
  return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL mosaic_DestroyEvent(VkDevice, VkEvent event, const VkAllocationCallbacks* pAllocator) {
  destroy_object(from_handle<Event>(event), pAllocator);
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_GetEventStatus(VkDevice device, VkEvent event) {
  Device* dev = dev_of(device);
  std::lock_guard<std::mutex> lock(dev->sync_mutex);
  return from_handle<Event>(event)->set ? VK_EVENT_SET : VK_EVENT_RESET;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_SetEvent(VkDevice device, VkEvent event) {
  set_event(dev_of(device), from_handle<Event>(event), true);
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_ResetEvent(VkDevice device, VkEvent event) {
  set_event(dev_of(device), from_handle<Event>(event), false);
  return VK_SUCCESS;
}
