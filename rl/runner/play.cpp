// A trained policy on one fixed command (see play.h).
#include "rl/runner/play.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "base/thread_pool.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "robot/anymal_d.h"
#include "terrain/generators.h"

namespace rl {

FixedCommandSource::FixedCommandSource(const std::array<double, 3>& cmd, terrain::TerrainKey key) {
  for (int a = 0; a < 3; ++a) info_.command[a] = {cmd[a], cmd[a], false};
  info_.terrain = key;
}

rl::TaskInfo FixedCommandSource::task_info(int task) const {
  if (task != 0) throw std::out_of_range("task id " + std::to_string(task) + ": the fixed command has task 0 only");
  return info_;
}

namespace {

void print_row(std::ostream& out, const PlaySecond& s, int num_envs) {
  out << fmt::format("{:6.1f} {:8.3f} {:8.3f} {:8.3f} {:8.3f} {:8.3f} {:8.3f} {:7d} {:6d}\n", s.t, s.vx, s.vy, s.wz,
                     s.err_vxy, s.err_wz, s.height, s.falls, num_envs);
}

}  // namespace

std::vector<PlaySecond> play_run(const std::string& run_dir, const std::string& ckpt, const PlayOptions& o) {
  if (o.num_envs < 1) throw std::invalid_argument("play: num_envs must be >= 1, not " + std::to_string(o.num_envs));
  if (!(o.seconds > 0)) throw std::invalid_argument("play: seconds must be > 0");
  if (o.steps < 0) throw std::invalid_argument("play: steps must be >= 0, not " + std::to_string(o.steps));
  const TrainConfig cfg = load_inference_config(run_dir);
  const terrain::TerrainKey key = terrain::normalize(
      o.terrain ? *o.terrain
                : terrain::TerrainKey{terrain::parse_terrain_type(cfg.tasks.terrain.front()), cfg.tasks.terrain_level});
  FixedCommandSource source(o.command, key);
  const terrain::TerrainSet terrain(terrain::LayoutParams{}, {key}, cfg.seed);
  const sim::Model model = robot::load_anymal_d();
  base::ThreadPool pool(cfg.num_threads);
  rl::Locomotion env(cfg.env, model, terrain, o.num_envs, o.seed, source, pool);
  auto ppo = load_policy(cfg, o.num_envs, env.num_obs(), ckpt, pool);
  const std::array<double, 3>& cmd = o.command;
  if (o.out)
    *o.out << fmt::format("policy {}, {} envs, command vx {:.2f} vy {:.2f} wz {:.2f}\n", ckpt, o.num_envs, cmd[0], cmd[1], cmd[2])
           << fmt::format("terrain {} level {}\n", terrain::terrain_type_name(key.type), key.level)
           << fmt::format("{:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7} {:>6}\n", "t [s]", "vx", "vy", "wz", "|e_vxy|",
                          "|e_wz|", "height", "falls", "alive");
  env.reset();
  if (o.observer) o.observer->begin(model, terrain.field(key), key, env.policy_dt());
  const int per_second = int(std::lround(1.0 / env.policy_dt()));
  const int steps = o.steps > 0 ? o.steps : int(std::lround(o.seconds / env.policy_dt()));
  std::vector<PlaySecond> seconds;
  PlaySecond sum;
  long n = 0;
  for (int k = 1; k <= steps; ++k) {
    env.step(ppo->act_inference(env.observations(), o.num_envs));
    if (o.observer) {
      const float* q = env.q(0);
      o.observer->frame({k, k * env.policy_dt(), std::vector<double>(q, q + 7 + kNumActions), env.trace(0)});
    }
    for (int e = 0; e < o.num_envs; ++e) {
      const rl::StepTrace& t = env.trace(e);
      sum.vx += t.lin_vel_b[0], sum.vy += t.lin_vel_b[1], sum.wz += t.ang_vel_b[2];
      sum.err_vxy += std::hypot(t.command[0] - t.lin_vel_b[0], t.command[1] - t.lin_vel_b[1]);
      sum.err_wz += std::abs(t.command[2] - t.ang_vel_b[2]);
      const float* q = env.q(e);
      sum.height += q[2] - double(env.field(e).height(q[0], q[1]));
      sum.falls += t.terminated;
      ++n;
    }
    if (k % per_second == 0 || k == steps) {
      const PlaySecond s = {k * env.policy_dt(), sum.vx / n, sum.vy / n, sum.wz / n, sum.err_vxy / n, sum.err_wz / n,
                            sum.height / n, sum.falls};
      if (o.out) print_row(*o.out, s, o.num_envs);
      seconds.push_back(s);
      sum = PlaySecond{};
      n = 0;
    }
  }
  return seconds;
}

}  // namespace rl
