// Queue workers and vkQueueSubmit(2). A submission becomes a QueueJob that the
// queue's own thread executes in order; the call returns at once.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>

#include "icd/command_buffer.h"
#include "icd/sync.h"
#include "icd/watchdog.h"

using namespace mosaic;

namespace mosaic {

void Queue::start() { worker = std::thread([this] { run(); }); }

void Queue::shut_down() {
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;
  }
  work_cv.notify_all();
  if (worker.joinable()) worker.join();
}

void Queue::push(QueueJob&& job) {
  {
    std::lock_guard<std::mutex> lock(mutex);
    jobs.push_back(std::move(job));
  }
  work_cv.notify_one();
}

void Queue::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex);
  idle_cv.wait(lock, [&] { return jobs.empty() && !busy; });
}

void Queue::run() {
  std::unique_lock<std::mutex> lock(mutex);
  for (;;) {
    work_cv.wait(lock, [&] { return stop || !jobs.empty(); });
    if (jobs.empty()) return;  // stop requested and nothing left to do
    QueueJob job = std::move(jobs.front());
    jobs.pop_front();
    busy = true;
    lock.unlock();
    execute(job);
    lock.lock();
    busy = false;
    if (jobs.empty()) idle_cv.notify_all();
  }
}

// MOSAIC_STATS=1 prints to stderr; any other value but 0 names a file that
// each submission's line is appended to (tests read it back).
static const char* stats_setting() {
  static const char* v = [] {
    const char* e = std::getenv("MOSAIC_STATS");
    return e && std::strcmp(e, "0") != 0 && *e ? e : nullptr;
  }();
  return v;
}

// What the engine did and skipped for one submission (DESIGN §5).
static void print_stats(const Queue* q, uint64_t n, const raster::RenderStats& s) {
  static std::mutex file_mutex;
  const char* where = stats_setting();
  const bool to_stderr = std::strcmp(where, "1") == 0;
  std::unique_lock<std::mutex> lock(file_mutex, std::defer_lock);
  FILE* f = stderr;
  if (!to_stderr) {
    lock.lock();
    f = std::fopen(where, "a");
    if (!f) return;
  }
  std::fprintf(f,
               "mosaic-stats queue %u submission %llu: primitives in %llu culled %llu clipped %llu | "
               "tiles touched %llu skipped %llu | quads rasterized %llu early-killed %llu shaded %llu | "
               "blocks depth-rejected %llu | vertices shaded %llu | tile loads %llu stores %llu | "
               "prims overwritten %llu | quads fused %llu | vertices fused %llu | front end %.3f ms back end %.3f ms\n",
               q->index, (unsigned long long)n, (unsigned long long)s.primitives_in,
               (unsigned long long)s.primitives_culled, (unsigned long long)s.primitives_clipped,
               (unsigned long long)s.tiles_touched, (unsigned long long)s.tiles_skipped,
               (unsigned long long)s.quads_rasterized, (unsigned long long)s.quads_early_killed,
               (unsigned long long)s.quads_shaded, (unsigned long long)s.blocks_depth_rejected,
               (unsigned long long)s.vertices_shaded, (unsigned long long)s.tile_loads,
               (unsigned long long)s.tile_stores, (unsigned long long)s.prims_overwritten, (unsigned long long)s.quads_fused,
               (unsigned long long)s.vertices_fused, s.front_end_ms,
               s.back_end_ms);
  if (!to_stderr) std::fclose(f);
}

void Queue::execute(QueueJob& job) {
  raster::RenderStats stats;
  for (SubmitBatch& b : job.batches) {
    for (const SemaphoreOp& w : b.waits) wait_semaphore(device, w);
    // A lost device runs nothing more, but signals, so that no waiter hangs.
    for (CommandBuffer* cb : b.command_buffers) {
      if (device_lost(device)) break;
      running_since_ns.store(watchdog_now_ns(), std::memory_order_relaxed);
      execute_command_buffer(this, cb, &stats);
      running_since_ns.store(0, std::memory_order_relaxed);
    }
    for (const SemaphoreOp& s : b.signals) signal_semaphore(device, s);
  }
  if (stats_setting()) print_stats(this, ++submissions, stats);
  if (job.fence) signal_fence(device, job.fence);
}

}  // namespace mosaic

static uint64_t timeline_value(const VkTimelineSemaphoreSubmitInfo* t, bool wait, uint32_t i) {
  if (!t) return 0;
  if (wait) return i < t->waitSemaphoreValueCount ? t->pWaitSemaphoreValues[i] : 0;
  return i < t->signalSemaphoreValueCount ? t->pSignalSemaphoreValues[i] : 0;
}

