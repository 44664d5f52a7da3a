// `herd experiment`: a grid of training runs (curriculum methods x seeds) of one task, one run after
// another, then the evaluation of every run's last checkpoint and the figures.
//
// Folder logs/<experiment_name>/<name>/ (name: a timestamp unless given):
//   experiment.json          the grid: task, config file, overrides, methods, seeds, task names, and per
//                            run its folder, wall times and eval figures (rewritten after every run)
//   summary.csv              method,seed,iterations,train_seconds,eval_seconds,success_rate,
//                            mean_epte_sp_vx,mean_epte_sp_wz,mean_survival,mean_reward (per run; means
//                            over the evaluated tasks)
//   methods.csv              the same per method, means over its seeds (also printed at the end)
//   <method>_seed<s>/        a `herd train` run folder (config.yaml, metrics.csv, curriculum.csv,
//                            stages.csv, model_<it>.ckpt, train.log) with model_<it>_eval.csv / .json
//   figures/*.png            tools/plot_experiment.py (Debian's python3-matplotlib)
// Continuing a grid (`--dir` an existing experiment folder): runs with their last checkpoint and eval
// are kept, a run with its last checkpoint but no eval is evaluated, a partial run is trained again.
#pragma once
#include <ostream>
#include <string>
#include <vector>

namespace rl {

struct ExperimentOptions {
  std::string task;                  // rl/tasks/<task>.yaml, or
  std::string config;                // a config file of one's own
  std::vector<std::string> methods = {"lp", "alp", "plr", "lrpc", "sc", "uniform"};
  std::vector<unsigned long long> seeds = {1, 2, 3};
  std::vector<std::string> overrides;  // key.path=value for every run (applied before method and seed)
  std::string logs_root = "logs";
  std::string name;                  // experiment folder name ("": a timestamp)
  std::string dir;                   // an existing experiment folder to continue ("": a new one)
  int eval_episodes = 16;            // per task
  int eval_num_envs = 0;             // envs stepped at once in eval (0: all)
  bool plot = true;
  bool verbose = false;              // each run's per-iteration block on the console (always in train.log)
  std::ostream* out = nullptr;
};

struct ExperimentRun {
  std::string method, dir;
  unsigned long long seed = 0;
  long iterations = 0;
  double train_seconds = 0, eval_seconds = 0;
  double success_rate = 0, mean_epte_vx = 0, mean_epte_wz = 0, mean_survival = 0, mean_reward = 0;
};

struct ExperimentResult {
  std::string dir;
  std::vector<ExperimentRun> runs;
  bool plotted = false;
  std::string plot_message;  // why the figures were not drawn, or where they are
};

ExperimentResult run_experiment(const ExperimentOptions& opt);

// the Python interpreter that imports matplotlib (/usr/bin/python3 first, Debian's), "" when none does
std::string find_plot_python();
// tools/plot_experiment.py in the source tree
std::string plot_script_path();
// runs the plotting script on an experiment folder; false (and why in message) when no Python with
// matplotlib is installed; throws std::runtime_error when the script fails
bool plot_experiment(const std::string& dir, std::string& message);

}  // namespace rl
