// `herd experiment`: the grid of runs, their evaluation and the figures (see experiment.h).
#include "rl/runner/experiment.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <streambuf>

#include "curriculum/task_space.h"
#include "rl/runner/config.h"
#include "rl/runner/evaluate.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"

#ifndef HERD_SOURCE_DIR
#error "rl/runner/experiment.cpp needs HERD_SOURCE_DIR (rl/runner/CMakeLists.txt defines it)"
#endif

namespace fs = std::filesystem;

namespace rl {

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

nlohmann::json run_json(const ExperimentRun& r, const fs::path& root) {
  return {{"method", r.method},
          {"seed", r.seed},
          {"dir", fs::relative(r.dir, root).string()},
          {"iterations", r.iterations},
          {"train_seconds", r.train_seconds},
          {"eval_seconds", r.eval_seconds},
          {"success_rate", r.success_rate},
          {"mean_epte_sp_vx", r.mean_epte_vx},
          {"mean_epte_sp_wz", r.mean_epte_wz},
          {"mean_survival", r.mean_survival},
          {"mean_reward", r.mean_reward}};
}

void write_file(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, p);
}

void copy_eval(const EvalReport& e, ExperimentRun& r) {
  r.eval_seconds = e.seconds;
  r.success_rate = e.success_rate;
  r.mean_epte_vx = e.mean_epte_vx;
  r.mean_epte_wz = e.mean_epte_wz;
  r.mean_survival = e.mean_survival;
  r.mean_reward = e.mean_reward;
}

// a finished run's record from its eval JSON and the previous manifest's timings
bool load_finished(const fs::path& run_dir, const std::string& ckpt_name, const nlohmann::json& old, ExperimentRun& r) {
  const fs::path js = run_dir / (fs::path(ckpt_name).stem().string() + "_eval.json");
  if (!fs::exists(run_dir / ckpt_name) || !fs::exists(js)) return false;
  const std::optional<EvalReport> e = read_eval_summary(js.string());
  if (!e) return false;
  copy_eval(*e, r);
  if (old.contains("runs"))
    for (const auto& o : old["runs"])
      if (o.value("method", "") == r.method && o.value("seed", 0ULL) == r.seed) r.train_seconds = o.value("train_seconds", 0.0);
  return true;
}

// every run's config (methods x seeds), checked before anything runs
std::vector<TrainConfig> grid_configs(const ExperimentOptions& o, const std::string& file) {
  std::vector<TrainConfig> cfgs;
  for (const auto& m : o.methods)
    for (unsigned long long s : o.seeds) {
      std::vector<std::string> ov = o.overrides;
      ov.push_back("curriculum.method=" + m);
      ov.push_back("seed=" + std::to_string(s));
      ov.push_back("run_name=" + m + "_seed" + std::to_string(s));
      cfgs.push_back(load_train_config(file, ov));
    }
  return cfgs;
}

// the experiment folder: o.dir continued (its experiment.json into old), else a new one
fs::path experiment_folder(const ExperimentOptions& o, const TrainConfig& base, nlohmann::json& old) {
  fs::path root;
  if (!o.dir.empty()) {
    root = o.dir;
    if (!fs::is_directory(root)) throw std::invalid_argument("--dir " + o.dir + ": no such experiment folder");
    std::ifstream f(root / "experiment.json");
    if (f) old = nlohmann::json::parse(f, nullptr, false);
    if (old.is_discarded()) old = nlohmann::json();
  } else {
    root = fs::path(o.logs_root) / base.experiment_name / (o.name.empty() ? timestamp() : o.name);
    if (fs::exists(root)) throw std::invalid_argument("experiment folder " + root.string() + " exists (continue it with --dir)");
    fs::create_directories(root);
  }
  return root;
}

// experiment.json without its runs: the grid, its task space and the figures' reference method
nlohmann::json grid_manifest(const ExperimentOptions& o, const std::string& file, const TrainConfig& base) {
  const curriculum::TaskSpace space(task_space_config(base.tasks));
  nlohmann::json manifest = {{"task", o.task},
                             {"config_file", file},
                             {"experiment_name", base.experiment_name},
                             {"methods", o.methods},
                             {"seeds", o.seeds},
                             {"overrides", o.overrides},
                             {"max_iterations", base.max_iterations},
                             {"num_envs", base.num_envs},
                             {"eval_episodes", o.eval_episodes},
                             {"num_tasks", space.num_tasks()},
                             {"reference_method", o.methods.front()}};
  for (const char* m : {"lp", "uniform"})
    if (std::find(o.methods.begin(), o.methods.end(), m) != o.methods.end()) {
      manifest["reference_method"] = m;  // the success set of the figures: LP-ACRL's (paper, experiment C)
      break;
    }
  std::vector<std::string> names, dims;
  for (int t = 0; t < space.num_tasks(); ++t) names.push_back(space.task_name(t));
  for (int d = 0; d < space.num_dims(); ++d) dims.push_back(space.dim(d).name);
  manifest["task_names"] = names;
  manifest["dimensions"] = dims;
  return manifest;
}

