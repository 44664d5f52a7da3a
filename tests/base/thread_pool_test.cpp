// The thread pool: a fixed contiguous partition, every item once, results independent of the thread
// count, exceptions rethrown, a run inside a run refused, and no heap allocation in run (counted by a
// replaced operator new).
#include "base/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// every allocation of this test executable is counted
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

// a chaotic per-item computation using the part's scratch (a logistic map seeded by the item)
float item_value(int item, std::vector<float>& scratch) {
  scratch[0] = 0.1f + 0.8f * static_cast<float>(item % 97) / 97.0f;
  for (int k = 0; k < 200; ++k) scratch[0] = 3.9f * scratch[0] * (1.0f - scratch[0]);
  return scratch[0];
}

std::vector<float> run_items(base::ThreadPool& pool, int n) {
  std::vector<float> out(n, -1.0f);
  std::vector<std::vector<float>> scratch(pool.size(), std::vector<float>(1));
  auto fn = [&](int part, int b, int e) {
    for (int i = b; i < e; ++i) out[i] = item_value(i, scratch[part]);
  };
  pool.run(n, fn);
  return out;
}

}  // namespace

TEST(ThreadPool, FixedPartitionCoversEveryItemOnce) {
  for (int threads : {1, 2, 3}) {
    base::ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    for (int n : {0, 1, 2, 5, 1000, 1024}) {
      std::vector<std::atomic<int>> hits(n);
      std::vector<int> part_of(n, -1);
      auto fn = [&](int part, int b, int e) {
        EXPECT_EQ(b, base::ThreadPool::part_begin(n, threads, part));
        EXPECT_EQ(e, base::ThreadPool::part_begin(n, threads, part + 1));
        for (int i = b; i < e; ++i) hits[i]++, part_of[i] = part;
      };
      pool.run(n, fn);
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[i].load(), 1) << "n " << n << " item " << i;
      // contiguous, ordered parts
      for (int i = 1; i < n; ++i) EXPECT_LE(part_of[i - 1], part_of[i]);
    }
  }
}

TEST(ThreadPool, ResultsDoNotDependOnTheThreadCount) {
  base::ThreadPool p1(1), p2(2), p3(3);
  for (int n : {1, 7, 1000}) {
    std::vector<float> a = run_items(p1, n), b = run_items(p2, n), c = run_items(p3, n);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), n * sizeof(float)), 0) << n;
    EXPECT_EQ(std::memcmp(a.data(), c.data(), n * sizeof(float)), 0) << n;
    for (float x : a) EXPECT_TRUE(x > 0.0f && x < 1.0f);
  }
}

TEST(ThreadPool, RunDoesNotAllocate) {
  base::ThreadPool pool(2);
  std::vector<float> out(512);
  std::vector<std::vector<float>> scratch(2, std::vector<float>(1));
  auto fn = [&](int part, int b, int e) {
    for (int i = b; i < e; ++i) out[i] = item_value(i, scratch[part]);
  };
  pool.run(512, fn);  // warm-up
  const long before = g_allocations.load();
  for (int k = 0; k < 50; ++k) pool.run(512, fn);
  EXPECT_EQ(g_allocations.load() - before, 0);
  // the counter counts (the test can fail)
  const long mark = g_allocations.load();
  std::vector<int>* v = new std::vector<int>(3);
  delete v;
  EXPECT_GE(g_allocations.load() - mark, 2);
}

TEST(ThreadPool, ExceptionsAreRethrownAndBadInputRejected) {
  base::ThreadPool pool(2);
  auto fn = [](int part, int, int) {
    if (part == 1) throw std::runtime_error("part 1 failed");
  };
  EXPECT_THROW(pool.run(10, fn), std::runtime_error);
  // the pool still works afterwards
  std::vector<float> a = run_items(pool, 10);
  EXPECT_EQ(a.size(), 10u);
  EXPECT_THROW(base::ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(pool.run(-1, fn), std::invalid_argument);
}

// a pool shared by an env and PPO: a part that runs the pool again is refused, and the pool goes on
TEST(ThreadPool, RunInsideARunIsRefused) {
  for (int threads : {1, 2}) {
    base::ThreadPool pool(threads);
    auto inner = [](int, int, int) {};
    auto outer = [&](int, int, int) { pool.run(1, inner); };
    EXPECT_THROW(pool.run(threads, outer), std::logic_error) << threads;
    std::vector<float> a = run_items(pool, 10);
    for (float x : a) EXPECT_TRUE(x > 0.0f && x < 1.0f);
  }
}

// PPO's use: n = parts items, one part each with enough threads, in turn with fewer; the same values
TEST(ThreadPool, PartsAsItemsGiveTheSameResultsOnAnyPool) {
  const int parts = 3;
  std::vector<float> want;
  for (int threads : {1, 2, 3, 4}) {
    base::ThreadPool pool(threads);
    std::vector<float> got(parts, -1.0f);
    std::vector<std::vector<float>> scratch(parts, std::vector<float>(1));  // per part, not per thread
    std::vector<int> items_of(threads, 0);
    auto fn = [&](int thread_part, int b, int e) {
      for (int k = b; k < e; ++k) got[k] = item_value(1000 + k, scratch[k]), items_of[thread_part]++;
    };
    pool.run(parts, fn);
    if (threads >= parts) {
      for (int c : items_of) EXPECT_LE(c, 1) << threads;
    }
    if (want.empty()) want = got;
    EXPECT_EQ(std::memcmp(want.data(), got.data(), parts * sizeof(float)), 0) << threads;
  }
}
