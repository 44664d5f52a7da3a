#include "curriculum/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace curriculum;

// e_t = min(1, |cmd - actual| / max(|cmd|, 0.1))
TEST(Metrics, PercentageErrorHandComputed) {
  EXPECT_DOUBLE_EQ(percentage_error(2.0, 1.5, 0.1), 0.25);
  EXPECT_DOUBLE_EQ(percentage_error(-2.0, -2.5, 0.1), 0.25);
  EXPECT_DOUBLE_EQ(percentage_error(1.0, -1.0, 0.1), 1.0);      // clipped from 2
  EXPECT_DOUBLE_EQ(percentage_error(0.0, 0.05, 0.1), 0.5);      // near-zero command: / d_min
  EXPECT_DOUBLE_EQ(percentage_error(0.02, 0.07, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(percentage_error(0.0, 0.3, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(percentage_error(0.0, 0.0, 0.1), 0.0);
  EXPECT_THROW(percentage_error(NAN, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(percentage_error(1.0, 0.0, 0.0), std::invalid_argument);
}

// no fall: eps~ = eps
TEST(Metrics, EpteNoFall) {
  EpteAccumulator a;
  for (int t = 0; t < 10; ++t) a.add_step(1.0, t < 5 ? 0.9 : 1.2);  // errors 0.1 x5, 0.2 x5
  EXPECT_NEAR(a.mean_error(), 0.15, 1e-12);
  EXPECT_NEAR(a.epte_sp(10), 0.15, 1e-12);
}

// fall at k_f = 4 of K = 10 with e_t = 0.25: eps~ = (0.25 * 4 + 6) / 10 = 0.7
TEST(Metrics, EpteFallAtKf) {
  EpteAccumulator a;
  for (int t = 0; t < 4; ++t) a.add_step(2.0, 1.5);
  EXPECT_EQ(a.steps(), 4);
  EXPECT_NEAR(a.epte_sp(10), 0.7, 1e-12);
  // falling at once counts 100%
  a.reset();
  EXPECT_DOUBLE_EQ(a.epte_sp(1000), 1.0);
  EXPECT_THROW(a.epte_sp(0), std::invalid_argument);
  for (int t = 0; t < 3; ++t) a.add_step(1.0, 1.0);
  EXPECT_THROW(a.epte_sp(2), std::invalid_argument);  // more alive steps than the episode
}

// near-zero commands with d_min configurable
TEST(Metrics, EpteNearZeroCommand) {
  EpteAccumulator a(EpteConfig{0.2});
  a.add_step(0.0, 0.1);   // 0.5
  a.add_step(0.05, 0.0);  // 0.25
  EXPECT_NEAR(a.epte_sp(2), 0.375, 1e-12);
  EXPECT_THROW(EpteAccumulator(EpteConfig{-1.0}), std::invalid_argument);
}

// the tracker and the success criterion (> 900 alive steps, both EPTE-SP < 30%)
TEST(Metrics, TrackerAndSuccess) {
  EpisodeTracker tr;
  tr.reset(3);
  for (int t = 0; t < 950; ++t) tr.add_step(1.0, 0.9, 2.0, 1.8, 0.01);  // 10% errors
  EpisodeResult r = tr.finish(1000);
  EXPECT_EQ(r.task, 3);
  EXPECT_EQ(r.alive_steps, 950);
  EXPECT_NEAR(r.epte_vx, (0.1 * 950 + 50) / 1000.0, 1e-12);
  EXPECT_NEAR(r.epte_wz, (0.1 * 950 + 50) / 1000.0, 1e-12);
  EXPECT_NEAR(r.reward, 9.5, 1e-9);
  EXPECT_TRUE(episode_success(r));
  r.alive_steps = 900;  // needs more than 900
  EXPECT_FALSE(episode_success(r));
  r.alive_steps = 1000;
  r.epte_wz = 0.30;  // needs below 30%
  EXPECT_FALSE(episode_success(r));
  r.epte_wz = 0.29;
  EXPECT_TRUE(episode_success(r));
}

// per-task aggregation: means, survival, success rate, task success on the means
TEST(Metrics, AggregatorPerTask) {
  MetricsAggregator agg(4);
  agg.add({1, 0.1, 0.2, 1000, 1000, 20.0});
  agg.add({1, 0.3, 0.2, 950, 1000, 18.0});
  agg.add({1, 0.2, 0.5, 400, 1000, 5.0});
  agg.add({2, 0.9, 0.9, 100, 1000, 1.0});
  const TaskMetrics m = agg.task(1);
  EXPECT_EQ(m.episodes, 3);
  EXPECT_NEAR(m.mean_epte_vx, 0.2, 1e-12);
  EXPECT_NEAR(m.mean_epte_wz, 0.3, 1e-12);
  EXPECT_NEAR(m.mean_alive_steps, 2350.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.survival_rate, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.mean_reward, 43.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.success_rate, 1.0 / 3.0, 1e-12);  // only the first episode
  EXPECT_FALSE(m.success);                        // mean alive 783 <= 900
  agg.add({0, 0.1, 0.1, 1000, 1000, 25.0});
  EXPECT_TRUE(agg.task(0).success);
  EXPECT_EQ(agg.task(3).episodes, 0);
  EXPECT_NEAR(agg.success_fraction(), 1.0 / 3.0, 1e-12);  // tasks 0, 1, 2 seen; task 0 succeeds
  EXPECT_NEAR(agg.mean_reward_over({0, 1, 3}), (25.0 + 43.0 / 3.0) / 2.0, 1e-12);
  EXPECT_THROW(agg.add({4, 0.1, 0.1, 1000, 1000, 1.0}), std::invalid_argument);
  EXPECT_THROW(agg.add({0, 1.5, 0.1, 1000, 1000, 1.0}), std::invalid_argument);
  EXPECT_THROW(agg.add({0, 0.1, 0.1, 1001, 1000, 1.0}), std::invalid_argument);
  EXPECT_THROW(agg.add({0, 0.1, 0.1, 10, 1000, NAN}), std::invalid_argument);
}

// a tracker restored from its raw state finishes its episode exactly as the original
TEST(Metrics, TrackerRestore) {
  EpisodeTracker a;
  a.reset(3);
  a.add_step(1.0, 0.8, 0.5, 0.0, 0.25);
  a.add_step(1.0, 1.1, 0.5, 0.6, 0.5);
  EpisodeTracker b;
  b.restore(a.raw());
  a.add_step(0.2, 0.0, 0.0, 0.05, 1.0);
  b.add_step(0.2, 0.0, 0.0, 0.05, 1.0);
  const EpisodeResult ra = a.finish(10), rb = b.finish(10);
  EXPECT_EQ(rb.task, 3);
  EXPECT_EQ(ra.epte_vx, rb.epte_vx);
  EXPECT_EQ(ra.epte_wz, rb.epte_wz);
  EXPECT_EQ(ra.alive_steps, rb.alive_steps);
  EXPECT_EQ(ra.reward, rb.reward);
  EXPECT_NEAR(ra.epte_vx, (0.2 + 0.1 + 1.0 + 7.0) / 10.0, 1e-12);
  EpisodeTracker::Raw bad = a.raw();
  bad.vx_sum = 5.0;  // more error than steps
  EXPECT_THROW(b.restore(bad), std::invalid_argument);
  bad = a.raw();
  bad.reward = NAN;
  EXPECT_THROW(b.restore(bad), std::invalid_argument);
}
