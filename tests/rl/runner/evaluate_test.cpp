// Evaluation: the task list parser, the CSV schema of every task space, and an eval of a tiny run
// whose CSV and JSON follow the schema with values in range.
#include "rl/runner/evaluate.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "rl/runner/config.h"
#include "rl/runner/train_loop.h"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::string cur;
  bool quoted = false;
  for (char c : s) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) v.push_back(cur), cur.clear();
    else cur += c;
  }
  v.push_back(cur);
  return v;
}

TEST(Evaluate, TaskList) {
  EXPECT_EQ(rl::parse_task_list("all", 3), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(rl::parse_task_list("4,0-2", 8), (std::vector<int>{4, 0, 1, 2}));
  for (const char* bad : {"8", "1,1", "x", "3-1", "", "1,", "-2"}) {
    EXPECT_THROW(rl::parse_task_list(bad, 8), std::invalid_argument) << bad;
  }
  try {
    rl::parse_task_list("2,9", 8);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("task 9 outside 0..7"), std::string::npos) << e.what();
  }
}

TEST(Evaluate, CsvHeaderOfExperimentC) {
  const rl::TrainConfig c = rl::load_train_config(rl::task_config_path("exp_c_scaled"));
  const curriculum::TaskSpace s(rl::task_space_config(c.tasks));
  const std::vector<std::string> h = rl::eval_csv_header(s);
  const std::vector<std::string> want = {"task", "name", "vx_lo", "vx_hi", "vy_lo", "vy_hi", "wz_lo", "wz_hi", "terrain", "level",
                                         "episodes", "epte_sp_vx", "epte_sp_wz", "survival", "mean_alive_steps", "mean_reward",
                                         "episode_success_rate", "success"};
  EXPECT_EQ(h, want);
}

TEST(Evaluate, TinyRunCsvAndJson) {
  const std::string logs = testing::TempDir() + "/herd_evaluate_logs";
  fs::remove_all(logs);
  rl::TrainOptions opt;
  opt.cfg = rl::parse_train_config("", "tiny",
                                   {"num_envs=4", "num_threads=1", "max_iterations=1", "env.episode_length_s=0.2",
                                    "ppo.num_steps_per_env=4", "ppo.num_mini_batches=1", "ppo.num_learning_epochs=1",
                                    "ppo.actor_hidden=[8]", "ppo.critic_hidden=[8]", "tasks.vx.cells=4"});
  opt.logs_root = logs;
  const std::string dir = rl::train(opt);
  rl::EvalOptions eo;
  eo.episodes = 2;
  eo.tasks = {3, 1};
  eo.max_envs = 2;  // one task per chunk
  const rl::EvalReport r = rl::evaluate_run(dir, rl::find_checkpoint(dir, -1), eo);
  ASSERT_EQ(r.metrics.size(), 2u);
  std::ifstream csv(r.csv_path);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "task,name,vx_lo,vx_hi,episodes,epte_sp_vx,epte_sp_wz,survival,mean_alive_steps,mean_reward,episode_success_rate,success");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) rows.push_back(split(line));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], "3");
  EXPECT_EQ(rows[0][1], "vx[3.0,4.0]");
  EXPECT_EQ(rows[0][2], "3");
  EXPECT_EQ(rows[0][3], "4");
  EXPECT_EQ(rows[1][0], "1");
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 12u);
    EXPECT_EQ(row[4], "2");
    for (int c : {5, 6, 7, 10}) {
      const double v = std::stod(row[c]);
      EXPECT_GE(v, 0.0) << c;
      EXPECT_LE(v, 1.0) << c;
    }
    EXPECT_LE(std::stod(row[8]), 10.0);  // 0.2 s episodes: 10 policy steps
    EXPECT_EQ(row[11], "0");             // 10 alive steps are never a success
  }
  std::ifstream js(r.json_path);
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["iteration"], 1);
  EXPECT_EQ(j["tasks"], 2);
  EXPECT_EQ(j["success_rate"], 0.0);
  EXPECT_NEAR(j["mean_epte_sp_vx"].get<double>(), (r.metrics[0].mean_epte_vx + r.metrics[1].mean_epte_vx) / 2, 1e-12);
}

}  // namespace
