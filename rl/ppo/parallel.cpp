// The fork-join pool: one generation counter wakes the workers, a pending count joins them.
#include "rl/ppo/parallel.h"

#include <stdexcept>
#include <string>

namespace rl {

ThreadPool& ThreadPool::instance() {
  static ThreadPool pool;
  return pool;
}

ThreadPool::~ThreadPool() { stop_workers(); }

void ThreadPool::stop_workers() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
  workers_.clear();
  stop_ = false;
}

void ThreadPool::set_threads(int n) {
  if (n < 1) throw std::invalid_argument("rl::ThreadPool: " + std::to_string(n) + " threads, must be >= 1");
  if (n == threads()) return;
  stop_workers();
  // workers start from the current generation, so none can miss the first run
  for (int part = 1; part < n; ++part) workers_.emplace_back(&ThreadPool::worker, this, part, generation_);
}

void ThreadPool::run_erased(void (*fn)(void*, int, int), void* ctx) {
  const int parts = threads();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    fn_ = fn;
    ctx_ = ctx;
    parts_ = parts;
    pending_ = parts - 1;
    ++generation_;
  }
  start_.notify_all();
  fn(ctx, 0, parts);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
}

void ThreadPool::worker(int part, uint64_t seen) {
  for (;;) {
    void (*fn)(void*, int, int);
    void* ctx;
    int parts;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      fn = fn_;
      ctx = ctx_;
      parts = parts_;
    }
    fn(ctx, part, parts);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace rl
