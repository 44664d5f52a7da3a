// Evaluation: the task list parser, the CSV schema of every task space, and an eval of a tiny run
// whose CSV and JSON follow the schema with values in range.
#include "rl/runner/evaluate.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "rl/runner/config.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "terrain/generators.h"
#include "tests/support/csv.h"
#include "tests/support/tiny_run.h"

namespace {

using test_support::split_csv;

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
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_evaluate_logs", {"tasks.vx.cells=4"});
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
  while (std::getline(csv, line)) rows.push_back(split_csv(line));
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
  // the summary reads back what the JSON holds
  const std::optional<rl::EvalReport> back = rl::read_eval_summary(r.json_path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->success_rate, r.success_rate);
  EXPECT_EQ(back->mean_epte_vx, r.mean_epte_vx);
  EXPECT_EQ(back->mean_epte_wz, r.mean_epte_wz);
  EXPECT_EQ(back->mean_survival, r.mean_survival);
  EXPECT_EQ(back->mean_reward, r.mean_reward);
  EXPECT_EQ(back->seconds, r.seconds);
  EXPECT_FALSE(rl::read_eval_summary(dir + "/no_such_eval.json").has_value());
  std::ofstream(dir + "/broken_eval.json") << "{ not json";
  EXPECT_FALSE(rl::read_eval_summary(dir + "/broken_eval.json").has_value());
}

// env e of an eval runs task e / episodes, its command inside the task's cell; a constant axis keeps its range
TEST(Evaluate, TaskSourceCommandsInsideTheCell) {
  const rl::TrainConfig c = rl::parse_train_config("", "my.yaml", {"tasks.vx.cells=4", "tasks.wz.lo=0.5", "tasks.wz.hi=0.5"});
  rl::EvalTaskSource s(c.tasks, 3);
  ASSERT_EQ(s.space().num_tasks(), 4);
  EXPECT_EQ(s.next_task(0), 0);
  EXPECT_EQ(s.next_task(11), 3);
  const rl::TaskInfo info = s.task_info(3);
  EXPECT_EQ(info.command[0].lo, 3.0);
  EXPECT_EQ(info.command[0].hi, 4.0);
  EXPECT_EQ(info.command[1].hi, 0.0);
  EXPECT_EQ(info.command[2].lo, 0.5);
  EXPECT_EQ(info.command[2].hi, 0.5);
  EXPECT_EQ(info.terrain.type, terrain::TerrainType::Flat);
  EXPECT_THROW(s.task_info(4), std::out_of_range);
  EXPECT_THROW(s.task_info(-1), std::out_of_range);
  EXPECT_THROW(rl::EvalTaskSource(c.tasks, 0), std::invalid_argument);
}

}  // namespace
