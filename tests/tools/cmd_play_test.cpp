// herd play end to end (popen) on a tiny run trained on rough ground: one row per simulated second
// whose figures are the means of what the task's envs did, replayed here from the same checkpoint,
// config and seeds (base velocities, tracking errors, the base's height above the ground, falls).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "base/thread_pool.h"
#include "rl/locomotion.h"
#include "rl/runner/play.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "robot/anymal_d.h"
#include "terrain/layout.h"
#include "tests/support/herd_run.h"

namespace fs = std::filesystem;

namespace {

using Result = test_support::HerdRun;
Result run(const std::string& args) { return test_support::herd(args); }

// the rows of play's table: t, vx, vy, wz, |e_vxy|, |e_wz|, height, falls, envs
std::vector<std::array<double, 9>> table_rows(const std::string& out) {
  std::vector<std::array<double, 9>> rows;
  std::istringstream in(out);
  bool body = false;
  for (std::string line; std::getline(in, line);) {
    if (line.find("t [s]") != std::string::npos) {
      body = true;
      continue;
    }
    if (!body) continue;
    std::istringstream row(line);
    std::array<double, 9> r{};
    for (double& x : r) row >> x;
    if (row) rows.push_back(r);
  }
  return rows;
}

TEST(CmdPlay, RowsAreTheMeansOfTheEnvsPerSecond) {
  const std::string logs = testing::TempDir() + "/herd_cmd_play_logs";
  fs::remove_all(logs);
  const Result t = run("train --task flat --num_envs 4 --max_iterations 1 --logs " + logs +
                       " num_threads=1 env.episode_length_s=1 ppo.num_steps_per_env=8 ppo.num_mini_batches=1"
                       " ppo.num_learning_epochs=1 'ppo.actor_hidden=[16]' 'ppo.critic_hidden=[16]'"
                       " 'tasks.terrain=[rough]' tasks.terrain_level=3");
  ASSERT_EQ(t.status, 0) << t.out;
  const std::string dir = rl::find_run(logs, "flat", "");
  const std::string ckpt = rl::find_checkpoint(dir, -1);
  const std::array<double, 3> cmd = {0.5, -0.2, 0.3};
  const int n = 3;
  const Result p = run("play --logs " + logs + " --command 0.5,-0.2,0.3 --seconds 1.5 --num_envs 3 --seed 4");
  ASSERT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("3 envs, command vx 0.50 vy -0.20 wz 0.30"), std::string::npos) << p.out;
  const std::vector<std::array<double, 9>> rows = table_rows(p.out);
  ASSERT_EQ(rows.size(), 2u) << p.out;  // 1.0 s and the last half second

  // the same envs: the run's inference config, its first terrain, play's seed
  const rl::TrainConfig cfg = rl::load_inference_config(dir);
  const terrain::TerrainKey key{terrain::TerrainType::Rough, 3};
  rl::FixedCommandSource source(cmd, key);
  const terrain::TerrainSet ts(terrain::LayoutParams{}, {key}, cfg.seed);
  const sim::Model model = robot::load_anymal_d();
  base::ThreadPool pool(1);
  rl::Locomotion env(cfg.env, model, ts, n, 4, source, pool);
  auto ppo = rl::load_policy(cfg, n, env.num_obs(), ckpt, pool);
  env.reset();
  std::array<double, 9> sum{};
  int row = 0, steps = 0;
  double ground_gap = 0.0;  // the ground's mean height under the bases: what sets world z apart
  for (int k = 1; k <= 75; ++k) {
    env.step(ppo->act_inference(env.observations(), n));
    for (int e = 0; e < n; ++e) {
      const rl::StepTrace& tr = env.trace(e);
      const float* q = env.q(e);
      const double ground = env.field(e).height(q[0], q[1]);
      sum[1] += tr.lin_vel_b[0], sum[2] += tr.lin_vel_b[1], sum[3] += tr.ang_vel_b[2];
      sum[4] += std::hypot(cmd[0] - tr.lin_vel_b[0], cmd[1] - tr.lin_vel_b[1]);
      sum[5] += std::abs(cmd[2] - tr.ang_vel_b[2]);
      sum[6] += q[2] - ground;
      sum[7] += tr.terminated;
      ground_gap += ground;
      ++steps;
    }
    if (k % 50 != 0 && k != 75) continue;
    SCOPED_TRACE(k);
    const std::array<double, 9>& r = rows[size_t(row++)];
    EXPECT_NEAR(r[0], 0.02 * k, 1e-9);
    for (int c = 1; c <= 6; ++c) EXPECT_NEAR(r[size_t(c)], sum[size_t(c)] / (n * (k % 50 ? 25 : 50)), 1.5e-3) << "column " << c;
    EXPECT_EQ(r[7], sum[7]);
    EXPECT_EQ(r[8], n);
    // a standing robot above rough ground, not under it
    EXPECT_GT(r[6], 0.3);
    EXPECT_LT(r[6], 0.65);
    sum = {};
  }
  EXPECT_EQ(steps, 75 * n);
  EXPECT_GT(ground_gap / steps, 0.01);  // the ground under the bases is not at 0
}

}  // namespace
