// herd eval end to end (popen) on a tiny run of experiment B (rough terrains): the CSV, the JSON and
// the printed table hold consistent figures (counts from the flags, fractions in [0, 1], alive steps
// against survival and EPTE-SP, the summary the mean of the rows); with limp motors every episode
// falls and the figures say so.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/csv.h"
#include "tests/support/herd_run.h"

namespace fs = std::filesystem;

namespace {

using Result = test_support::HerdRun;
Result run(const std::string& args) { return test_support::herd(args); }

using test_support::split_csv;

// an eval CSV: the header's column index by name and the rows
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return int(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double num(size_t row, const std::string& name) const { return std::stod(rows.at(row).at(size_t(col(name)))); }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream f(p);
  std::string line;
  if (std::getline(f, line)) c.header = split_csv(line);
  while (std::getline(f, line)) c.rows.push_back(split_csv(line));
  return c;
}

const int kEpisodes = 4;
const int kSteps = 50;  // env.episode_length_s = 1

const char* kTiny =
    " --num_envs 6 --max_iterations 2 num_threads=1 save_interval=1 env.episode_length_s=1"
    " ppo.num_steps_per_env=8 ppo.num_mini_batches=1 ppo.num_learning_epochs=1 'ppo.actor_hidden=[16]'"
    " 'ppo.critic_hidden=[16]'";

// the figures of one eval of `tasks` (their ids in order) with kEpisodes episodes each: the CSV,
// the JSON and the printed table agree and are consistent
void check_eval(const fs::path& dir, const Result& r, const std::vector<int>& tasks, Csv& csv) {
  csv = read_csv(dir / "model_2_eval.csv");
  ASSERT_EQ(csv.rows.size(), tasks.size());
  double sums[4] = {0, 0, 0, 0};
  int successes = 0;
  for (size_t i = 0; i < tasks.size(); ++i) {
    SCOPED_TRACE(csv.rows[i][1]);
    ASSERT_EQ(csv.rows[i].size(), csv.header.size());
    EXPECT_EQ(csv.rows[i][0], std::to_string(tasks[i]));
    EXPECT_EQ(csv.num(i, "episodes"), kEpisodes);
    const double vx = csv.num(i, "epte_sp_vx"), wz = csv.num(i, "epte_sp_wz"), surv = csv.num(i, "survival");
    const double alive = csv.num(i, "mean_alive_steps"), esr = csv.num(i, "episode_success_rate");
    for (const double x : {vx, wz, surv, esr}) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
    // survival and episode success are counts of kEpisodes episodes
    EXPECT_NEAR(surv * kEpisodes, std::round(surv * kEpisodes), 1e-4);
    EXPECT_NEAR(esr * kEpisodes, std::round(esr * kEpisodes), 1e-4);
    // a surviving episode lives kSteps steps, a fallen one fewer
    EXPECT_GE(alive, surv * kSteps - 1e-3);
    EXPECT_LE(alive, surv * kSteps + (1 - surv) * (kSteps - 1) + 1e-3);
    // the steps after a fall count 100% each in EPTE-SP
    EXPECT_GE(vx, 1.0 - alive / kSteps - 1e-4);
    EXPECT_GE(wz, 1.0 - alive / kSteps - 1e-4);
    // success: more than 900 alive steps (never in 50-step episodes)
    EXPECT_EQ(csv.rows[i].back(), "0");
    EXPECT_EQ(esr, 0.0);
    successes += csv.rows[i].back() == "1";
    sums[0] += vx, sums[1] += wz, sums[2] += surv, sums[3] += csv.num(i, "mean_reward");
    // the printed table's row: the same figures in percent
    const std::string name = csv.rows[i][1];
    const size_t at = r.out.find(name + " ");
    ASSERT_NE(at, std::string::npos) << r.out;
    std::istringstream row(r.out.substr(at + name.size()));
    double episodes, pvx, pwz, psurv, palive, preward;
    char pct;
    row >> episodes >> pvx >> pct >> pwz >> pct >> psurv >> pct >> palive >> preward;
    EXPECT_EQ(episodes, kEpisodes);
    EXPECT_NEAR(pvx, 100 * vx, 0.051);
    EXPECT_NEAR(pwz, 100 * wz, 0.051);
    EXPECT_NEAR(psurv, 100 * surv, 0.051);
    EXPECT_NEAR(palive, alive, 0.051);
    EXPECT_NEAR(preward, csv.num(i, "mean_reward"), 5e-4 + 1e-5 * std::abs(preward));
  }
  // the JSON: the counts of the flags, the summary the mean of the rows
  std::ifstream js(dir / "model_2_eval.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  const double n = double(tasks.size());
  EXPECT_EQ(j["iteration"], 2);
  EXPECT_EQ(j["tasks"], tasks.size());
  EXPECT_EQ(j["episodes_per_task"], kEpisodes);
  EXPECT_NEAR(j["success_rate"].get<double>(), successes / n, 1e-12);
  EXPECT_NEAR(j["mean_epte_sp_vx"].get<double>(), sums[0] / n, 1e-5);
  EXPECT_NEAR(j["mean_epte_sp_wz"].get<double>(), sums[1] / n, 1e-5);
  EXPECT_NEAR(j["mean_survival"].get<double>(), sums[2] / n, 1e-5);
  EXPECT_NEAR(j["mean_reward"].get<double>(), sums[3] / n, 1e-5 * (1 + std::abs(sums[3] / n)));
  std::smatch m;
  const std::regex summary("success rate ([0-9.]+) \\(([0-9]+) of ([0-9]+) tasks\\); mean EPTE-SP vx ([0-9.]+)%");
  ASSERT_TRUE(std::regex_search(r.out, m, summary)) << r.out;
  EXPECT_EQ(std::stoi(m[2]), successes);
  EXPECT_EQ(std::stoul(m[3]), tasks.size());
  EXPECT_NEAR(std::stod(m[4]), 100 * sums[0] / n, 0.051);
}

TEST(CmdEval, FiguresOfARoughTerrainRunAreConsistent) {
  const std::string logs = testing::TempDir() + "/herd_cmd_eval_logs";
  fs::remove_all(logs);
  const Result t = run("train --task exp_b_terrains --logs " + logs + " --run_name walk" + kTiny);
  ASSERT_EQ(t.status, 0) << t.out;
  fs::path dir;
  for (const auto& d : fs::directory_iterator(fs::path(logs) / "exp_b_terrains")) dir = d.path();
  ASSERT_TRUE(fs::exists(dir / "model_2.ckpt"));

  // stiff motors and a barely trained policy: the robots stand through every episode
  const std::vector<int> tasks = {4, 0, 1, 2};  // rough, stairs down, stairs up, slope up
  const std::string eval = "eval --experiment exp_b_terrains --logs " + logs + " --episodes " +
                           std::to_string(kEpisodes) + " --tasks 4,0-2 --load_run ";
  Result e = run(eval + dir.filename().string());
  ASSERT_EQ(e.status, 0) << e.out;
  Csv csv;
  check_eval(dir, e, tasks, csv);
  for (size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_EQ(csv.num(i, "survival"), 1.0) << csv.rows[i][1];
    EXPECT_EQ(csv.num(i, "mean_alive_steps"), kSteps) << csv.rows[i][1];
  }
  EXPECT_EQ(csv.rows[0][csv.col("terrain")], "rough");
  EXPECT_EQ(csv.rows[1][csv.col("terrain")], "stairs_down");

  // the same policy with limp motors (kp = kd = 0 in the run's config): every episode falls
  const fs::path limp = fs::path(logs) / "exp_b_terrains" / "limp";
  fs::create_directories(limp);
  fs::copy_file(dir / "model_2.ckpt", limp / "model_2.ckpt");
  std::ifstream in(dir / "config.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string before = text;
  text = std::regex_replace(text, std::regex("\n  kp: [0-9.e+-]+\n"), "\n  kp: 0\n");
  text = std::regex_replace(text, std::regex("\n  kd: [0-9.e+-]+\n"), "\n  kd: 0\n");
  ASSERT_NE(text, before);
  std::ofstream(limp / "config.yaml") << text;
  e = run(eval + "limp");
  ASSERT_EQ(e.status, 0) << e.out;
  check_eval(limp, e, tasks, csv);
  for (size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_EQ(csv.num(i, "survival"), 0.0) << csv.rows[i][1];
    EXPECT_LT(csv.num(i, "mean_alive_steps"), kSteps) << csv.rows[i][1];
  }
}

}  // namespace
