// herd play: run a trained policy on a fixed command and print tracking statistics per second of
// simulated time (legged_gym's play.py, without a viewer). Observation noise and pushes are off.
//   herd play --load_run R [--checkpoint C] --command vx,vy,wz [--seconds 10] [--num_envs 16]
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "robot/anymal_d.h"
#include "tools/command.h"
#include "rl/runner/train_loop.h"

namespace {

struct Options {
  std::string load_run, experiment = "flat", logs = "logs", command;
  int checkpoint = -1, num_envs = 16;
  double seconds = 10.0;
  uint64_t seed = 1;
};

std::array<double, 3> parse_command(const std::string& text) {
  std::array<double, 3> c{};
  std::stringstream ss(text);
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    if (i >= 3) throw std::invalid_argument("--command '" + text + "': expected vx,vy,wz (three numbers)");
    try {
      size_t used = 0;
      c[i] = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(c[i])) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument("--command '" + text + "': '" + item + "' is not a number");
    }
    ++i;
  }
  if (i != 3) throw std::invalid_argument("--command '" + text + "': expected vx,vy,wz (three numbers)");
  return c;
}

void run(const Options& o) {
  const std::array<double, 3> cmd = parse_command(o.command);
  if (o.num_envs < 1) throw std::invalid_argument("--num_envs must be >= 1");
  if (!(o.seconds > 0)) throw std::invalid_argument("--seconds must be > 0");
  const std::string dir = rl::find_run(o.logs, o.experiment, o.load_run);
  const std::string ckpt = rl::find_checkpoint(dir, o.checkpoint);
  rl::TrainConfig cfg = rl::load_run_config(dir);
  cfg.env.noise.enabled = false;
  cfg.env.randomization.push = false;
  const terrain::TerrainKey key =
      terrain::normalize({terrain::parse_terrain_type(cfg.tasks.terrain.front()), cfg.tasks.terrain_level});
  rl::FixedCommandSource source(cmd, key);
  const terrain::TerrainSet terrain(terrain::LayoutParams{}, {key}, cfg.seed);
  const sim::Model model = robot::load_anymal_d();
  rl::Locomotion env(cfg.env, model, terrain, o.num_envs, o.seed, source, cfg.num_threads);
  auto ppo = rl::load_policy(cfg, o.num_envs, env.num_obs(), ckpt);
  std::printf("policy %s, %d envs, command vx %.2f vy %.2f wz %.2f\n", ckpt.c_str(), o.num_envs, cmd[0], cmd[1], cmd[2]);
  std::printf("%6s %8s %8s %8s %8s %8s %8s %7s %6s\n", "t [s]", "vx", "vy", "wz", "|e_vxy|", "|e_wz|", "height", "falls", "alive");
  env.reset();
  const int per_second = int(std::lround(1.0 / env.policy_dt()));
  const int steps = int(std::lround(o.seconds / env.policy_dt()));
  double s_vx = 0, s_vy = 0, s_wz = 0, s_exy = 0, s_ewz = 0, s_h = 0;
  long n = 0, falls = 0;
  for (int k = 1; k <= steps; ++k) {
    env.step(ppo->act_inference(env.observations(), o.num_envs));
    for (int e = 0; e < o.num_envs; ++e) {
      const rl::StepTrace& t = env.trace(e);
      s_vx += t.lin_vel_b[0], s_vy += t.lin_vel_b[1], s_wz += t.ang_vel_b[2];
      s_exy += std::hypot(t.command[0] - t.lin_vel_b[0], t.command[1] - t.lin_vel_b[1]);
      s_ewz += std::abs(t.command[2] - t.ang_vel_b[2]);
      s_h += env.base_height(e);
      falls += t.terminated;
      ++n;
    }
    if (k % per_second == 0 || k == steps) {
      const double t = k * env.policy_dt();
      std::printf("%6.1f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %7ld %6d\n", t, s_vx / n, s_vy / n, s_wz / n, s_exy / n, s_ewz / n,
                  s_h / n, falls, o.num_envs);
      s_vx = s_vy = s_wz = s_exy = s_ewz = s_h = 0;
      n = 0;
      falls = 0;
    }
  }
}

const bool registered = tools::register_command("play", "run a trained policy on a fixed command, tracking statistics per second", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/ (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt (default: the newest)");
  sub.add_option("--command", o->command, "vx,vy,wz: the velocity command (m/s, m/s, rad/s)")->required();
  sub.add_option("--experiment", o->experiment, "experiment folder under the logs")->capture_default_str();
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.add_option("--seconds", o->seconds, "simulated seconds")->capture_default_str();
  sub.add_option("--num_envs", o->num_envs, "envs run side by side (statistics are their means)")->capture_default_str();
  sub.add_option("--seed", o->seed, "seed of spawns")->capture_default_str();
  sub.callback([o] { run(*o); });
});

}  // namespace
