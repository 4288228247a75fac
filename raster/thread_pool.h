// The engine's worker threads (DESIGN §2): one pool per device, MOSAIC_THREADS
// participants in all. The thread that calls parallel_for works too, so a pool
// of 1 runs everything on the caller.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mosaic::raster {

class ThreadPool {
 public:
  explicit ThreadPool(unsigned participants);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  unsigned size() const { return participants_; }

  // Calls task(index, worker) for every index in [0, count) and returns when all
  // are done. `worker` is in [0, size()) and names the participant, so that a
  // task can use per-worker scratch memory without locks. Indices are handed out
  // one at a time in increasing order. Calls from several threads are serialised.
  void parallel_for(uint64_t count, const std::function<void(uint64_t index, unsigned worker)>& task);

 private:
  void worker_main(unsigned worker);
  void drain(unsigned worker);

  unsigned participants_;
  std::vector<std::thread> threads_;
  std::mutex submit_mutex_;  // one parallel_for at a time

  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  uint64_t generation_ = 0;
  bool stop_ = false;
  const std::function<void(uint64_t, unsigned)>* task_ = nullptr;
  uint64_t count_ = 0;
  std::atomic<uint64_t> next_{0};
  unsigned busy_ = 0;  // helpers still working on the current job
};

}  // namespace mosaic::raster
