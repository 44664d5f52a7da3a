// Evaluation of a trained policy over its task space (see evaluate.h).
#include "rl/runner/evaluate.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include "base/format.h"
#include "base/thread_pool.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "robot/anymal_d.h"

namespace fs = std::filesystem;

namespace rl {

EvalTaskSource::EvalTaskSource(const TaskSpaceSpec& spec, int envs_per_task)
    : spec_(spec), space_(task_space_config(spec)), per_task_(envs_per_task) {
  if (envs_per_task < 1) throw std::invalid_argument("episodes per task must be >= 1, not " + std::to_string(envs_per_task));
}

rl::TaskInfo EvalTaskSource::task_info(int task) const {
  return task_info_from_cells(spec_, space_, task, [&](int dim) { return space_.interval(task, dim); });
}

std::vector<terrain::TerrainKey> EvalTaskSource::terrain_keys() const { return task_terrain_keys(spec_); }

namespace {

// a chunk of the evaluated tasks: env e runs tasks[e / per_task]
class SubsetSource : public rl::TaskSource {
 public:
  SubsetSource(const EvalTaskSource& all, std::vector<int> tasks, int per_task)
      : all_(&all), tasks_(std::move(tasks)), per_task_(per_task) {}
  int next_task(int env) override { return tasks_.at(env / per_task_); }
  rl::TaskInfo task_info(int task) const override { return all_->task_info(task); }

