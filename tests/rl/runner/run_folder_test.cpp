// Run folders: folder and checkpoint names, finding the newest run and checkpoint, the run's config.
#include "rl/runner/run_folder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fs = std::filesystem;

namespace {

// an empty folder under the test's temporary directory
fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(testing::TempDir()) / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

TEST(RunFolder, TimestampSortsInTimeOrder) {
  const std::string t = rl::timestamp();
  EXPECT_TRUE(std::regex_match(t, std::regex("20[0-9]{2}-[01][0-9]-[0-3][0-9]_[0-2][0-9]-[0-5][0-9]-[0-6][0-9]"))) << t;
}

TEST(RunFolder, CheckpointNames) {
  EXPECT_EQ(rl::checkpoint_name(0), "model_0.ckpt");
  EXPECT_EQ(rl::checkpoint_name(300), "model_300.ckpt");
  EXPECT_EQ(rl::checkpoint_iteration("model_300.ckpt"), 300);
  EXPECT_EQ(rl::checkpoint_iteration(rl::checkpoint_name(42)), 42);
  for (const char* other : {"model_.ckpt", "model_3.ckpt.tmp", "model_3_eval.json", "model_-1.ckpt", "xmodel_3.ckpt"})
    EXPECT_FALSE(rl::checkpoint_iteration(other).has_value()) << other;
}

TEST(RunFolder, FindsTheNewestRunAndTheHighestCheckpoint) {
  const fs::path logs = fresh("herd_run_folder_logs");
  const fs::path old_run = logs / "flat" / "2026-12-20_10-00-00", new_run = logs / "flat" / "2026-12-21_09-00-00_b";
  fs::create_directories(old_run);
  fs::create_directories(new_run);
  touch(old_run / "model_1.ckpt");
  touch(new_run / "model_1.ckpt");
  EXPECT_EQ(rl::find_run(logs.string(), "flat", ""), new_run.string());
  EXPECT_EQ(rl::find_run(logs.string(), "flat", "-1"), new_run.string());
  EXPECT_EQ(rl::find_run(logs.string(), "flat", "2026-12-20_10-00-00"), old_run.string());
  EXPECT_THROW(rl::find_run(logs.string(), "flat", "no_such_run"), std::invalid_argument);
  EXPECT_THROW(rl::find_run(logs.string(), "rough", ""), std::invalid_argument);
  // the highest iteration by number, not by name; other files are not checkpoints
  fs::remove(new_run / "model_1.ckpt");
  EXPECT_THROW(rl::find_checkpoint(new_run.string(), -1), std::invalid_argument);
  for (const char* f : {"model_9.ckpt", "model_10.ckpt", "model_100_eval.json", "model_200.ckpt.tmp"}) touch(new_run / f);
  EXPECT_EQ(rl::find_checkpoint(new_run.string(), -1), (new_run / "model_10.ckpt").string());
  EXPECT_EQ(rl::find_checkpoint(new_run.string(), 9), (new_run / "model_9.ckpt").string());
  try {
    rl::find_checkpoint(new_run.string(), 11);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model_11.ckpt"), std::string::npos) << e.what();
  }
}

TEST(RunFolder, ConfigRoundTripAndInference) {
  const fs::path dir = fresh("herd_run_folder_config");
  rl::TrainConfig cfg = rl::parse_train_config("", "my.yaml", {"num_envs=8", "run_name=abc"});
  ASSERT_TRUE(cfg.env.noise.enabled);
  ASSERT_TRUE(cfg.env.randomization.push);
  rl::write_run_config(dir.string(), cfg, "logs/flat/r/model_5.ckpt");
  std::ifstream f(dir / "config.yaml");
  std::string first, second;
  std::getline(f, first);
  std::getline(f, second);
  EXPECT_EQ(first, "# resolved config of this run (herd train)");
  EXPECT_EQ(second, "# resumed from logs/flat/r/model_5.ckpt");
  EXPECT_EQ(rl::to_yaml(rl::load_run_config(dir.string())), rl::to_yaml(cfg));
  // inference: the same config without observation noise and pushes
  const rl::TrainConfig inf = rl::load_inference_config(dir.string());
  EXPECT_FALSE(inf.env.noise.enabled);
  EXPECT_FALSE(inf.env.randomization.push);
  rl::TrainConfig expected = cfg;
  expected.env.noise.enabled = false;
  expected.env.randomization.push = false;
  EXPECT_EQ(rl::to_yaml(inf), rl::to_yaml(expected));
  EXPECT_THROW(rl::load_run_config((dir / "missing").string()), std::invalid_argument);
}

// a run that failed before its first checkpoint does not shadow the good runs as the newest; it
// can still be named
TEST(RunFolder, TheNewestRunIsTheNewestWithACheckpoint) {
  const fs::path logs = fresh("herd_run_folder_failed");
  const fs::path good = logs / "flat" / "2026-12-20_10-00-00", failed = logs / "flat" / "2026-12-21_09-00-00";
  fs::create_directories(good);
  fs::create_directories(failed);
  touch(good / "model_50.ckpt");
  touch(failed / "metrics.csv");
  touch(failed / "model_51.ckpt.tmp");
  EXPECT_EQ(rl::find_run(logs.string(), "flat", ""), good.string());
  EXPECT_EQ(rl::find_run(logs.string(), "flat", "2026-12-21_09-00-00"), failed.string());
  fs::remove(good / "model_50.ckpt");
  try {
    rl::find_run(logs.string(), "flat", "");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no run with a model_<iteration>.ckpt under"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(2 run folders without one)"), std::string::npos) << e.what();
  }
}

}  // namespace
