// Run folders and their checkpoints (see run_folder.h).
#include "rl/runner/run_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <vector>

namespace fs = std::filesystem;

namespace rl {

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d_%H-%M-%S", &tm);
  return buf;
}

std::string checkpoint_name(int64_t iteration) { return fmt::format("model_{}.ckpt", iteration); }

std::optional<long> checkpoint_iteration(const std::string& file_name) {
  static const std::regex re("model_([0-9]+)\\.ckpt");
  std::smatch m;
  if (!std::regex_match(file_name, m, re)) return std::nullopt;
  return std::stol(m[1]);
}

std::string find_run(const std::string& logs_root, const std::string& experiment, const std::string& load_run) {
  const fs::path exp = fs::path(logs_root) / experiment;
  if (!load_run.empty() && load_run != "-1") {
    // a run folder name under logs/<experiment>/, or a path to a run folder
    const fs::path p = fs::path(load_run).is_absolute() || fs::is_directory(load_run) ? fs::path(load_run) : exp / load_run;
    if (!fs::is_directory(p)) throw std::invalid_argument("--load_run " + load_run + ": no run folder " + p.string());
    return p.string();
  }
  if (!fs::is_directory(exp)) throw std::invalid_argument("no runs under " + exp.string());
  std::vector<std::string> runs;
  int without = 0;  // run folders without a checkpoint
  for (const auto& d : fs::directory_iterator(exp)) {
    if (!d.is_directory()) continue;
    bool has = false;
    for (const auto& f : fs::directory_iterator(d.path())) has = has || checkpoint_iteration(f.path().filename().string());
    if (has) runs.push_back(d.path().filename().string());
    else ++without;
  }
  if (runs.empty())
    throw std::invalid_argument("no run with a model_<iteration>.ckpt under " + exp.string() + " (" +
                                std::to_string(without) + " run folders without one)");
  std::sort(runs.begin(), runs.end());  // timestamps sort in time order
  return (exp / runs.back()).string();
}

std::string find_checkpoint(const std::string& run_dir, int checkpoint) {
  if (checkpoint >= 0) {
    const fs::path p = fs::path(run_dir) / checkpoint_name(checkpoint);
    if (!fs::exists(p)) throw std::invalid_argument("--checkpoint " + std::to_string(checkpoint) + ": no " + p.string());
    return p.string();
  }
  long best = -1;
  for (const auto& f : fs::directory_iterator(run_dir))
    if (const std::optional<long> it = checkpoint_iteration(f.path().filename().string())) best = std::max(best, *it);
  if (best < 0) throw std::invalid_argument("no model_<iteration>.ckpt in " + run_dir);
  return (fs::path(run_dir) / checkpoint_name(best)).string();
}

TrainConfig load_run_config(const std::string& run_dir) {
  return load_train_config((fs::path(run_dir) / "config.yaml").string());
}

TrainConfig load_inference_config(const std::string& run_dir) {
  TrainConfig cfg = load_run_config(run_dir);
  cfg.env.noise.enabled = false;
  cfg.env.randomization.push = false;
  return cfg;
}

void write_run_config(const std::string& run_dir, const TrainConfig& cfg, const std::string& resumed_from) {
  const fs::path path = fs::path(run_dir) / "config.yaml";
  std::ofstream f(path);
  f << "# resolved config of this run (herd train)\n";
  if (!resumed_from.empty()) f << "# resumed from " << resumed_from << "\n";
  f << to_yaml(cfg);
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace rl
