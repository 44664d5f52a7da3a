#include "curriculum/report.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <string>

using namespace curriculum;

namespace {
TaskSpace two_by_two() {
  TaskSpaceConfig c;
  c.dims.push_back({"vx", DimKind::Continuous, {}, 0.0, 1.0, 2});
  c.dims.push_back({"terrain", DimKind::Categorical, {"flat", "rough"}, 0, 0, 0});
  return TaskSpace(c);
}

CurriculumConfig config() {
  CurriculumConfig c;
  c.stage_length = 1;
  c.floor = 0.0;
  return c;
}
}  // namespace

// the header names every task in id order, quoted
TEST(Report, CsvHeader) {
  EXPECT_EQ(csv_header(two_by_two()),
            "iteration,stage,\"vx[0.0,0.5] flat\",\"vx[0.0,0.5] rough\",\"vx[0.5,1.0] flat\",\"vx[0.5,1.0] rough\"");
}

// rows carry iteration, stage and one value per task; tasks without an estimate are empty
TEST(Report, DistributionAndRewardRows) {
  Curriculum cur(two_by_two(), config());
  EXPECT_EQ(distribution_csv_row(cur), "0,0,0.25,0.25,0.25,0.25");
  EXPECT_EQ(reward_csv_row(cur), "0,0,,,,");
  cur.add_episode(1, 2.5);
  cur.add_episode(3, -1.0);
  cur.end_iteration();
  EXPECT_EQ(reward_csv_row(cur), "1,1,,2.5,,-1");
  cur.add_episode(1, 4.5);  // ema 0.5: R = 3.5, LP = 1
  cur.add_episode(3, -1.0);
  cur.end_iteration();
  const std::string row = distribution_csv_row(cur);
  EXPECT_EQ(row.rfind("2,2,", 0), 0u) << row;
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 5) << row;
}

// the summary lists the most probable tasks first, with their estimate and score
TEST(Report, SummaryOrdersByProbability) {
  Curriculum cur(two_by_two(), config());
  for (double r : {0.0, 3.0}) {
    cur.add_episode(2, r);
    cur.add_episode(0, 0.0);
    cur.end_iteration();
  }
  const std::string s = summary(cur, 2);
  EXPECT_EQ(s.rfind("stage 2 (iteration 2): vx[0.5,1.0] flat p=", 0), 0u) << s;
  EXPECT_NE(s.find("R=1.5 score=+1.5"), std::string::npos) << s;  // ema 0.5: R 0 -> 1.5
  EXPECT_NE(s.find("; vx[0.0,0.5] rough"), std::string::npos) << s;  // unseen: mean-filled score 0.75
  EXPECT_NE(s.find("R=-"), std::string::npos) << s;
}
