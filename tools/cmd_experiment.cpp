// herd experiment: a grid of curriculum methods x seeds of one task, trained one run after another,
// every run evaluated, then the paper's figures (rl/runner/experiment.h, tools/plot_experiment.py).
//   herd experiment --task exp_a_flat --methods lp,alp,plr,lrpc,sc,uniform --seeds 3
//                   [--max_iterations K --num_envs N --name NAME --dir FOLDER ...] [key.path=value ...]
#include <climits>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "curriculum/strategy.h"
#include "rl/runner/experiment.h"
#include "tools/command.h"

namespace {

struct Options {
  std::string task, config, methods = "lp,alp,plr,lrpc,sc,uniform", seed_list, logs = "logs", name, dir;
  int seeds = 3, num_envs = -1, max_iterations = -1, eval_episodes = 16, eval_num_envs = 0;
  bool no_plot = false, verbose = false;
  std::vector<std::string> overrides;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string p; std::getline(ss, p, ',');)
    if (!p.empty()) v.push_back(p);
  return v;
}

void run(const Options& o) {
  rl::ExperimentOptions eo;
  eo.task = o.task;
  eo.config = o.config;
  eo.methods = split(o.methods);
  for (const auto& m : eo.methods) curriculum::strategy_from_name(m);  // names the unknown one
  eo.seeds.clear();
  if (!o.seed_list.empty()) {
    for (const auto& s : split(o.seed_list)) {
      if (s.find_first_not_of("0123456789") != std::string::npos)
        throw std::invalid_argument("--seed_list: '" + s + "' is not a non-negative integer");
      eo.seeds.push_back(std::stoull(s));
    }
  } else {
    if (o.seeds < 1) throw std::invalid_argument("--seeds must be >= 1, not " + std::to_string(o.seeds));
    for (int s = 1; s <= o.seeds; ++s) eo.seeds.push_back(s);
  }
  eo.overrides = o.overrides;
  if (o.num_envs >= 0) eo.overrides.push_back("num_envs=" + std::to_string(o.num_envs));
  if (o.max_iterations >= 0) eo.overrides.push_back("max_iterations=" + std::to_string(o.max_iterations));
  eo.logs_root = o.logs;
  eo.name = o.name;
  eo.dir = o.dir;
  eo.eval_episodes = o.eval_episodes;
  eo.eval_num_envs = o.eval_num_envs;
  eo.plot = !o.no_plot;
  eo.verbose = o.verbose;
  eo.out = &std::cout;
  rl::run_experiment(eo);
}

const bool registered = tools::register_command(
    "experiment", "train a grid of curriculum methods x seeds, evaluate every run, draw the figures", [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--task", o->task, "named task config (rl/tasks/<name>.yaml), e.g. exp_a_flat");
      sub.add_option("--config", o->config, "a YAML config file of your own");
      sub.add_option("--methods", o->methods, "curriculum methods, comma-separated")->capture_default_str();
      sub.add_option("--seeds", o->seeds, "seeds 1..N per method")->capture_default_str()->check(CLI::Range(1, INT_MAX));
      sub.add_option("--seed_list", o->seed_list, "explicit seeds, comma-separated (instead of --seeds)");
      sub.add_option("--num_envs", o->num_envs, "parallel envs of every run")->check(CLI::Range(1, INT_MAX));
      sub.add_option("--max_iterations", o->max_iterations, "PPO iterations of every run")->check(CLI::Range(0, INT_MAX));
      sub.add_option("--eval_episodes", o->eval_episodes, "eval episodes per task")
          ->capture_default_str()
          ->check(CLI::Range(1, INT_MAX));
      sub.add_option("--eval_num_envs", o->eval_num_envs, "envs stepped at once in eval (0: all)")
          ->capture_default_str()
          ->check(CLI::Range(0, INT_MAX));
      sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
      sub.add_option("--name", o->name, "experiment folder name under logs/<experiment>/ (default: a timestamp)");
      sub.add_option("--dir", o->dir, "continue an existing experiment folder (finished runs are kept)");
      sub.add_flag("--no_plot", o->no_plot, "do not draw the figures");
      sub.add_flag("--verbose", o->verbose, "print every run's per-iteration block (always in <run>/train.log)");
      sub.add_option("overrides", o->overrides, "config overrides key.path=value for every run");
      sub.callback([o] { run(*o); });
    });

}  // namespace
