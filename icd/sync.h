// Fences, semaphores (binary and timeline) and events. Their state is guarded by
// the owning device's sync_mutex; every change notifies device->sync_cv.
#pragma once
#include "icd/device.h"

namespace mosaic {

struct Fence : Object {
  Fence() : Object(VK_OBJECT_TYPE_FENCE) {}
  bool signaled = false;
};

struct Semaphore : Object {
  Semaphore() : Object(VK_OBJECT_TYPE_SEMAPHORE) {}
  VkSemaphoreType type = VK_SEMAPHORE_TYPE_BINARY;
  uint64_t value = 0;  // binary: 0 unsignalled, 1 signalled
};

struct Event : Object {
  Event() : Object(VK_OBJECT_TYPE_EVENT) {}
  bool set = false;
};

// Called by queue workers; each takes the device's sync lock itself.
void signal_fence(Device* d, Fence* f);
void signal_semaphore(Device* d, const SemaphoreOp& op);
void wait_semaphore(Device* d, const SemaphoreOp& op);  // blocks until satisfied
void set_event(Device* d, Event* e, bool set);
void wait_event(Device* d, Event* e);

}  // namespace mosaic
