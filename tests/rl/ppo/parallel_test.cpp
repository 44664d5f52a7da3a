// Tests of rl/ppo/parallel: every part runs once per job, repeatedly, for any thread count;
// a 2-thread MLP gives the 1-thread results.
#include "rl/ppo/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "rl/ppo/mlp.h"

namespace {

TEST(ThreadPool, EveryPartRunsOncePerJob) {
  rl::ThreadPool& pool = rl::ThreadPool::instance();
  for (int n : {1, 2, 3, 2}) {
    pool.set_threads(n);
    EXPECT_EQ(pool.threads(), n);
    for (int job = 0; job < 500; ++job) {
      std::vector<int> hits(size_t(n), 0);
      std::atomic<int> total{0};
      auto f = [&](int part, int parts) {
        EXPECT_EQ(parts, n);
        ++hits[size_t(part)];
        total += part + 1;
      };
      pool.run(f);
      for (int h : hits) ASSERT_EQ(h, 1);
      ASSERT_EQ(total, n * (n + 1) / 2);
    }
  }
  EXPECT_THROW(pool.set_threads(0), std::invalid_argument);
  pool.set_threads(1);
}

TEST(ThreadPool, SplitRangeCoversEverything) {
  for (int n : {0, 1, 5, 24576})
    for (int parts : {1, 2, 3}) {
      int next = 0;
      for (int k = 0; k < parts; ++k) {
        int b, e;
        rl::split_range(n, k, parts, b, e);
        EXPECT_EQ(b, next);
        EXPECT_LE(e - b, n / parts + 1);
        next = e;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(ThreadPool, TwoThreadMlpMatchesOneThread) {
  const std::vector<int> sizes{37, 64, 48, 5};
  const int b = 301;
  std::vector<float> params(size_t(rl::Mlp<float>::param_count(sizes))), g1(params.size()), g2(params.size());
  rl::Mlp<float> m1(sizes, params.data(), g1.data(), b), m2(sizes, params.data(), g2.data(), b);
  rl::Rng rng(3);
  m1.init_default(rng);
  std::vector<float> x(size_t(37 * b)), d(size_t(5 * b));
  for (float& v : x) v = float(rng.normal());
  for (float& v : d) v = float(rng.normal());
  rl::set_num_threads(1);
  const float* y1 = m1.forward(x.data(), b);
  m1.backward(x.data(), d.data(), b);
  rl::set_num_threads(2);
  EXPECT_EQ(rl::num_threads(), 2);
  const float* y2 = m2.forward(x.data(), b);
  m2.backward(x.data(), d.data(), b);
  for (int i = 0; i < 5 * b; ++i) ASSERT_NEAR(y1[i], y2[i], 1e-5f * (1 + std::abs(y1[i])));
  for (size_t i = 0; i < g1.size(); ++i) ASSERT_NEAR(g1[i], g2[i], 1e-4f * (1 + std::abs(g1[i]))) << i;
  rl::set_num_threads(1);
}

}  // namespace
