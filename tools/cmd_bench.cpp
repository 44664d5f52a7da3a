// herd bench: Herd's batched engine against MuJoCo 2.2.2 on the same scenes in one run
// (tools/support/bench.h), or with --ppo PPO's update per backend against the FMA peak
// (tools/support/ppo_bench.h): a table on stdout, progress on stderr, JSON with --json.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "tools/command.h"
#include "tools/support/bench.h"
#include "tools/support/ppo_bench.h"

namespace {

struct Options {
  bool quick = false;
  bool profile = false;
  bool ppo = false;
  std::string ppo_networks, ppo_backends, ppo_envs, ppo_epochs;
  std::string json;
  std::string scenes, envs, threads, policy_envs;
  std::string repeats, steps, cell_seconds, cell_budget, settle, prototypes, noise, seed;
};

std::vector<std::string> split(const std::string& flag, const std::string& list) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = list.find(',', at);
    out.push_back(list.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (out.back().empty()) throw std::invalid_argument(flag + " '" + list + "' has an empty entry");
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

long long parse_int(const std::string& flag, const std::string& s) {
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || x < -(1LL << 40) || x > (1LL << 40))
    throw std::invalid_argument(flag + " '" + s + "' is not an integer");
  return x;
}

double parse_double(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(x)) throw std::invalid_argument(flag + " '" + s + "' is not a finite number");
  return x;
}

// a comma-separated list of ints; the range check names the flag and the value
std::vector<int> parse_ints(const std::string& flag, const std::string& list, int lo) {
  std::vector<int> out;
  for (const std::string& s : split(flag, list)) {
    const long long x = parse_int(flag, s);
    if (x < lo || x > (1 << 20))
      throw std::invalid_argument(flag + " " + s + " must be in [" + std::to_string(lo) + ", " + std::to_string(1 << 20) + "]");
    out.push_back(int(x));
  }
  return out;
}

int parse_count(const std::string& flag, const std::string& s, int lo) {
  const long long x = parse_int(flag, s);
  if (x < lo || x > 10000000)
    throw std::invalid_argument(flag + " " + s + " must be in [" + std::to_string(lo) + ", 10000000]");
  return int(x);
}

tools::BenchOptions resolve(const Options& a) {
  tools::BenchOptions o = a.quick ? tools::quick_bench_options() : tools::full_bench_options();
  if (!a.scenes.empty()) {
    o.scenes.clear();
    for (const std::string& s : split("--scenes", a.scenes)) {
      try {
        o.scenes.push_back(tools::parse_bench_scene(s));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string("--scenes: ") + e.what());
      }
    }
  }
  if (!a.envs.empty()) o.envs = parse_ints("--envs", a.envs, 1);
  if (!a.threads.empty()) o.threads = parse_ints("--threads", a.threads, 1);
  if (!a.policy_envs.empty()) o.policy_envs = a.policy_envs == "none" ? std::vector<int>{} : parse_ints("--policy-envs", a.policy_envs, 1);
  if (!a.repeats.empty()) o.repeats = parse_count("--repeats", a.repeats, 1);
  if (!a.steps.empty()) o.steps = parse_count("--steps", a.steps, 1);
  if (!a.settle.empty()) o.settle_steps = parse_count("--settle", a.settle, 0);
  if (!a.prototypes.empty()) o.prototypes = parse_count("--prototypes", a.prototypes, 1);
  if (!a.cell_seconds.empty()) o.cell_seconds = parse_double("--cell-seconds", a.cell_seconds);
  if (!a.cell_budget.empty()) o.cell_budget = parse_double("--cell-budget", a.cell_budget);
  if (!a.noise.empty()) o.noise = parse_double("--noise", a.noise);
  if (!a.seed.empty()) {
    const long long s = parse_int("--seed", a.seed);
    if (s < 0) throw std::invalid_argument("--seed " + a.seed + " must be >= 0");
    o.seed = std::uint64_t(s);
  }
  o.profile = a.profile;
  tools::check_bench_options(o);
  return o;
}

tools::PpoBenchOptions resolve_ppo(const Options& a) {
  tools::PpoBenchOptions o;
  if (!a.ppo_networks.empty()) o.networks = split("--ppo-networks", a.ppo_networks);
  if (!a.ppo_backends.empty()) {
    o.backends.clear();
    for (const std::string& b : split("--ppo-backends", a.ppo_backends)) {
      if (b == "eigen") o.backends.push_back(rl::Backend::Eigen);
      else if (b == "onednn") o.backends.push_back(rl::Backend::Onednn);
      else throw std::invalid_argument("--ppo-backends: '" + b + "' is not eigen or onednn");
    }
  }
  if (!a.threads.empty()) o.threads = parse_ints("--threads", a.threads, 1);
  if (!a.repeats.empty()) o.repeats = parse_count("--repeats", a.repeats, 1);
  if (!a.ppo_envs.empty()) o.num_envs = parse_count("--ppo-envs", a.ppo_envs, 1);
  if (!a.ppo_epochs.empty()) o.epochs = parse_count("--ppo-epochs", a.ppo_epochs, 1);
  if (a.quick) o.epochs = 1;
  return o;
}

void write_json(const std::string& path, const nlohmann::json& j) {
  std::ofstream f(path, std::ios::trunc);
  f << j.dump(2) << "\n";
  if (!f) throw std::runtime_error("--json " + path + ": writing failed");
}

