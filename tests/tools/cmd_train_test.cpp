// herd train end to end (popen): the flat task with 64 envs for 2 iterations, and its errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/support/herd_run.h"

namespace fs = std::filesystem;

namespace {

using Result = test_support::HerdRun;
Result run(const std::string& args) { return test_support::herd(args); }

TEST(CmdTrain, FlatTaskEndToEnd) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_logs";
  fs::remove_all(logs);
  const Result r = run("train --task flat --num_envs 64 --max_iterations 2 --logs " + logs);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Learning iteration 2/2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Mean action noise std"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::is_directory(fs::path(logs) / "flat"));
  int runs = 0;
  for (const auto& d : fs::directory_iterator(fs::path(logs) / "flat")) {
    ++runs;
    EXPECT_TRUE(fs::exists(d.path() / "model_2.ckpt"));
    EXPECT_TRUE(fs::exists(d.path() / "metrics.csv"));
  }
  EXPECT_EQ(runs, 1);
  // play and eval on the run just written
  const Result p = run("play --logs " + logs + " --command 1.0,0,0 --seconds 1 --num_envs 2");
  EXPECT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("1.0"), std::string::npos) << p.out;
  const Result e = run("eval --logs " + logs + " --episodes 1");
  EXPECT_EQ(e.status, 0) << e.out;
  EXPECT_NE(e.out.find("vx[3.5,4.0]"), std::string::npos) << e.out;
}

TEST(CmdTrain, ErrorsNameTheKey) {
  Result r = run("train --task flat --num_envs 8 env.rewards.bogus=1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("env.rewards.bogus"), std::string::npos) << r.out;
  r = run("train --task nonexistent");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("nonexistent"), std::string::npos) << r.out;
  r = run("train --task flat --config x.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("exactly one"), std::string::npos) << r.out;
}

// the blow-up (physics_dt 0.03): training stops at iteration 1 naming the env and the cause,
// exits non-zero and writes no checkpoint
TEST(CmdTrain, ABlowUpStopsTrainingWithoutACheckpoint) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_blowup";
  fs::remove_all(logs);
  const Result r = run("train --task flat env.physics_dt=0.03 --num_envs 64 --max_iterations 3 --quiet "
                       "ppo.actor_hidden=[32] ppo.critic_hidden=[32] --logs " + logs);
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("iteration 1: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("blew up, more than max_blown_up_share = 1%; the first: env "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no checkpoint written"), std::string::npos) << r.out;
  for (const auto& f : fs::recursive_directory_iterator(logs)) EXPECT_NE(f.path().extension(), ".ckpt") << f.path();
}

}  // namespace
