// herd eval: every task of a run's task space, `--episodes` full episodes each with the mean action;
// per task: EPTE-SP of v_x and w_z (SPEC §6, curriculum/metrics.h), survival (no fall in the whole
// episode), mean alive steps, mean reward. Observation noise and pushes are off. For experiment A the
// tasks are the 0.5 m/s bins of |v_x*|. Writes eval_<iteration>.csv into the run folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "curriculum/metrics.h"
#include "robot/anymal_d.h"
#include "tools/command.h"
#include "tools/support/train_loop.h"

namespace {

struct Options {
  std::string load_run, experiment = "flat", logs = "logs";
  int checkpoint = -1, episodes = 16;
  uint64_t seed = 7;
};

void run(const Options& o) {
  const std::string dir = tools::find_run(o.logs, o.experiment, o.load_run);
  const std::string ckpt = tools::find_checkpoint(dir, o.checkpoint);
  tools::TrainConfig cfg = tools::load_run_config(dir);
  cfg.env.noise.enabled = false;
  cfg.env.randomization.push = false;
  tools::EvalTaskSource source(cfg.tasks, o.episodes);
  const int ntask = source.space().num_tasks();
  const int n = ntask * o.episodes;
  const terrain::TerrainSet terrain(terrain::LayoutParams{}, source.terrain_keys(), cfg.seed);
  const sim::Model model = robot::load_anymal_d();
  rl::Locomotion env(cfg.env, model, terrain, n, o.seed, source, cfg.num_threads);
  auto ppo = tools::load_policy(cfg, n, env.num_obs(), ckpt);
  std::printf("policy %s: %d tasks x %d episodes (%d envs)\n", ckpt.c_str(), ntask, o.episodes, n);
  // each env runs its first episode; a fall ends the steps fed to its tracker
  std::vector<curriculum::EpisodeTracker> trackers(n);
  std::vector<char> finished(n, 0);
  for (int e = 0; e < n; ++e) trackers[e].reset(e / o.episodes);
  curriculum::MetricsAggregator agg(ntask);
  env.reset();
  const int K = env.max_episode_length();
  int left = n;
  for (int k = 0; k < K && left > 0; ++k) {
    env.step(ppo->act_inference(env.observations(), n));
    for (int e = 0; e < n; ++e) {
      if (finished[e]) continue;
      const rl::StepTrace& t = env.trace(e);
      if (!t.terminated) trackers[e].add_step(t.command[0], t.lin_vel_b[0], t.command[2], t.ang_vel_b[2], env.rewards()[e]);
      if (t.done) {
        agg.add(trackers[e].finish(K));
        finished[e] = 1;
        --left;
      }
    }
  }
  const std::string out = (std::filesystem::path(dir) / (std::filesystem::path(ckpt).stem().string() + "_eval.csv")).string();
  std::ofstream csv(out);
  csv << "task,name,episodes,epte_sp_vx,epte_sp_wz,survival,mean_alive_steps,mean_reward\n";
  std::printf("%-28s %8s %10s %10s %9s %10s %10s\n", "task", "episodes", "EPTE-SP vx", "EPTE-SP wz", "survival", "alive", "reward");
  for (int t = 0; t < ntask; ++t) {
    const curriculum::TaskMetrics m = agg.task(t);
    const std::string name = source.space().task_name(t);
    std::printf("%-28s %8ld %9.1f%% %9.1f%% %8.1f%% %10.1f %10.3f\n", name.c_str(), m.episodes, 100 * m.mean_epte_vx,
                100 * m.mean_epte_wz, 100 * m.survival_rate, m.mean_alive_steps, m.mean_reward);
    csv << t << ",\"" << name << "\"," << m.episodes << "," << m.mean_epte_vx << "," << m.mean_epte_wz << ","
        << m.survival_rate << "," << m.mean_alive_steps << "," << m.mean_reward << "\n";
  }
  if (!csv) throw std::runtime_error("cannot write " + out);
  std::printf("wrote %s\n", out.c_str());
}

const bool registered = tools::register_command("eval", "per-task EPTE-SP and survival of a trained policy", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/ (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt (default: the newest)");
  sub.add_option("--episodes", o->episodes, "episodes per task")->capture_default_str();
  sub.add_option("--experiment", o->experiment, "experiment folder under the logs")->capture_default_str();
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.add_option("--seed", o->seed, "seed of spawns and commands")->capture_default_str();
  sub.callback([o] { run(*o); });
});

}  // namespace