void run(const Options& a) {
  if (!a.json.empty()) {
    std::ofstream probe(a.json, std::ios::app);
    if (!probe) throw std::runtime_error("--json " + a.json + ": cannot open the file for writing");
  }
  if (a.ppo) {
    const tools::PpoBenchReport r = tools::run_ppo_bench(resolve_ppo(a), [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());
      std::fflush(stderr);
    });
    std::printf("%s", tools::ppo_bench_table(r).c_str());
    std::fflush(stdout);
    if (!a.json.empty()) write_json(a.json, tools::ppo_bench_json(r));
    return;
  }
  const tools::BenchOptions o = resolve(a);
  // fail on an unwritable --json before minutes of measuring
  if (!a.json.empty()) {
    std::ofstream probe(a.json, std::ios::app);
    if (!probe) throw std::runtime_error("--json " + a.json + ": cannot open the file for writing");
  }
  const sim::Model m = robot::load_anymal_d();
  const tools::BenchReport r = tools::run_bench(m, o, a.quick, [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  });
  std::printf("%s", tools::bench_table(r).c_str());
  std::fflush(stdout);
  if (!a.json.empty()) write_json(a.json, tools::bench_json(r));
}

const bool registered = tools::register_command(
    "bench",
    "Herd's batched engine vs MuJoCo 2.2.2 on the same scenes: physics steps/s, ratio per core, policy step",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.footer(
          "Scenes flat, rough (level 3), stairs (stairs_up level 2) and no_contacts (flat, contacts off); "
          "64 prototype robots per scene are dropped, settled 1 s by each engine, and cloned to N envs; "
          "targets = default pose + U(-0.1, 0.1) rad, redrawn every 4 steps, the same table for both engines. "
          "Each cell (scene, envs, threads) alternates repetitions of Herd (sim::Engine) and MuJoCo "
          "(N mjData, T std::threads, fixed partition) and reports medians (wall clock and CPU time); an engine "
          "stops repeating once its repetitions in the cell sum past --cell-budget (after at least one). A "
          "repetition steps every env the same number of times: --steps, or as many as make it last about "
          "--cell-seconds, at least one (MuJoCo at 16384 envs: one step per env, ~1-2 s). Full run: "
          "envs 1,64,1024,4096,16384, 5 repetitions of ~0.3 s, policy step at 4096 and 16384 envs; --quick: envs "
          "1,64,4096, 16 prototypes, 3 repetitions of ~0.1 s within 1.5 s, policy step at 4096 envs.");
      sub.add_flag("--quick", o->quick, "fewer sizes (1, 64, 4096 envs), 16 prototypes, shorter repetitions; "
                                        "with --ppo one learning epoch per update");
      sub.add_flag("--ppo", o->ppo,
                   "PPO's update instead (flat [128,128,128] 48 obs and exp_c [512,256,128] 323 obs, 4096 envs, "
                   "24,576-sample minibatches) per backend and --threads: seconds, GFLOP/s, fraction of an FMA "
                   "loop's GFLOP/s on the same threads in the same run; the minibatch's products timed apart");
      sub.add_option("--ppo-networks", o->ppo_networks, "with --ppo: comma list of flat, exp_c (default both)");
      sub.add_option("--ppo-backends", o->ppo_backends, "with --ppo: comma list of eigen, onednn (default both)");
      sub.add_option("--ppo-envs", o->ppo_envs, "with --ppo: envs of the rollout (default 4096)");
      sub.add_option("--ppo-epochs", o->ppo_epochs, "with --ppo: learning epochs per update (default 5)");
      sub.add_flag("--profile", o->profile,
                   "also time Herd's stages (sim::EngineProfile) in one extra repetition per scene at the largest "
                   "--envs, 1 thread");
      sub.add_option("--json", o->json, "write the results as JSON to this file");
      sub.add_option("--scenes", o->scenes, "comma list of flat, rough, stairs, no_contacts (default: all)");
      sub.add_option("--envs", o->envs, "comma list of env counts (default 1,64,1024,4096,16384; quick 1,64,4096)");
      sub.add_option("--threads", o->threads, "comma list of thread counts (default 1,2)");
      sub.add_option("--policy-envs", o->policy_envs,
                     "env counts of Herd's policy-step measurement, or none (default 4096,16384; quick 4096)");
      sub.add_option("--repeats", o->repeats, "timed repetitions per engine and cell (default 5; quick 3)");
      sub.add_option("--steps", o->steps, "physics steps per env per repetition (default: from --cell-seconds)");
      sub.add_option("--cell-seconds", o->cell_seconds, "aimed length of one repetition, s (default 0.3; quick 0.1)");
      sub.add_option("--cell-budget", o->cell_budget,
                     "s: an engine stops repeating in a cell once its repetitions sum past this, after at least "
                     "one (default 15; quick 1.5)");
      sub.add_option("--settle", o->settle, "physics steps the prototypes settle after the drop (default 200)");
      sub.add_option("--prototypes", o->prototypes, "distinct settled robots per scene (default 64)");
      sub.add_option("--noise", o->noise, "target noise half width, rad (default 0.1)");
      sub.add_option("--seed", o->seed, "seed of the fields, spawns and targets (default 1)");
      sub.callback([o] { run(*o); });
    });

}  // namespace
