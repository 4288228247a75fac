#include "raster/thread_pool.h"

namespace mosaic::raster {

ThreadPool::ThreadPool(unsigned participants) : participants_(participants ? participants : 1) {
  threads_.reserve(participants_ - 1);
  for (unsigned w = 1; w < participants_; ++w) threads_.emplace_back([this, w] { worker_main(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void ThreadPool::drain(unsigned worker) {
  for (;;) {
    uint64_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= count_) return;
    (*task_)(i, worker);
  }
}

void ThreadPool::worker_main(unsigned worker) {
  uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    lock.unlock();
    drain(worker);
    lock.lock();
    if (--busy_ == 0) done_cv_.notify_all();
  }
}

void ThreadPool::parallel_for(uint64_t count, const std::function<void(uint64_t, unsigned)>& task) {
  if (count == 0) return;
  std::lock_guard<std::mutex> submit(submit_mutex_);
  if (participants_ == 1 || count == 1) {
    for (uint64_t i = 0; i < count; ++i) task(i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    busy_ = participants_ - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  drain(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [&] { return busy_ == 0; });
  task_ = nullptr;
}

}  // namespace mosaic::raster