 private:
  const EvalTaskSource* all_;
  std::vector<int> tasks_;
  int per_task_;
};

std::string csv_quote(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

std::vector<int> parse_task_list(const std::string& text, int num_tasks) {
  std::vector<int> ids;
  if (text == "all") {
    for (int t = 0; t < num_tasks; ++t) ids.push_back(t);
    return ids;
  }
  auto id = [&](const std::string& s, const std::string& entry) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--tasks: '" + entry + "' is not a task id or a range a-b (or give 'all')");
    const long v = std::stol(s);
    if (v >= num_tasks)
      throw std::invalid_argument("--tasks: task " + s + " outside 0.." + std::to_string(num_tasks - 1));
    return int(v);
  };
  std::set<int> seen;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string entry = text.substr(start, comma - start);
    const size_t dash = entry.find('-');
    const int a = id(entry.substr(0, dash), entry);
    const int b = dash == std::string::npos ? a : id(entry.substr(dash + 1), entry);
    if (b < a) throw std::invalid_argument("--tasks: range '" + entry + "' is empty");
    for (int t = a; t <= b; ++t) {
      if (!seen.insert(t).second) throw std::invalid_argument("--tasks: task " + std::to_string(t) + " is listed twice");
      ids.push_back(t);
    }
    start = comma + 1;
  }
  return ids;
}

std::vector<std::string> eval_csv_header(const curriculum::TaskSpace& space) {
  std::vector<std::string> h = {"task", "name"};
  for (int d = 0; d < space.num_dims(); ++d) {
    const curriculum::DimensionConfig& dim = space.dim(d);
    if (dim.kind == curriculum::DimKind::Continuous) {
      h.push_back(dim.name + "_lo");
      h.push_back(dim.name + "_hi");
    } else {
      h.push_back(dim.name);
    }
  }
  for (const char* c : {"episodes", "epte_sp_vx", "epte_sp_wz", "survival", "mean_alive_steps", "mean_reward",
                        "episode_success_rate", "success"})
    h.push_back(c);
  return h;
}

namespace {

// the evaluated task ids: o.tasks, or every task when empty; throws naming one outside the space
std::vector<int> eval_tasks(const std::vector<int>& tasks, const curriculum::TaskSpace& space) {
  std::vector<int> ids = tasks;
  if (ids.empty())
    for (int t = 0; t < space.num_tasks(); ++t) ids.push_back(t);
  for (int t : ids)
    if (t < 0 || t >= space.num_tasks())
      throw std::invalid_argument("task " + std::to_string(t) + " outside 0.." + std::to_string(space.num_tasks() - 1));
  return ids;
}

// every env of a chunk of tasks runs its first episode with the mean action; a fall ends the steps
// fed to its tracker
void run_chunk(const TrainConfig& cfg, const sim::Model& model, const terrain::TerrainSet& terrain,
               const EvalTaskSource& all, const std::vector<int>& tasks, uint64_t seed, const std::string& ckpt,
               int episodes, base::ThreadPool& pool, curriculum::MetricsAggregator& agg) {
  const int n = int(tasks.size()) * episodes;
  SubsetSource source(all, tasks, episodes);
  rl::Locomotion env(cfg.env, model, terrain, n, seed, source, pool);
  auto ppo = load_policy(cfg, n, env.num_obs(), ckpt, pool);
  std::vector<curriculum::EpisodeTracker> trackers(n);
  std::vector<char> finished(n, 0);
  env.reset();
  for (int e = 0; e < n; ++e) trackers[e].reset(env.task(e));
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
  if (left > 0) throw std::logic_error(fmt::format("{} eval episodes did not end within {} steps", left, K));
}

// the per-task metrics of rep.tasks and their means
void summarize(const curriculum::MetricsAggregator& agg, EvalReport& rep) {
  long successes = 0;
  for (int t : rep.tasks) {
    const curriculum::TaskMetrics m = agg.task(t);
    rep.metrics.push_back(m);
    successes += m.success;
    rep.mean_epte_vx += m.mean_epte_vx;
    rep.mean_epte_wz += m.mean_epte_wz;
    rep.mean_survival += m.survival_rate;
    rep.mean_reward += m.mean_reward;
  }
  const double nt = double(rep.tasks.size());
  rep.success_rate = successes / nt;
  rep.mean_epte_vx /= nt, rep.mean_epte_wz /= nt, rep.mean_survival /= nt, rep.mean_reward /= nt;
}

long successful_tasks(const EvalReport& rep) {
  return std::count_if(rep.metrics.begin(), rep.metrics.end(), [](const curriculum::TaskMetrics& m) { return m.success; });
}

void print_table(std::ostream& out, const EvalReport& rep, const curriculum::TaskSpace& space) {
  out << fmt::format("{:<44} {:>8} {:>10} {:>10} {:>9} {:>8} {:>9} {:>7}\n", "task", "episodes", "EPTE-SP vx",
                     "EPTE-SP wz", "survival", "alive", "reward", "success");
  for (size_t i = 0; i < rep.tasks.size(); ++i) {
    const curriculum::TaskMetrics& m = rep.metrics[i];
    out << fmt::format("{:<44} {:>8} {:>9.1f}% {:>9.1f}% {:>8.1f}% {:>8.1f} {:>9.3f} {:>7}\n", space.task_name(rep.tasks[i]),
                       m.episodes, 100 * m.mean_epte_vx, 100 * m.mean_epte_wz, 100 * m.survival_rate, m.mean_alive_steps,
                       m.mean_reward, m.success ? "yes" : "no");
  }
}

void write_csv(const EvalReport& rep, const curriculum::TaskSpace& space) {
  std::ofstream csv(rep.csv_path);
  const std::vector<std::string> header = eval_csv_header(space);
  for (size_t i = 0; i < header.size(); ++i) csv << (i ? "," : "") << header[i];
  csv << "\n";
  for (size_t i = 0; i < rep.tasks.size(); ++i) {
    const int t = rep.tasks[i];
    const curriculum::TaskMetrics& m = rep.metrics[i];
    csv << t << "," << csv_quote(space.task_name(t));
    for (int d = 0; d < space.num_dims(); ++d) {
      if (space.dim(d).kind == curriculum::DimKind::Continuous) {
        const curriculum::Interval iv = space.interval(t, d);
        csv << "," << base::num(iv.a) << "," << base::num(iv.b);
      } else {
        csv << "," << space.category_name(t, d);
      }
    }
    csv << "," << m.episodes << "," << base::num(m.mean_epte_vx) << "," << base::num(m.mean_epte_wz) << "," << base::num(m.survival_rate)
        << "," << base::num(m.mean_alive_steps) << "," << base::num(m.mean_reward) << "," << base::num(m.success_rate) << ","
        << (m.success ? 1 : 0) << "\n";
  }
  if (!csv) throw std::runtime_error("cannot write " + rep.csv_path);
}

void write_json(const EvalReport& rep, int episodes) {
  const std::optional<long> it = checkpoint_iteration(fs::path(rep.checkpoint).filename().string());
  nlohmann::json j;
  j["checkpoint"] = rep.checkpoint;
  j["iteration"] = it ? nlohmann::json(*it) : nlohmann::json(nullptr);
  j["tasks"] = rep.tasks.size();
  j["episodes_per_task"] = episodes;
  j["success_rate"] = rep.success_rate;
  j["mean_epte_sp_vx"] = rep.mean_epte_vx;
  j["mean_epte_sp_wz"] = rep.mean_epte_wz;
  j["mean_survival"] = rep.mean_survival;
  j["mean_reward"] = rep.mean_reward;
  j["seconds"] = rep.seconds;
  std::ofstream js(rep.json_path);
  js << j.dump(2) << "\n";
  if (!js) throw std::runtime_error("cannot write " + rep.json_path);
}

}  // namespace

EvalReport evaluate_run(const std::string& run_dir, const std::string& ckpt, const EvalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.episodes < 1) throw std::invalid_argument("--episodes must be >= 1, not " + std::to_string(o.episodes));
  const TrainConfig cfg = load_inference_config(run_dir);
  const EvalTaskSource all(cfg.tasks, o.episodes);
  const curriculum::TaskSpace& space = all.space();
  EvalReport rep;
  rep.checkpoint = ckpt;
  rep.tasks = eval_tasks(o.tasks, space);
  const int per_chunk = o.max_envs > 0 ? std::max(1, o.max_envs / o.episodes) : int(rep.tasks.size());
  const terrain::TerrainSet terrain(terrain::LayoutParams{}, all.terrain_keys(), cfg.seed);
  const sim::Model model = robot::load_anymal_d();
  curriculum::MetricsAggregator agg(space.num_tasks());
  base::ThreadPool pool(cfg.num_threads);
  if (o.out)
    *o.out << fmt::format("policy {}: {} tasks x {} episodes, {} tasks at a time\n", ckpt, rep.tasks.size(), o.episodes, per_chunk);
  for (size_t c0 = 0, chunk = 0; c0 < rep.tasks.size(); c0 += per_chunk, ++chunk) {
    const std::vector<int> tasks(rep.tasks.begin() + long(c0), rep.tasks.begin() + long(std::min(rep.tasks.size(), c0 + per_chunk)));
    run_chunk(cfg, model, terrain, all, tasks, o.seed + 7919 * chunk, ckpt, o.episodes, pool, agg);
  }

