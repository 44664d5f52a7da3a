// A small fork-join pool for the matrix products of PPO: the caller is part 0, workers sleep between jobs.
#pragma once
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace rl {

// run(f) calls f(part, parts) for part = 0 .. parts - 1 on parts threads (the caller takes part 0)
// and returns when all have finished. No allocation per run; workers block on a condition variable
// (they do not spin, so they leave the cores to the simulator between products).
class ThreadPool {
 public:
  static ThreadPool& instance();  // the process-wide pool used by rl::Mlp
  ~ThreadPool();

  // n >= 1 threads in all (n - 1 workers); not to be called while a run is in progress
  void set_threads(int n);
  int threads() const { return int(workers_.size()) + 1; }

  template <class F>
  void run(F& f) {
    if (workers_.empty()) {
      f(0, 1);
      return;
    }
    run_erased(&call<F>, &f);
  }

 private:
  template <class F>
  static void call(void* ctx, int part, int parts) {
    (*static_cast<F*>(ctx))(part, parts);
  }
  void run_erased(void (*fn)(void*, int, int), void* ctx);
  void worker(int part, uint64_t seen);
  void stop_workers();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  uint64_t generation_ = 0;
  int pending_ = 0;
  int parts_ = 1;
  bool stop_ = false;
  void (*fn_)(void*, int, int) = nullptr;
  void* ctx_ = nullptr;
};

// [begin, end) of part k when n items are cut into parts nearly equal ranges
inline void split_range(int n, int part, int parts, int& begin, int& end) {
  begin = int(int64_t(n) * part / parts);
  end = int(int64_t(n) * (part + 1) / parts);
}

}  // namespace rl
