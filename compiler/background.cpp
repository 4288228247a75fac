#include "compiler/background.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <pthread.h>
#include <sched.h>
#include <thread>
#include <vector>

namespace mosaic {
namespace {

class Workers {
 public:
  // At most `limit` threads; `batch`: they run under SCHED_BATCH.
  Workers(size_t limit, bool batch) : limit_(limit), batch_(batch) {}
  ~Workers() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  void add(std::function<void()> work) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      queue_.push_back(std::move(work));
      // A new worker while all are busy, up to the limit.
      if (idle_ == 0 && threads_.size() < limit_) threads_.emplace_back([this] { loop(); });
    }
    cv_.notify_one();
  }

 private:
  void loop() {
    if (batch_) {
      // A compile that wakes up does not preempt the thread that queued it
      // (vkCreate*Pipelines returning): it takes an idle core, or its turn.
      sched_param param{};
      pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
    }
    std::unique_lock<std::mutex> lock(mu_);
    for (;;) {
      ++idle_;
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      --idle_;
      if (queue_.empty()) return;  // stopping, and nothing left
      std::function<void()> work = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      work();
      lock.lock();
    }
  }

  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;
  std::vector<std::thread> threads_;
  const size_t limit_;
  const bool batch_;
  size_t idle_ = 0;
  bool stop_ = false;
};

}  // namespace

void run_in_background(std::function<void()> work) {
  // A new worker while all are busy, up to the limit. Joined by its
  // destructor: at exit, or when the ICD is unloaded.
  static Workers workers(std::clamp<size_t>(std::thread::hardware_concurrency(), 2, 4), false);
  workers.add(std::move(work));
}

void run_ahead(std::function<void()> work) {
  static Workers workers(1, true);
  workers.add(std::move(work));
}

}  // namespace mosaic
