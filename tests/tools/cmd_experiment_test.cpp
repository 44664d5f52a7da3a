// herd experiment end to end (popen): a tiny grid of 2 methods x 2 seeds on experiment A produces
// the run folders, their per-stage logs, eval CSVs and JSONs, the manifest, the summary and the PNG
// figures (the figure part skips when no python3 with matplotlib is installed); continuing the grid
// keeps the finished runs; bad methods are named.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "rl/runner/experiment.h"
#include "tests/support/herd_run.h"

namespace fs = std::filesystem;

namespace {

using Result = test_support::HerdRun;
Result run(const std::string& args) { return test_support::herd(args); }

const char* kTiny =
    " --num_envs 8 --max_iterations 4 --eval_episodes 1 num_threads=1 save_interval=2 env.episode_length_s=0.3"
    " ppo.num_steps_per_env=8 ppo.num_mini_batches=2 ppo.num_learning_epochs=1 'ppo.actor_hidden=[16]'"
    " 'ppo.critic_hidden=[16]' curriculum.stage_length=2";

TEST(CmdExperiment, TinyGridEndToEnd) {
  const std::string logs = testing::TempDir() + "/herd_cmd_experiment_logs";
  fs::remove_all(logs);
  const Result r = run("experiment --task exp_a_flat --methods lp,plr --seeds 2 --name grid --logs " + logs + kTiny);
  ASSERT_EQ(r.status, 0) << r.out;
  const fs::path root = fs::path(logs) / "exp_a_flat" / "grid";
  ASSERT_TRUE(fs::exists(root / "experiment.json")) << r.out;
  std::ifstream mf(root / "experiment.json");
  const nlohmann::json m = nlohmann::json::parse(mf);
  ASSERT_EQ(m["runs"].size(), 4u);
  EXPECT_EQ(m["num_tasks"], 8);
  EXPECT_EQ(m["task_names"].size(), 8u);
  EXPECT_EQ(m["reference_method"], "lp");
  for (const auto& run : m["runs"]) {
    const fs::path d = root / run["dir"].get<std::string>();
    for (const char* f : {"config.yaml", "metrics.csv", "curriculum.csv", "stages.csv", "train.log", "model_4.ckpt",
                          "model_4_eval.csv", "model_4_eval.json"})
      EXPECT_TRUE(fs::exists(d / f)) << d << " " << f;
    EXPECT_GT(run["train_seconds"].get<double>(), 0.0);
    // the run trained with its method and seed
    std::ifstream cfg(d / "config.yaml");
    const std::string text((std::istreambuf_iterator<char>(cfg)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("method: \"" + run["method"].get<std::string>() + "\""), std::string::npos) << text;
    EXPECT_NE(text.find("seed: " + std::to_string(run["seed"].get<int>())), std::string::npos);
    // eval: a header and one row per task
    std::ifstream ev(d / "model_4_eval.csv");
    int rows = -1;
    for (std::string l; std::getline(ev, l);) ++rows;
    EXPECT_EQ(rows, 8);
  }
  EXPECT_EQ(m["runs"][2]["method"], "plr");
  EXPECT_EQ(m["runs"][1]["seed"], 2);
  std::ifstream sum(root / "summary.csv");
  std::string header;
  std::getline(sum, header);
  EXPECT_EQ(header.rfind("method,seed,iterations,train_seconds,", 0), 0u) << header;
  std::ifstream per_method(root / "methods.csv");
  int method_rows = -1;
  for (std::string l; std::getline(per_method, l);) {
    ++method_rows;
    if (method_rows == 1) {
      EXPECT_EQ(l.rfind("lp,2,", 0), 0u) << l;
    }
  }
  EXPECT_EQ(method_rows, 2);
  // the figures
  if (rl::find_plot_python().empty()) {
    EXPECT_NE(r.out.find("figures not drawn"), std::string::npos) << r.out;
    GTEST_SKIP() << "no python3 with matplotlib: the figures were not drawn (apt-get install python3-matplotlib)";
  }
  for (const char* png : {"reward_per_task.png", "sampling_heatmap.png", "epte_sp.png", "success_rate.png", "success_set_reward.png"}) {
    const fs::path p = root / "figures" / png;
    ASSERT_TRUE(fs::exists(p)) << p << "\n" << r.out;
    std::ifstream f(p, std::ios::binary);
    char magic[8] = {};
    f.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << p;
    EXPECT_GT(fs::file_size(p), 5000u) << p;
  }
  // the per-task table over seeds: a row per method and task
  std::ifstream tasks(root / "tasks.csv");
  std::string line;
  std::getline(tasks, line);
  EXPECT_EQ(line.rfind("method,seeds,task,name,epte_sp_vx_mean,", 0), 0u) << line;
  int task_rows = 0;
  while (std::getline(tasks, line)) {
    ++task_rows;
    EXPECT_TRUE(line.rfind("lp,2,", 0) == 0 || line.rfind("plr,2,", 0) == 0) << line;
  }
  EXPECT_EQ(task_rows, 16);
  EXPECT_EQ(r.out.find("no finished episode yet"), std::string::npos) << r.out;
  // continuing the grid keeps the finished runs (no training), and adds nothing
  const Result again = run("experiment --task exp_a_flat --methods lp,plr --seeds 2 --no_plot --dir " + root.string() + kTiny);
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("[4/4] plr seed 2: done before, kept"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("training"), std::string::npos) << again.out;
}

// a run shorter than one curriculum stage has no per-task rewards: the reward panels say so
TEST(CmdExperiment, FiguresWithoutDataSaySo) {
  if (rl::find_plot_python().empty()) GTEST_SKIP() << "no python3 with matplotlib (apt-get install python3-matplotlib)";
  const std::string logs = testing::TempDir() + "/herd_cmd_experiment_empty";
  fs::remove_all(logs);
  const Result r = run("experiment --task exp_a_flat --methods lp --seeds 1 --name g --logs " + logs +
                       " --num_envs 8 --max_iterations 1 --eval_episodes 1 num_threads=1 ppo.num_steps_per_env=8"
                       " ppo.num_mini_batches=2 ppo.num_learning_epochs=1 'ppo.actor_hidden=[16]' 'ppo.critic_hidden=[16]'"
                       " curriculum.stage_length=2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("reward_per_task.png: 8 of 8 panels have no finished episode yet"), std::string::npos) << r.out;
}

TEST(CmdExperiment, Errors) {
  Result r = run("experiment --task exp_a_flat --methods lp,bogus --seeds 1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("bogus"), std::string::npos) << r.out;
  r = run("experiment --methods lp --seeds 1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("exactly one"), std::string::npos) << r.out;
  r = run("experiment --task exp_a_flat --methods lp --seeds 1 --dir /nonexistent/herd_grid");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("/nonexistent/herd_grid"), std::string::npos) << r.out;
}

}  // namespace
