#include "base/thread_pool.h"

#include <stdexcept>
#include <string>

namespace base {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1) throw std::invalid_argument("ThreadPool: threads must be >= 1, got " + std::to_string(threads));
  nparts_ = threads;
  errors_.resize(threads);
  threads_.reserve(threads - 1);
  for (int p = 1; p < threads; ++p) threads_.emplace_back([this, p] { worker(p); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ThreadPool::run_part(int part) {
  const int b = part_begin(n_, nparts_, part), e = part_begin(n_, nparts_, part + 1);
  if (b == e) return;
  try {
    fn_(ctx_, part, b, e);
  } catch (...) {
    errors_[part] = std::current_exception();
  }
}

void ThreadPool::worker(int part) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    run_part(part);
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (--pending_ == 0) done_cv_.notify_one();
    }
  }
}

void ThreadPool::run_erased(int n, Erased fn, void* ctx) {
  if (n < 0) throw std::invalid_argument("ThreadPool::run: n must be >= 0, got " + std::to_string(n));
  if (running_.exchange(true)) throw std::logic_error("ThreadPool::run: called inside a run of the same pool");
  for (std::exception_ptr& e : errors_) e = nullptr;
  {
    std::lock_guard<std::mutex> lock(mu_);
    n_ = n;
    fn_ = fn;
    ctx_ = ctx;
    pending_ = nparts_ - 1;
    ++generation_;
  }
  start_cv_.notify_all();
  run_part(0);
  {
    std::unique_lock<std::mutex> lock(mu_);
    done_cv_.wait(lock, [&] { return pending_ == 0; });
  }
  running_ = false;
  for (std::exception_ptr& e : errors_)
    if (e) std::rethrow_exception(e);
}

}  // namespace base
