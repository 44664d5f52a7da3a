// A fixed pool of threads that splits a range of work items by a fixed partition: Herd's one pool.
// Whoever owns a run (a training run, a tool) creates one and hands it by reference to the env and
// to PPO; one run() at a time (a run inside a run of the same pool is refused).
//
// run(n, fn) calls fn(part, begin, end) once per part p of the contiguous partition
//   [p n / P, (p + 1) n / P),  p = 0 .. P - 1  (P = size(): the caller is part 0, workers 1 .. P - 1)
// and returns when every part is done. Items never share scratch across parts (fn gets the part index
// to pick its own workspace), and an item's work does not depend on which part runs it, so results do
// not depend on the thread count. No heap allocation in run (the callable is passed by reference
// through a function pointer; workers wait on a condition variable), so a step can use it after warm-up.
// An exception thrown by fn in any part is rethrown by run after all parts finished (the first one,
// in part order).
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace base {

class ThreadPool {
 public:
  // threads >= 1 (std::invalid_argument otherwise): threads - 1 workers are started; the caller of
  // run works as part 0
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return nparts_; }

  // the fixed partition: part p of n items is [begin(n, p), begin(n, p + 1))
  static int part_begin(int n, int parts, int p) {
    return static_cast<int>(static_cast<std::int64_t>(n) * p / parts);
  }

  // fn(part, begin, end) for every part (parts with begin == end are skipped); blocks until done.
  // Throws std::logic_error when called while a run of this pool is in progress (from inside a part).
  template <class F>
  void run(int n, F& fn) {
    run_erased(n, &call<F>, &fn);
  }

 private:
  using Erased = void (*)(void*, int, int, int);
  template <class F>
  static void call(void* f, int part, int begin, int end) {
    (*static_cast<F*>(f))(part, begin, end);
  }
  void run_erased(int n, Erased fn, void* ctx);
  void run_part(int part);
  void worker(int part);

  int nparts_ = 1;
  std::vector<std::thread> threads_;
  std::vector<std::exception_ptr> errors_;  // one per part, reserved in the constructor
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  std::uint64_t generation_ = 0;  // incremented by each run
  int pending_ = 0;               // worker parts not finished in this generation
  bool stop_ = false;
  std::atomic<bool> running_{false};  // a run is in progress
  // the current job
  int n_ = 0;
  Erased fn_ = nullptr;
  void* ctx_ = nullptr;
};

}  // namespace base