// experiment.json (the manifest with the runs so far) and summary.csv
void save_manifest(nlohmann::json& manifest, const fs::path& root, const std::vector<ExperimentRun>& runs) {
  manifest["runs"] = nlohmann::json::array();
  std::string summary = "method,seed,iterations,train_seconds,eval_seconds,success_rate,mean_epte_sp_vx,mean_epte_sp_wz,"
                        "mean_survival,mean_reward\n";
  for (const auto& r : runs) {
    manifest["runs"].push_back(run_json(r, root));
    summary += fmt::format("{},{},{},{:.1f},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", r.method, r.seed, r.iterations,
                           r.train_seconds, r.eval_seconds, r.success_rate, r.mean_epte_vx, r.mean_epte_wz, r.mean_survival,
                           r.mean_reward);
  }
  write_file(root / "experiment.json", manifest.dump(2) + "\n");
  write_file(root / "summary.csv", summary);
}

// every line to the log; to the console every line (all) or the stage summaries only, after a prefix
class TeeBuf : public std::streambuf {
 public:
  TeeBuf(std::streambuf* log, std::ostream* console, bool all, std::string prefix)
      : log_(log), console_(console), all_(all), prefix_(std::move(prefix)) {}

 protected:
  int overflow(int c) override {
    if (c == EOF) return 0;
    log_->sputc(char(c));
    if (c != '\n') {
      line_ += char(c);
      return c;
    }
    if (console_ && (all_ || line_.rfind("curriculum stage", 0) == 0)) *console_ << prefix_ << line_ << "\n" << std::flush;
    line_.clear();
    return c;
  }
  int sync() override { return log_->pubsync(); }

 private:
  std::streambuf* log_;
  std::ostream* console_;
  bool all_;
  std::string prefix_, line_;
};

// trains cfg into run_dir, its console blocks into run_dir/train.log (written beside the run folder
// while train() creates it); returns the wall seconds
double train_logged(const TrainConfig& cfg, const fs::path& root, const fs::path& run_dir, const ExperimentOptions& o,
                    const ExperimentRun& r) {
  const fs::path tmp_log = root / (cfg.run_name + ".train.log");
  std::ofstream log(tmp_log);
  if (!log) throw std::runtime_error("cannot write " + tmp_log.string());
  TeeBuf tee(log.rdbuf(), o.out, o.verbose, fmt::format("  {} seed {}: ", r.method, r.seed));
  std::ostream both(&tee);
  TrainOptions topt;
  topt.cfg = cfg;
  topt.run_dir = run_dir.string();
  topt.out = &both;
  const auto t0 = std::chrono::steady_clock::now();
  train(topt);
  both.flush();
  log.close();
  fs::rename(tmp_log, run_dir / "train.log");
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// run k of total: kept when finished before, else trained (a partial run again) and evaluated
ExperimentRun grid_run(const TrainConfig& cfg, const fs::path& root, const nlohmann::json& old, const ExperimentOptions& o,
                       size_t k, size_t total) {
  std::ostream* out = o.out;
  ExperimentRun r;
  r.method = cfg.curriculum.method;
  r.seed = cfg.seed;
  r.iterations = cfg.max_iterations;
  const fs::path run_dir = root / cfg.run_name;
  r.dir = run_dir.string();
  const std::string last_ckpt = checkpoint_name(cfg.max_iterations);
  if (load_finished(run_dir, last_ckpt, old, r)) {
    if (out) *out << fmt::format("[{}/{}] {} seed {}: done before, kept ({})\n", k, total, r.method, r.seed, r.dir);
    return r;
  }
  if (!fs::exists(run_dir / last_ckpt)) {
    if (fs::exists(run_dir)) {
      if (out) *out << fmt::format("[{}/{}] {} seed {}: partial run folder, training again\n", k, total, r.method, r.seed);
      fs::remove_all(run_dir);
    }
    if (out)
      *out << fmt::format("[{}/{}] {} seed {}: training {} iterations x {} envs -> {}\n", k, total, r.method, r.seed,
                          cfg.max_iterations, cfg.num_envs, r.dir)
           << std::flush;
    r.train_seconds = train_logged(cfg, root, run_dir, o, r);
  }
  EvalOptions eo;
  eo.episodes = o.eval_episodes;
  eo.max_envs = o.eval_num_envs;
  copy_eval(evaluate_run(run_dir.string(), (run_dir / last_ckpt).string(), eo), r);
  if (out)
    *out << fmt::format("[{}/{}] {} seed {}: train {:.0f} s, eval {:.0f} s; success rate {:.3f}, mean EPTE-SP vx {:.1f}% wz {:.1f}%\n",
                        k, total, r.method, r.seed, r.train_seconds, r.eval_seconds, r.success_rate, 100 * r.mean_epte_vx,
                        100 * r.mean_epte_wz)
         << std::flush;
  return r;
}

// per method: means over its seeds (methods.csv and the console table)
void write_method_means(const ExperimentOptions& o, const std::vector<ExperimentRun>& runs, const fs::path& root) {
  std::ostream* out = o.out;
  std::string methods = "method,seeds,mean_train_seconds,success_rate,mean_epte_sp_vx,mean_epte_sp_wz,mean_survival,mean_reward\n";
  if (out) *out << fmt::format("{:<8} {:>5} {:>10} {:>8} {:>11} {:>11} {:>9}\n", "method", "seeds", "train [s]", "success",
                               "EPTE-SP vx", "EPTE-SP wz", "survival");
  for (const auto& m : o.methods) {
    int n = 0;
    double t = 0, sr = 0, vx = 0, wz = 0, sv = 0, rw = 0;
    for (const auto& r : runs)
      if (r.method == m) ++n, t += r.train_seconds, sr += r.success_rate, vx += r.mean_epte_vx, wz += r.mean_epte_wz,
                         sv += r.mean_survival, rw += r.mean_reward;
    if (!n) continue;
    methods += fmt::format("{},{},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", m, n, t / n, sr / n, vx / n, wz / n, sv / n, rw / n);
    if (out)
      *out << fmt::format("{:<8} {:>5} {:>10.0f} {:>8.3f} {:>10.1f}% {:>10.1f}% {:>8.1f}%\n", m, n, t / n, sr / n, 100 * vx / n,
                          100 * wz / n, 100 * sv / n);
  }
  write_file(root / "methods.csv", methods);
}

}  // namespace

