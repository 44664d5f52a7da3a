// herd train end to end (popen): the flat task with 64 envs for 2 iterations, and its errors.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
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

// the run folder under logs/flat/ whose name holds run_name ("" when none)
fs::path run_folder(const std::string& logs, const std::string& run_name) {
  for (const auto& d : fs::directory_iterator(fs::path(logs) / "flat"))
    if (d.path().filename().string().find(run_name) != std::string::npos) return d.path();
  return {};
}

// the bytes of that run folder's model_<it>.ckpt
std::string checkpoint_bytes(const std::string& logs, const std::string& run_name, int it) {
  std::ifstream f(run_folder(logs, run_name) / ("model_" + std::to_string(it) + ".ckpt"), std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// herd train --resume with the recipe's settings: 2 iterations, then a resumed 1, write the third
// iteration's checkpoint of an uninterrupted 3-iteration run byte for byte
TEST(CmdTrain, ResumeContinuesExactly) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_resume";
  fs::remove_all(logs);
  const std::string common = "train --task flat --num_envs 16 --logs " + logs + " save_interval=1 ";
  Result r = run(common + "--max_iterations 3 --run_name straight");
  ASSERT_EQ(r.status, 0) << r.out;
  r = run(common + "--max_iterations 2 --run_name first");
  ASSERT_EQ(r.status, 0) << r.out;
  r = run(common + "--max_iterations 1 --run_name second --resume --load_run " +
          run_folder(logs, "first").filename().string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Learning iteration 3/3"), std::string::npos) << r.out;
  const std::string straight = checkpoint_bytes(logs, "straight", 3), resumed = checkpoint_bytes(logs, "second", 3);
  ASSERT_FALSE(straight.empty());
  EXPECT_TRUE(straight == resumed) << "the resumed run's model_3.ckpt differs";
  EXPECT_FALSE(straight == checkpoint_bytes(logs, "straight", 2));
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

}  // namespace
