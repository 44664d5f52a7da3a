// PPO's work cut into a fixed number of chunks run on a base::ThreadPool: chunk k's range and its result
// do not depend on the thread that runs it, so PPO's results depend on the chunk count alone.
#pragma once
#include <algorithm>

#include "base/thread_pool.h"

namespace rl {

struct Parts {
  base::ThreadPool* pool = nullptr;  // nullptr: every chunk on the caller, in turn
  int count = 1;                     // chunks, >= 1 (ppo.num_chunks): the results depend on it
  int threads = 0;                   // threads that run them (ppo.num_threads): 1 the caller alone,
                                     // 0 (or more than the pool has) every thread of the pool

  // the threads a run uses
  int used_threads() const {
    if (pool == nullptr) return 1;
    const int t = threads > 0 ? std::min(threads, pool->size()) : pool->size();
    return std::min(t, count);
  }

  // f(chunk, count) for chunk = 0 .. count - 1; each of used_threads() threads takes a contiguous
  // range of chunks; returns when all are done; no allocation
  template <class F>
  void run(F& f) const {
    const int t = used_threads();
    if (t <= 1) {
      for (int k = 0; k < count; ++k) f(k, count);
      return;
    }
    // t items on a pool of at least t threads: one item per thread, each item a range of chunks
    auto items = [&f, t, this](int, int begin, int end) {
      for (int s = begin; s < end; ++s)
        for (int k = base::ThreadPool::part_begin(count, t, s); k < base::ThreadPool::part_begin(count, t, s + 1); ++k)
          f(k, count);
    };
    pool->run(t, items);
  }
};

// [begin, end) of chunk k when n items are cut into `parts` nearly equal ranges (the pool's partition)
inline void split_range(int n, int part, int parts, int& begin, int& end) {
  begin = base::ThreadPool::part_begin(n, parts, part);
  end = base::ThreadPool::part_begin(n, parts, part + 1);
}

}  // namespace rl
