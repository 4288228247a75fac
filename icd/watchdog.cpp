#include "icd/watchdog.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>

namespace mosaic {

namespace {

uint32_t watchdog_setting() {
  const char* v = std::getenv("MOSAIC_WATCHDOG_MS");
  if (!v) return 0;
  long n = std::strtol(v, nullptr, 10);
  return n > 0 && n <= 3600 * 1000 ? uint32_t(n) : 0;
}

void watch(Device* d) {
  const uint64_t limit_ns = uint64_t(d->watchdog_ms) * 1000000;
  // Checked four times per limit: a stuck command buffer is noticed within 1.25 N.
  const auto period = std::chrono::milliseconds(std::max<uint32_t>(1, d->watchdog_ms / 4));
  std::unique_lock<std::mutex> lock(d->watchdog_mutex);
  while (!d->watchdog_stop && !device_lost(d)) {
    d->watchdog_cv.wait_for(lock, period);
    const uint64_t now = watchdog_now_ns();
    for (uint32_t i = 0; i < d->queue_count; ++i) {
      uint64_t since = d->queues[i].running_since_ns.load(std::memory_order_relaxed);
      if (since && now > since && now - since > limit_ns) {
        lose_device(d, "a command buffer ran longer than MOSAIC_WATCHDOG_MS");
        break;
      }
    }
  }
}

}  // namespace

uint64_t watchdog_now_ns() {
  auto t = std::chrono::steady_clock::now().time_since_epoch();
  return uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(t).count()) | 1;
}

void start_watchdog(Device* d) {
  d->watchdog_ms = watchdog_setting();
  if (d->watchdog_ms) d->watchdog = std::thread([d] { watch(d); });
}

void stop_watchdog(Device* d) {
  {
    std::lock_guard<std::mutex> lock(d->watchdog_mutex);
    d->watchdog_stop = true;
  }
  d->watchdog_cv.notify_all();
  if (d->watchdog.joinable()) d->watchdog.join();
}

void lose_device(Device* d, const char* why) {
  if (d->lost.exchange(1)) return;
  if (debug_enabled()) debug_message("device lost: %s", why);
  {
    std::lock_guard<std::mutex> lock(d->sync_mutex);  // waiters re-check under it
  }
  d->sync_cv.notify_all();
}

}  // namespace mosaic
