// herd eval: every task of a run's task space (or a list of them), `--episodes` full episodes each with
// the mean action; per task EPTE-SP of v_x and w_z, survival, mean alive steps, mean reward and success
// (rl/runner/evaluate.h); the success rate over the evaluated tasks. Writes model_<it>_eval.csv and
// model_<it>_eval.json into the run folder.
#include <climits>
#include <iostream>
#include <memory>
#include <string>

#include "curriculum/task_space.h"
#include "rl/runner/config.h"
#include "rl/runner/evaluate.h"
#include "rl/runner/run_folder.h"
#include "tools/command.h"

namespace {

struct Options {
  std::string load_run, experiment = "flat", logs = "logs", tasks = "all";
  int checkpoint = -1, episodes = 16, num_envs = 0;
  uint64_t seed = 7;
};

void run(const Options& o) {
  const std::string dir = rl::find_run(o.logs, o.experiment, o.load_run);
  const std::string ckpt = rl::find_checkpoint(dir, o.checkpoint);
  const curriculum::TaskSpace space(rl::task_space_config(rl::load_run_config(dir).tasks));
  rl::EvalOptions eo;
  eo.episodes = o.episodes;
  eo.seed = o.seed;
  eo.tasks = rl::parse_task_list(o.tasks, space.num_tasks());
  eo.max_envs = o.num_envs;
  eo.out = &std::cout;
  rl::evaluate_run(dir, ckpt, eo);
}

const bool registered = tools::register_command("eval", "per-task EPTE-SP, survival and success of a trained policy", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/, or a path (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt (default: the newest)")->check(CLI::Range(0, INT_MAX));
  sub.add_option("--tasks", o->tasks, "'all' or task ids and ranges, e.g. 0,3,5-7")->capture_default_str();
  sub.add_option("--episodes", o->episodes, "episodes per task")->capture_default_str()->check(CLI::Range(1, INT_MAX));
  sub.add_option("--num_envs", o->num_envs, "envs stepped at once (0: every task's episodes at once)")
      ->capture_default_str()
      ->check(CLI::Range(0, INT_MAX));
  sub.add_option("--experiment", o->experiment, "experiment folder under the logs")->capture_default_str();
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.add_option("--seed", o->seed, "seed of spawns and commands")->capture_default_str();
  sub.callback([o] { run(*o); });
});

}  // namespace