// Both submit forms fill a QueueJob batch by batch, then hand it to the worker.
template <class Fill>
static VkResult submit(VkQueue queue, uint32_t count, VkFence fence, Fill fill) {
  Queue* q = from_handle<Queue>(queue);
  if (device_lost(q->device)) MOSAIC_FAIL(VK_ERROR_DEVICE_LOST, "vkQueueSubmit: the device is lost");
  QueueJob job;
  try {
    job.batches.resize(count);
    for (uint32_t i = 0; i < count; ++i) fill(i, job.batches[i]);
    job.fence = from_handle<Fence>(fence);
    for (auto& b : job.batches)
      for (CommandBuffer* cb : b.command_buffers) command_buffer_submitted(cb);
    q->push(std::move(job));
  } catch (const std::bad_alloc&) {
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_QueueSubmit(VkQueue queue, uint32_t count, const VkSubmitInfo* pSubmits,
                                                  VkFence fence) {
  return submit(queue, count, fence, [&](uint32_t i, SubmitBatch& b) {
    const VkSubmitInfo& s = pSubmits[i];
    auto* tl = find_in_chain<VkTimelineSemaphoreSubmitInfo>(s.pNext, VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO);
    for (uint32_t k = 0; k < s.waitSemaphoreCount; ++k)
      b.waits.push_back({from_handle<Semaphore>(s.pWaitSemaphores[k]), timeline_value(tl, true, k)});
    for (uint32_t k = 0; k < s.commandBufferCount; ++k)
      b.command_buffers.push_back(from_handle<CommandBuffer>(s.pCommandBuffers[k]));
    for (uint32_t k = 0; k < s.signalSemaphoreCount; ++k)
      b.signals.push_back({from_handle<Semaphore>(s.pSignalSemaphores[k]), timeline_value(tl, false, k)});
  });
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_QueueSubmit2(VkQueue queue, uint32_t count, const VkSubmitInfo2* pSubmits,
                                                   VkFence fence) {
  return submit(queue, count, fence, [&](uint32_t i, SubmitBatch& b) {
    const VkSubmitInfo2& s = pSubmits[i];
    for (uint32_t k = 0; k < s.waitSemaphoreInfoCount; ++k)
      b.waits.push_back({from_handle<Semaphore>(s.pWaitSemaphoreInfos[k].semaphore), s.pWaitSemaphoreInfos[k].value});
    for (uint32_t k = 0; k < s.commandBufferInfoCount; ++k)
      b.command_buffers.push_back(from_handle<CommandBuffer>(s.pCommandBufferInfos[k].commandBuffer));
    for (uint32_t k = 0; k < s.signalSemaphoreInfoCount; ++k)
      b.signals.push_back(
          {from_handle<Semaphore>(s.pSignalSemaphoreInfos[k].semaphore), s.pSignalSemaphoreInfos[k].value});
  });
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_QueueWaitIdle(VkQueue queue) {
  Queue* q = from_handle<Queue>(queue);
  q->wait_idle();
  return device_lost(q->device) ? VK_ERROR_DEVICE_LOST : VK_SUCCESS;
}

// No queue family reports VK_QUEUE_SPARSE_BINDING_BIT and sparseBinding is
// not a feature, so no sparse resource can exist and no bind can be valid;
// what remains of a batch is its semaphore waits and signals and the fence,
// which order like an empty vkQueueSubmit.
VKAPI_ATTR VkResult VKAPI_CALL mosaic_QueueBindSparse(VkQueue queue, uint32_t count, const VkBindSparseInfo* pInfos,
                                                      VkFence fence) {
  return submit(queue, count, fence, [&](uint32_t i, SubmitBatch& b) {
    const VkBindSparseInfo& s = pInfos[i];
    if ((s.bufferBindCount || s.imageOpaqueBindCount || s.imageBindCount) && debug_enabled())
      debug_message("vkQueueBindSparse: sparse binding is not supported; the binds of batch %u are ignored", i);
    auto* tl = find_in_chain<VkTimelineSemaphoreSubmitInfo>(s.pNext, VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO);
    for (uint32_t k = 0; k < s.waitSemaphoreCount; ++k)
      b.waits.push_back({from_handle<Semaphore>(s.pWaitSemaphores[k]), timeline_value(tl, true, k)});
    for (uint32_t k = 0; k < s.signalSemaphoreCount; ++k)
      b.signals.push_back({from_handle<Semaphore>(s.pSignalSemaphores[k]), timeline_value(tl, false, k)});
  });
}
