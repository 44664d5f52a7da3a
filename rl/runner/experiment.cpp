// `herd experiment`: the grid of runs, their evaluation and the figures (see experiment.h).
#include "rl/runner/experiment.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "curriculum/task_space.h"
#include "rl/runner/config.h"
#include "rl/runner/evaluate.h"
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

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d_%H-%M-%S", &tm);
  return buf;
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
  std::ifstream f(js);
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded()) return false;
  r.eval_seconds = j.value("seconds", 0.0);
  r.success_rate = j.value("success_rate", 0.0);
  r.mean_epte_vx = j.value("mean_epte_sp_vx", 0.0);
  r.mean_epte_wz = j.value("mean_epte_sp_wz", 0.0);
  r.mean_survival = j.value("mean_survival", 0.0);
  r.mean_reward = j.value("mean_reward", 0.0);
  if (old.contains("runs"))
    for (const auto& o : old["runs"])
      if (o.value("method", "") == r.method && o.value("seed", 0ULL) == r.seed) r.train_seconds = o.value("train_seconds", 0.0);
  return true;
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
  // every run's config, checked before anything runs
  std::vector<TrainConfig> cfgs;
  for (const auto& m : o.methods)
    for (unsigned long long s : o.seeds) {
      std::vector<std::string> ov = o.overrides;
      ov.push_back("curriculum.method=" + m);
      ov.push_back("seed=" + std::to_string(s));
      ov.push_back("run_name=" + m + "_seed" + std::to_string(s));
      cfgs.push_back(load_train_config(file, ov));
    }
  const TrainConfig& base = cfgs.front();
  fs::path root;
  nlohmann::json old;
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

  ExperimentResult res;
  res.dir = root.string();
  auto save_manifest = [&] {
    manifest["runs"] = nlohmann::json::array();
    std::string summary = "method,seed,iterations,train_seconds,eval_seconds,success_rate,mean_epte_sp_vx,mean_epte_sp_wz,"
                          "mean_survival,mean_reward\n";
    for (const auto& r : res.runs) {
      manifest["runs"].push_back(run_json(r, root));
      summary += fmt::format("{},{},{},{:.1f},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", r.method, r.seed, r.iterations,
                             r.train_seconds, r.eval_seconds, r.success_rate, r.mean_epte_vx, r.mean_epte_wz, r.mean_survival,
                             r.mean_reward);
    }
    write_file(root / "experiment.json", manifest.dump(2) + "\n");
    write_file(root / "summary.csv", summary);
  };
  save_manifest();

  std::ostream* out = o.out;
  const size_t total = cfgs.size();
  size_t k = 0;
  for (const TrainConfig& cfg : cfgs) {
    ++k;
    ExperimentRun r;
    r.method = cfg.curriculum.strategy;
    r.seed = cfg.seed;
    r.iterations = cfg.max_iterations;
    const fs::path run_dir = root / cfg.run_name;
    r.dir = run_dir.string();
    const std::string last_ckpt = fmt::format("model_{}.ckpt", cfg.max_iterations);
    if (load_finished(run_dir, last_ckpt, old, r)) {
      if (out) *out << fmt::format("[{}/{}] {} seed {}: done before, kept ({})\n", k, total, r.method, r.seed, r.dir);
      res.runs.push_back(r);
      save_manifest();
      continue;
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
      // the console blocks go to train.log (written beside the run folder while train() creates it)
      const fs::path tmp_log = root / (cfg.run_name + ".train.log");
      std::ofstream log(tmp_log);
      if (!log) throw std::runtime_error("cannot write " + tmp_log.string());
      // every line to train.log; to the console every line (--verbose) or the stage summaries only
      struct Tee : std::streambuf {
        std::streambuf* log = nullptr;
        std::ostream* console = nullptr;
        bool all = false;
        std::string prefix, line;
        int overflow(int c) override {
          if (c == EOF) return 0;
          log->sputc(char(c));
          if (c != '\n') {
            line += char(c);
            return c;
          }
          if (console && (all || line.rfind("curriculum stage", 0) == 0)) *console << prefix << line << "\n" << std::flush;
          line.clear();
          return c;
        }
        int sync() override { return log->pubsync(); }
      } tee;
      tee.log = log.rdbuf();
      tee.console = out;
      tee.all = o.verbose;
      tee.prefix = fmt::format("  {} seed {}: ", r.method, r.seed);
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
      r.train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    EvalOptions eo;
    eo.episodes = o.eval_episodes;
    eo.max_envs = o.eval_num_envs;
    const EvalReport e = evaluate_run(run_dir.string(), (run_dir / last_ckpt).string(), eo);
    copy_eval(e, r);
    if (out)
      *out << fmt::format("[{}/{}] {} seed {}: train {:.0f} s, eval {:.0f} s; success rate {:.3f}, mean EPTE-SP vx {:.1f}% wz {:.1f}%\n",
                          k, total, r.method, r.seed, r.train_seconds, r.eval_seconds, r.success_rate, 100 * r.mean_epte_vx,
                          100 * r.mean_epte_wz)
           << std::flush;
    res.runs.push_back(r);
    save_manifest();
  }
  // per method: means over its seeds (console and methods.csv)
  std::string methods = "method,seeds,mean_train_seconds,success_rate,mean_epte_sp_vx,mean_epte_sp_wz,mean_survival,mean_reward\n";
  if (out) *out << fmt::format("{:<8} {:>5} {:>10} {:>8} {:>11} {:>11} {:>9}\n", "method", "seeds", "train [s]", "success",
                               "EPTE-SP vx", "EPTE-SP wz", "survival");
  for (const auto& m : o.methods) {
    int n = 0;
    double t = 0, sr = 0, vx = 0, wz = 0, sv = 0, rw = 0;
    for (const auto& r : res.runs)
      if (r.method == m) ++n, t += r.train_seconds, sr += r.success_rate, vx += r.mean_epte_vx, wz += r.mean_epte_wz,
                         sv += r.mean_survival, rw += r.mean_reward;
    if (!n) continue;
    methods += fmt::format("{},{},{:.1f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", m, n, t / n, sr / n, vx / n, wz / n, sv / n, rw / n);
    if (out)
      *out << fmt::format("{:<8} {:>5} {:>10.0f} {:>8.3f} {:>10.1f}% {:>10.1f}% {:>8.1f}%\n", m, n, t / n, sr / n, 100 * vx / n,
                          100 * wz / n, 100 * sv / n);
  }
  write_file(root / "methods.csv", methods);
  if (o.plot) {
    res.plotted = plot_experiment(res.dir, res.plot_message);
  } else {
    res.plot_message = "figures not drawn (--no_plot); draw them with: /usr/bin/python3 " + plot_script_path() + " " + res.dir;
  }
  if (out) *out << res.plot_message << "\nexperiment folder: " << res.dir << "\n";
  return res;
}

}  // namespace rl
