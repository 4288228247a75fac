// The watchdog and lost devices (Vulkan spec "Lost Device"). With
// MOSAIC_WATCHDOG_MS=N (read at vkCreateDevice; off by default) a thread per
// device checks the queues' workers: a command buffer that has run longer
// than N ms makes the device lost. Shaders poll Device::lost at every loop
// iteration and stop, the worker skips the rest of its work but still signals
// semaphores and fences, and every wait returns VK_ERROR_DEVICE_LOST instead
// of hanging. Objects can still be destroyed.
#pragma once
#include "icd/device.h"

namespace mosaic {

// Starts the thread when the setting asks for one. Throws what std::thread throws.
void start_watchdog(Device* d);
// Joins the thread (after the queues are shut down: a job stuck in a shader needs it).
void stop_watchdog(Device* d);
// Marks the device lost (idempotent) and wakes every waiter; `why` goes to MOSAIC_DEBUG.
void lose_device(Device* d, const char* why);
inline bool device_lost(const Device* d) { return d->lost.load(std::memory_order_relaxed) != 0; }
// Steady-clock nanoseconds, never 0 (0 means "not running").
uint64_t watchdog_now_ns();

}  // namespace mosaic
