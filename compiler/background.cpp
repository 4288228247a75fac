#include "compiler/background.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <pthread.h>
#include <sched.h>
#include <thread>
#include <vector>

namespace mosaic {
namespace {

class Workers {
 public:
  explicit Workers(size_t limit) : limit_(limit) {}
  ~Workers() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  // One worker waiting, so that the first work does not wait for a thread to start.
  void start() {
    std::lock_guard<std::mutex> lock(mu_);
    if (threads_.empty()) threads_.emplace_back([this] { loop(); });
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
    // Batch scheduling: a worker that wakes up does not preempt the thread
    // that queued its work (vkCreate*Pipelines, a draw): it takes an idle
    // core, or its turn at the same priority. Real-time threads (inherited)
    // are left as they are.
    int policy = 0;
    sched_param param{};
    if (pthread_getschedparam(pthread_self(), &policy, &param) == 0 && policy == SCHED_OTHER)
      pthread_setschedparam(pthread_self(), SCHED_BATCH, &param);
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
  size_t idle_ = 0;
  bool stop_ = false;
};


Workers& background_workers() {
  // A new worker while all are busy, up to the limit. Joined by its
  // destructor: at exit, or when the ICD is unloaded.
  static Workers workers(std::clamp<size_t>(std::thread::hardware_concurrency(), 2, 4));
  return workers;
}

Workers& ahead_workers() {
  static Workers workers(1);
  return workers;
}

}  // namespace

void run_in_background(std::function<void()> work) { background_workers().add(std::move(work)); }

void start_background() {
  background_workers().start();
  ahead_workers().start();
}

void run_ahead(std::function<void()> work) { ahead_workers().add(std::move(work)); }

void run_together(std::span<const std::function<void()>> work) {
  if (work.empty()) return;
  // Outlives this call: a worker may reach its offer after everything is done.
  struct State {
    std::mutex mu;
    std::condition_variable cv;
    std::vector<char> taken;
    size_t running = 0;  // offers that workers took and have not finished
  };
  auto state = std::make_shared<State>();
  state->taken.assign(work.size(), 0);
  for (size_t k = 1; k < work.size(); ++k)
    run_in_background([state, k, w = &work[k]] {
      {
        std::lock_guard<std::mutex> lock(state->mu);
        if (state->taken[k]) return;  // done by the caller: `w` may be gone
        state->taken[k] = 1;
        ++state->running;
      }
      (*w)();
      std::lock_guard<std::mutex> lock(state->mu);
      if (--state->running == 0) state->cv.notify_all();
    });
  work[0]();
  for (size_t k = 1; k < work.size(); ++k) {
    {
      std::lock_guard<std::mutex> lock(state->mu);
      if (state->taken[k]) continue;
      state->taken[k] = 1;
    }
    work[k]();
  }
  std::unique_lock<std::mutex> lock(state->mu);
  state->cv.wait(lock, [&] { return state->running == 0; });
}

}  // namespace mosaic
