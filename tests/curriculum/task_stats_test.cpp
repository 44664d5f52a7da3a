#include "curriculum/task_stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace curriculum;

namespace {
EstimatorConfig config(EstimatorKind kind, UnsampledPolicy unsampled = UnsampledPolicy::Carry) {
  EstimatorConfig c;
  c.kind = kind;
  c.ema_alpha = 0.25;
  c.window = 3;
  c.unsampled = unsampled;
  return c;
}
}  // namespace

// mean: R_j is the stage's mean; progress needs two stages with an estimate
TEST(TaskStats, MeanEstimatorAndProgress) {
  TaskStats s(3, config(EstimatorKind::Mean));
  s.add(0, 2.0);
  s.add(0, 4.0);
  s.add(1, 10.0);
  s.end_stage();
  EXPECT_TRUE(s.has_estimate(0));
  EXPECT_FALSE(s.has_progress(0));
  EXPECT_DOUBLE_EQ(s.estimate(0), 3.0);
  EXPECT_DOUBLE_EQ(s.estimate(1), 10.0);
  EXPECT_FALSE(s.has_estimate(2));
  EXPECT_EQ(s.stage_count(0), 2);
  s.add(0, 7.0);
  s.add(1, 8.0);
  s.end_stage();
  EXPECT_TRUE(s.has_progress(0));
  EXPECT_DOUBLE_EQ(s.estimate(0), 7.0);
  EXPECT_DOUBLE_EQ(s.previous(0), 3.0);
  EXPECT_DOUBLE_EQ(s.progress(0), 4.0);
  EXPECT_DOUBLE_EQ(s.progress(1), -2.0);
  EXPECT_EQ(s.total_count(0), 3);
  EXPECT_FALSE(s.has_estimate(2));
  EXPECT_DOUBLE_EQ(s.progress(2), 0.0);
}

// ema: R_j = alpha m_j + (1 - alpha) R_{j-1}, the first estimate being m_0
TEST(TaskStats, EmaEstimator) {
  TaskStats s(1, config(EstimatorKind::Ema));
  s.add(0, 8.0);
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.estimate(0), 8.0);
  s.add(0, 0.0);
  s.add(0, 4.0);  // stage mean 2
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.estimate(0), 0.25 * 2.0 + 0.75 * 8.0);
  EXPECT_DOUBLE_EQ(s.progress(0), 6.5 - 8.0);
}

// window: the last 3 values across stage boundaries
TEST(TaskStats, WindowEstimator) {
  TaskStats s(1, config(EstimatorKind::Window));
  s.add(0, 1.0);
  s.add(0, 2.0);
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.estimate(0), 1.5);
  s.add(0, 3.0);
  s.add(0, 4.0);
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.estimate(0), 3.0);  // (2 + 3 + 4) / 3
  EXPECT_DOUBLE_EQ(s.progress(0), 1.5);
  s.add(0, 10.0);
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.estimate(0), (3.0 + 4.0 + 10.0) / 3.0);
}

// carry: a stage without episodes carries R, so the progress becomes 0
TEST(TaskStats, UnsampledCarry) {
  TaskStats s(2, config(EstimatorKind::Mean, UnsampledPolicy::Carry));
  s.add(0, 1.0);
  s.add(1, 1.0);
  s.end_stage();
  s.add(0, 5.0);
  s.add(1, 3.0);
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.progress(0), 4.0);
  s.add(1, 3.0);  // task 0 unsampled
  s.end_stage();
  EXPECT_EQ(s.stage_count(0), 0);
  EXPECT_DOUBLE_EQ(s.estimate(0), 5.0);
  EXPECT_DOUBLE_EQ(s.previous(0), 5.0);
  EXPECT_DOUBLE_EQ(s.progress(0), 0.0);
  s.add(0, 6.0);  // seen again: progress against the carried estimate
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.progress(0), 1.0);
}

// hold: a stage without episodes keeps R_j and R_{j-1}, so the last progress stays
TEST(TaskStats, UnsampledHold) {
  TaskStats s(2, config(EstimatorKind::Mean, UnsampledPolicy::Hold));
  s.add(0, 1.0);
  s.end_stage();
  s.add(0, 5.0);
  s.end_stage();
  s.add(1, 2.0);
  s.end_stage();
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.estimate(0), 5.0);
  EXPECT_DOUBLE_EQ(s.progress(0), 4.0);
  EXPECT_TRUE(s.has_estimate(1));
  EXPECT_FALSE(s.has_progress(1));
  s.add(0, 4.0);
  s.end_stage();
  EXPECT_DOUBLE_EQ(s.progress(0), -1.0);
}

// bad input: task id out of range, non-finite value, bad config keys named
TEST(TaskStats, RejectsBadInput) {
  TaskStats s(2, config(EstimatorKind::Mean));
  EXPECT_THROW(s.add(2, 1.0), std::invalid_argument);
  EXPECT_THROW(s.add(-1, 1.0), std::invalid_argument);
  EXPECT_THROW(s.add(0, NAN), std::invalid_argument);
  EXPECT_THROW(s.add(0, INFINITY), std::invalid_argument);
  EXPECT_EQ(s.total_count(0), 0);
  EstimatorConfig c = config(EstimatorKind::Ema);
  c.ema_alpha = 0.0;
  try {
    TaskStats bad(2, c);
    FAIL() << "alpha 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ema_alpha = 0"), std::string::npos) << e.what();
  }
  c = config(EstimatorKind::Window);
  c.window = 0;
  EXPECT_THROW(TaskStats(2, c), std::invalid_argument);
  EXPECT_THROW(estimator_from_name("median"), std::invalid_argument);
  EXPECT_EQ(estimator_from_name("ema"), EstimatorKind::Ema);
  EXPECT_THROW(unsampled_from_name("drop"), std::invalid_argument);
}
