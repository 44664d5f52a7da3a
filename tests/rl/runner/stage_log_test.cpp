// PLR's per-episode mean |GAE| over rollouts, and the per-stage training log (rows, success, state).
#include "rl/runner/stage_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

TEST(AbsGaeScores, EpisodeMeansSpanRollouts) {
  // 2 envs, rollouts of 3 steps; env 0 ends an episode at step 1 of rollout 1 and at step 0 of rollout 2
  rl::AbsGaeScores s(2);
  std::vector<double> mean;
  //                 t0 n0, t0 n1, t1 n0, t1 n1, t2 n0, t2 n1
  const float ret1[] = {1.0f, 0.0f, 2.0f, 0.0f, 0.5f, 0.0f};
  const float val1[] = {0.0f, 1.0f, 3.0f, 3.0f, 0.0f, -1.0f};
  const float done1[] = {0, 0, 1, 0, 0, 0};
  s.add_rollout(3, 2, ret1, val1, done1, mean);
  ASSERT_EQ(mean.size(), 6u);
  // env 0: |1 - 0| and |2 - 3| -> mean 1
  EXPECT_DOUBLE_EQ(mean[2], 1.0);
  for (int i : {0, 1, 3, 4, 5}) EXPECT_TRUE(std::isnan(mean[i])) << i;
  const float ret2[] = {1.5f, 2.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  const float val2[] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  const float done2[] = {1, 0, 0, 0, 0, 1};
  s.add_rollout(3, 2, ret2, val2, done2, mean);
  // env 0: the episode of step 2 (|0.5|) and step 0 (|1.5|) of the next rollout -> 1.0
  EXPECT_DOUBLE_EQ(mean[0], 1.0);
  // env 1: |0-1|, |0-3|, |0+1| in rollout 1, then |2|, 0, 0 -> 7 / 6
  EXPECT_DOUBLE_EQ(mean[5], 7.0 / 6.0);
  // the state resumes: a copy continues identically, a wrong size is rejected
  rl::AbsGaeScores c(2);
  c.load_state(s.save_state());
  EXPECT_EQ(c.save_state(), s.save_state());
  rl::AbsGaeScores wrong(3);
  EXPECT_THROW(wrong.load_state(s.save_state()), std::runtime_error);
  const float bad[] = {NAN, 0, 0, 0, 0, 0};
  EXPECT_THROW(s.add_rollout(3, 2, bad, val2, done2, mean), std::invalid_argument);
  EXPECT_THROW(s.add_rollout(2, 3, ret2, val2, done2, mean), std::invalid_argument);
}

curriculum::Curriculum two_task_curriculum() {
  curriculum::TaskSpaceConfig sc;
  sc.dims.push_back({"vx", curriculum::DimKind::Continuous, {}, 0.0, 1.0, 2});
  curriculum::CurriculumConfig cc;
  cc.method = "lp";
  cc.stage_length = 1;
  return curriculum::Curriculum(curriculum::TaskSpace(sc), cc);
}

rl::StepTrace trace(int task, double cmd, double vx, bool done, bool terminated) {
  rl::StepTrace t;
  t.task = task;
  t.command = {cmd, 0.0, 0.0};
  t.lin_vel_b = {vx, 0.0, 0.0};
  t.done = done;
  t.terminated = terminated;
  return t;
}

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

TEST(StageLog, RowsAndSuccessOfAStage) {
  curriculum::Curriculum cur = two_task_curriculum();
  const int K = 1000;
  rl::StageLog log(cur.space(), 2, K);
  const std::string dir = testing::TempDir() + "/herd_stage_log";
  fs::remove_all(dir);
  fs::create_directories(dir);
  log.open(dir);
  // env 0 on task 0 tracks perfectly for K steps (a success); env 1 on task 1 falls at step 10
  log.start(0, 0);
  log.start(1, 1);
  for (int k = 0; k < K; ++k) log.step(0, trace(0, 0.5, 0.5, k == K - 1, false), 0.01);
  for (int k = 0; k < 10; ++k) log.step(1, trace(1, 1.0, 0.5, false, false), 0.02);
  log.step(1, trace(1, 1.0, 0.5, true, true), 0.02);
  cur.add_episode(0, 10.0);
  cur.add_episode(1, 0.22);
  const std::vector<double> used = cur.distribution();
  ASSERT_TRUE(cur.end_iteration());
  log.end_stage(cur, used);
  EXPECT_DOUBLE_EQ(log.success_rate(), 0.5);
  EXPECT_EQ(log.stage_episodes(), 2);
  const auto rows = lines(fs::path(dir) / "curriculum.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "iteration,stage,task,probability,episodes,mean_reward,estimate,score,epte_sp_vx,epte_sp_wz,mean_alive_steps,success");
  // task 0: probability 0.5, 1 episode, reward 10 (K x 0.01), estimate 10, EPTE-SP 0 (w_z: cmd 0, actual 0)
  EXPECT_EQ(rows[1].rfind("1,1,0,0.5,1,10,10,", 0), 0u) << rows[1];
  EXPECT_NE(rows[1].find(",0,0,1000,1"), std::string::npos) << rows[1];
  // task 1: 10 alive steps at 50% error, then 990 fallen steps: (0.5 * 10 + 990) / 1000
  EXPECT_NE(rows[2].find(",0.995,"), std::string::npos) << rows[2];
  EXPECT_EQ(rows[2].substr(rows[2].size() - 5), ",10,0") << rows[2];
  const auto stages = lines(fs::path(dir) / "stages.csv");
  ASSERT_EQ(stages.size(), 2u);
  EXPECT_EQ(stages[1].rfind("1,1,2,2,0.5,0.5,", 0), 0u) << stages[1];
  // a stage without episodes: empty fields, the latest status is kept
  const std::vector<double> used2 = cur.distribution();
  cur.end_iteration();
  log.end_stage(cur, used2);
  EXPECT_DOUBLE_EQ(log.success_rate(), 0.5);
  const auto rows2 = lines(fs::path(dir) / "curriculum.csv");
  ASSERT_EQ(rows2.size(), 5u);
  EXPECT_EQ(rows2[3].substr(rows2[3].size() - 4), ",,,,") << rows2[3];
}

TEST(StageLog, StateRoundTripAndErrors) {
  curriculum::Curriculum cur = two_task_curriculum();
  rl::StageLog a(cur.space(), 2, 100);
  a.start(0, 1);
  a.start(1, 0);
  for (int k = 0; k < 7; ++k) a.step(0, trace(1, 0.7, 0.6, false, false), 0.1);
  for (int k = 0; k < 5; ++k) a.step(1, trace(0, 0.2, 0.1, k == 4, false), 0.1);
  rl::StageLog b(cur.space(), 2, 100);
  b.load_state(a.save_state());
  EXPECT_EQ(b.save_state(), a.save_state());
  // both continue alike
  a.step(0, trace(1, 0.7, 0.0, true, true), 0.1);
  b.step(0, trace(1, 0.7, 0.0, true, true), 0.1);
  EXPECT_EQ(b.save_state(), a.save_state());
  rl::StageLog other(cur.space(), 3, 100);
  EXPECT_THROW(other.load_state(a.save_state()), std::runtime_error);
  std::string cut = a.save_state();
  cut.resize(cut.size() - 3);
  EXPECT_THROW(b.load_state(cut), std::runtime_error);
}

}  // namespace