std::string plot_script_path() { return std::string(HERD_SOURCE_DIR) + "/tools/plot_experiment.py"; }

std::string find_plot_python() {
  for (const char* py : {"/usr/bin/python3", "python3"}) {
    const std::string cmd = std::string(py) + " -c 'import matplotlib, numpy' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

bool plot_experiment(const std::string& dir, std::string& message) {
  const std::string py = find_plot_python();
  if (py.empty()) {
    message = "figures not drawn: no python3 with matplotlib and numpy (Debian: apt-get install python3-matplotlib); "
              "draw them later with: /usr/bin/python3 " + plot_script_path() + " " + dir;
    return false;
  }
  const std::string cmd = py + " " + shell_quote(plot_script_path()) + " " + shell_quote(dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) throw std::runtime_error("the plotting script failed (exit status " + std::to_string(rc) + "): " + cmd);
  message = "figures in " + (fs::path(dir) / "figures").string();
  return true;
}

ExperimentResult run_experiment(const ExperimentOptions& o) {
  if (o.task.empty() == o.config.empty()) throw std::invalid_argument("give exactly one of --task NAME or --config FILE");
  if (o.methods.empty()) throw std::invalid_argument("--methods: give at least one curriculum method");
  if (o.seeds.empty()) throw std::invalid_argument("--seeds: give at least one seed");
  const std::string file = o.task.empty() ? o.config : task_config_path(o.task);
  const std::vector<TrainConfig> cfgs = grid_configs(o, file);
  const TrainConfig& base = cfgs.front();
  nlohmann::json old;
  const fs::path root = experiment_folder(o, base, old);
  nlohmann::json manifest = grid_manifest(o, file, base);

  ExperimentResult res;
  res.dir = root.string();
  save_manifest(manifest, root, res.runs);
  for (size_t k = 0; k < cfgs.size(); ++k) {
    res.runs.push_back(grid_run(cfgs[k], root, old, o, k + 1, cfgs.size()));
    save_manifest(manifest, root, res.runs);
  }
  write_method_means(o, res.runs, root);
  if (o.plot) {
    res.plotted = plot_experiment(res.dir, res.plot_message);
  } else {
    res.plot_message = "figures not drawn (--no_plot); draw them with: /usr/bin/python3 " + plot_script_path() + " " + res.dir;
  }
  if (o.out) *o.out << res.plot_message << "\nexperiment folder: " << res.dir << "\n";
  return res;
}

}  // namespace rl
