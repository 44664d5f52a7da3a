// Tests of rl/ppo/parallel: every part runs once per job on any pool; an MLP cut into 2 parts gives
// the 1-part results, and the same part count gives the same bits on pools of 1, 2 and 3 threads.
#include "rl/ppo/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "rl/ppo/mlp.h"

namespace {

TEST(Parts, EveryPartRunsOncePerJob) {
  for (int threads : {1, 2, 3}) {
    base::ThreadPool pool(threads);
    for (int n : {1, 2, 3, 5}) {
      for (int used : {0, 1, 2}) {
        for (base::ThreadPool* p : {&pool, static_cast<base::ThreadPool*>(nullptr)}) {
          const rl::Parts parts{p, n, used};
          const int expect = p == nullptr || used == 1 ? 1 : std::min({used == 0 ? threads : used, threads, n});
          EXPECT_EQ(parts.used_threads(), expect);
          for (int job = 0; job < 200; ++job) {
            std::vector<int> hits(size_t(n), 0);
            std::atomic<int> total{0};
            auto f = [&](int part, int count) {
              EXPECT_EQ(count, n);
              ++hits[size_t(part)];
              total += part + 1;
            };
            parts.run(f);
            for (int h : hits) ASSERT_EQ(h, 1);
            ASSERT_EQ(total, n * (n + 1) / 2);
          }
        }
      }
    }
  }
}

// with 2 threads of a 3-thread pool, the chunks run on exactly 2 distinct threads
TEST(Parts, UsesAtMostItsThreads) {
  base::ThreadPool pool(3);
  const rl::Parts parts{&pool, 6, 2};
  std::vector<std::thread::id> ids(6);
  auto f = [&](int part, int) { ids[size_t(part)] = std::this_thread::get_id(); };
  parts.run(f);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::unique(ids.begin(), ids.end()) - ids.begin(), 2);
}

TEST(Parts, SplitRangeCoversEverything) {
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

struct MlpRun {
  std::vector<float> y, grads;
};

// forward and backward of one MLP on fixed data, its batch cut by `parts`; Eigen-aligned buffers,
// as PPO's (a reduction's order follows its operands' alignment)
MlpRun run_mlp(const rl::Parts& parts) {
  const std::vector<int> sizes{37, 64, 48, 5};
  const int b = 301;
  rl::VecX<float> params = rl::VecX<float>::Zero(rl::Mlp<float>::param_count(sizes)), grads = params;
  rl::Mlp<float> m(sizes, params.data(), grads.data(), b);
  m.set_parts(parts);
  rl::Rng rng(3);
  m.init_default(rng);
  rl::VecX<float> x(37 * b), d(5 * b);
  for (float& v : x) v = float(rng.normal());
  for (float& v : d) v = float(rng.normal());
  const float* y = m.forward(x.data(), b);
  MlpRun r;
  r.y.assign(y, y + 5 * b);
  m.backward(x.data(), d.data(), b);
  r.grads.assign(grads.data(), grads.data() + grads.size());
  return r;
}

TEST(Parts, TwoPartMlpMatchesOnePart) {
  base::ThreadPool pool(2);
  const MlpRun one = run_mlp({&pool, 1}), two = run_mlp({&pool, 2});
  for (size_t i = 0; i < one.y.size(); ++i) ASSERT_NEAR(one.y[i], two.y[i], 1e-5f * (1 + std::abs(one.y[i])));
  for (size_t i = 0; i < one.grads.size(); ++i)
    ASSERT_NEAR(one.grads[i], two.grads[i], 1e-4f * (1 + std::abs(one.grads[i]))) << i;
}

TEST(Parts, ResultsDependOnThePartCountNotOnThePool) {
  base::ThreadPool p1(1), p2(2), p3(3);
  for (int count : {1, 2, 3, 8}) {
    const MlpRun serial = run_mlp({nullptr, count});
    for (base::ThreadPool* pool : {&p1, &p2, &p3})
      for (int threads : {0, 1, 2}) {
        const MlpRun r = run_mlp({pool, count, threads});
        EXPECT_EQ(r.y, serial.y) << count << " parts, " << pool->size() << " threads";
        EXPECT_EQ(r.grads, serial.grads) << count << " parts, " << pool->size() << " threads";
      }
  }
}

}  // namespace
