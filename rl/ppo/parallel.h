// PPO's work cut into a fixed number of parts on a base::ThreadPool: part k's range and its result do
// not depend on the thread that runs it, so PPO's results depend on the part count alone.
#pragma once
#include "base/thread_pool.h"

namespace rl {

struct Parts {
  base::ThreadPool* pool = nullptr;  // nullptr: every part on the caller, in turn
  int count = 1;                     // >= 1 (ppo.num_threads)

  // f(part, count) for part = 0 .. count - 1, one pool item each; returns when all are done. With
  // at least count threads each part has a thread of its own; no allocation.
  template <class F>
  void run(F& f) const {
    auto items = [&f, this](int, int begin, int end) {
      for (int k = begin; k < end; ++k) f(k, count);
    };
    if (pool == nullptr || count == 1)
      items(0, 0, count);
    else
      pool->run(count, items);
  }
};

// [begin, end) of part k when n items are cut into parts nearly equal ranges (the pool's partition)
inline void split_range(int n, int part, int parts, int& begin, int& end) {
  begin = base::ThreadPool::part_begin(n, parts, part);
  end = base::ThreadPool::part_begin(n, parts, part + 1);
}

}  // namespace rl
