// herd play: run a trained policy on a fixed command and print tracking statistics per second of
// simulated time (legged_gym's play.py, without a viewer). Observation noise and pushes are off.
//   herd play --load_run R [--checkpoint C] --command vx,vy,wz [--seconds 10] [--num_envs 16]
#include <array>
#include <climits>
#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rl/runner/play.h"
#include "rl/runner/run_folder.h"
#include "tools/command.h"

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
  rl::PlayOptions po;
  po.command = parse_command(o.command);
  if (o.num_envs < 1) throw std::invalid_argument("--num_envs must be >= 1");
  if (!(o.seconds > 0)) throw std::invalid_argument("--seconds must be > 0");
  po.num_envs = o.num_envs;
  po.seconds = o.seconds;
  po.seed = o.seed;
  po.out = &std::cout;
  const std::string dir = rl::find_run(o.logs, o.experiment, o.load_run);
  rl::play_run(dir, rl::find_checkpoint(dir, o.checkpoint), po);
}

const bool registered = tools::register_command("play", "run a trained policy on a fixed command, tracking statistics per second", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/ (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt (default: the newest)")->check(CLI::Range(0, INT_MAX));
  sub.add_option("--command", o->command, "vx,vy,wz: the velocity command (m/s, m/s, rad/s)")->required();
  sub.add_option("--experiment", o->experiment, "experiment folder under the logs")->capture_default_str();
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.add_option("--seconds", o->seconds, "simulated seconds")->capture_default_str();
  sub.add_option("--num_envs", o->num_envs, "envs run side by side (statistics are their means)")
      ->capture_default_str()
      ->check(CLI::Range(1, INT_MAX));
  sub.add_option("--seed", o->seed, "seed of spawns")->capture_default_str();
  sub.callback([o] { run(*o); });
});

}  // namespace