  // the CSV, the JSON and the console table, next to the checkpoint
  summarize(agg, rep);
  const fs::path stem = fs::path(run_dir) / (fs::path(ckpt).stem().string() + "_eval");
  rep.csv_path = stem.string() + ".csv";
  rep.json_path = stem.string() + ".json";
  if (o.out) print_table(*o.out, rep, space);
  write_csv(rep, space);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_json(rep, o.episodes);
  if (o.out)
    *o.out << fmt::format("success rate {:.3f} ({} of {} tasks); mean EPTE-SP vx {:.1f}%, wz {:.1f}%; {:.1f} s\nwrote {}\nwrote {}\n",
                          rep.success_rate, successful_tasks(rep), rep.tasks.size(), 100 * rep.mean_epte_vx,
                          100 * rep.mean_epte_wz, rep.seconds, rep.csv_path, rep.json_path);
  return rep;
}

std::optional<EvalReport> read_eval_summary(const std::string& json_path) {
  std::ifstream f(json_path);
  if (!f) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  EvalReport rep;
  rep.json_path = json_path;
  rep.seconds = j.value("seconds", 0.0);
  rep.success_rate = j.value("success_rate", 0.0);
  rep.mean_epte_vx = j.value("mean_epte_sp_vx", 0.0);
  rep.mean_epte_wz = j.value("mean_epte_sp_wz", 0.0);
  rep.mean_survival = j.value("mean_survival", 0.0);
  rep.mean_reward = j.value("mean_reward", 0.0);
  return rep;
}

}  // namespace rl
