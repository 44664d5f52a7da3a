// Per-stage training logs and PLR's per-episode |GAE| (see stage_log.h).
#include "rl/runner/stage_log.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <span>
#include <stdexcept>

#include "base/format.h"
#include "base/sections.h"

namespace rl {

namespace {

// the saved states of this file (base/sections.h): one section per field
constexpr base::SectionFormat kGaeFormat{"HERDGAE\n", 1, "a |GAE| scores state"};
constexpr base::SectionFormat kStageLogFormat{"HERDSTG\n", 1, "a stage log state"};

// a section holding one vector of exactly n entries
template <class T>
std::vector<T> read_vector(base::SectionReader& r, const char* name, size_t n) {
  base::Section s = r.next(name);
  std::vector<T> v = s.get_vector<T>(n);
  s.finish();
  return v;
}

template <class T>
void write_vector(base::SectionWriter& w, const char* name, const std::vector<T>& v) {
  w.begin(name);
  w.put_vector(v);
}

void check_finite(const std::vector<double>& v, const char* what) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw std::runtime_error(fmt::format("{} entry {} = {} is not finite", what, i, v[i]));
}

}  // namespace

// ---- PLR's score ----

AbsGaeScores::AbsGaeScores(int num_envs) : sum_(num_envs, 0.0), count_(num_envs, 0) {}

void AbsGaeScores::add_rollout(int T, int N, const float* returns, const float* values, const float* dones,
                               std::vector<double>& episode_mean) {
  if (N != static_cast<int>(sum_.size()))
    throw std::invalid_argument(fmt::format("|GAE| scores: a rollout of {} envs, the scores track {}", N, sum_.size()));
  episode_mean.assign(size_t(T) * N, std::numeric_limits<double>::quiet_NaN());
  for (int t = 0; t < T; ++t)
    for (int n = 0; n < N; ++n) {
      const size_t i = size_t(t) * N + n;
      const double a = std::abs(double(returns[i]) - double(values[i]));
      if (!std::isfinite(a)) throw std::invalid_argument(fmt::format("|GAE| scores: advantage of env {} at step {} is {}", n, t, a));
      sum_[n] += a;
      count_[n] += 1;
      if (dones[i] > 0.5f) {
        episode_mean[i] = sum_[n] / double(count_[n]);
        sum_[n] = 0.0;
        count_[n] = 0;
      }
    }
}

std::string AbsGaeScores::save_state() const {
  base::SectionWriter w(kGaeFormat);
  write_vector(w, "sums", sum_);
  write_vector(w, "counts", count_);
  return w.finish();
}

void AbsGaeScores::load_state(const std::string& blob) {
  base::SectionReader r(blob, kGaeFormat, "|GAE| scores");
  std::vector<double> sum = read_vector<double>(r, "sums", sum_.size());
  std::vector<int64_t> count = read_vector<int64_t>(r, "counts", count_.size());
  r.finish();
  for (size_t i = 0; i < sum.size(); ++i)
    if (!std::isfinite(sum[i]) || sum[i] < 0 || count[i] < 0)
      throw std::runtime_error(fmt::format("|GAE| scores: env {} has sum {} over {} steps", i, sum[i], count[i]));
  sum_ = std::move(sum);
  count_ = std::move(count);
}

// ---- the stage log ----

StageLog::StageLog(const curriculum::TaskSpace& space, int num_envs, int episode_length)
    : num_tasks_(space.num_tasks()),
      episode_length_(episode_length),
      trackers_(num_envs),
      partial_(num_envs, 0),
      count_(num_tasks_, 0),
      reward_(num_tasks_, 0.0),
      epte_vx_(num_tasks_, 0.0),
      epte_wz_(num_tasks_, 0.0),
      alive_(num_tasks_, 0.0),
      status_(num_tasks_, -1) {}

void StageLog::start(int env, int task, bool partial) {
  trackers_.at(env).reset(task);
  partial_.at(env) = partial;
}

void StageLog::step(int env, const rl::StepTrace& t, double reward) {
  curriculum::EpisodeTracker& tr = trackers_.at(env);
  // the terminating step is not alive (curriculum/metrics.h: k_f steps are fed)
  if (!t.terminated) tr.add_step(t.command[0], t.lin_vel_b[0], t.command[2], t.ang_vel_b[2], reward);
  if (!t.done || partial_[env]) return;
  const curriculum::EpisodeResult r = tr.finish(episode_length_);
  count_[r.task] += 1;
  reward_[r.task] += r.reward;
  epte_vx_[r.task] += r.epte_vx;
  epte_wz_[r.task] += r.epte_wz;
  alive_[r.task] += r.alive_steps;
}

void StageLog::open(const std::string& dir) {
  const auto path = std::filesystem::path(dir);
  tasks_csv_.open(path / "curriculum.csv");
  stages_csv_.open(path / "stages.csv");
  if (!tasks_csv_ || !stages_csv_) throw std::runtime_error("cannot write curriculum.csv / stages.csv in " + dir);
  tasks_csv_ << "iteration,stage,task,probability,episodes,mean_reward,estimate,score,epte_sp_vx,epte_sp_wz,"
                "mean_alive_steps,success\n";
  stages_csv_ << "iteration,stage,episodes,tasks_seen,success_rate,success_rate_seen,mean_reward\n";
}

void StageLog::merge_ranks(base::Comm& comm) {
  const size_t n = size_t(num_tasks_);
  std::vector<double> sums(5 * n);
  for (size_t t = 0; t < n; ++t) {
    sums[t] = double(count_[t]);
    sums[n + t] = reward_[t], sums[2 * n + t] = epte_vx_[t], sums[3 * n + t] = epte_wz_[t], sums[4 * n + t] = alive_[t];
  }
  comm.allreduce_sum(std::span<double>(sums));
  for (size_t t = 0; t < n; ++t) {
    count_[t] = int64_t(sums[t]);
    reward_[t] = sums[n + t], epte_vx_[t] = sums[2 * n + t], epte_wz_[t] = sums[3 * n + t], alive_[t] = sums[4 * n + t];
  }
}

void StageLog::end_stage(const curriculum::Curriculum& cur, const std::vector<double>& used) {
  const std::vector<double> score = cur.scores();
  const curriculum::TaskStats& est = cur.rewards();
  long episodes = 0, seen = 0, seen_success = 0;
  double reward_sum = 0.0;
  std::string rows;
  for (int t = 0; t < num_tasks_; ++t) {
    const int64_t n = count_[t];
    std::string ep = ",,,";  // epte_sp_vx, epte_sp_wz, mean_alive_steps, success
    if (n > 0) {
      // the task's success on its means, as curriculum::MetricsAggregator judges a task
      const curriculum::SuccessConfig sc;
      const double vx = epte_vx_[t] / n, wz = epte_wz_[t] / n, alive = alive_[t] / n;
      const bool ok = alive > sc.min_alive_steps && vx < sc.max_epte && wz < sc.max_epte;
      status_[t] = ok ? 1 : 0;
      episodes += n;
      seen += 1;
      seen_success += ok;
      reward_sum += reward_[t];
      ep = fmt::format("{},{},{},{}", base::num_float(vx), base::num_float(wz), base::num_float(alive), ok ? 1 : 0);
    }
    if (tasks_csv_.is_open()) {
      rows +=
          fmt::format("{},{},{},{},{},{},{},{},{}\n", cur.iteration(), cur.stage(), t, base::num_float(used.at(t)), n,
                      n > 0 ? base::num_float(reward_[t] / n) : "",
                      est.has_estimate(t) ? base::num_float(est.estimate(t)) : "", base::num_float(score.at(t)), ep);
    }
  }
  long success = 0;
  for (int8_t s : status_) success += s == 1;
  success_rate_ = double(success) / num_tasks_;
  last_episodes_ = episodes;
  if (tasks_csv_.is_open()) {
    tasks_csv_ << rows << std::flush;
    stages_csv_ << fmt::format("{},{},{},{},{},{},{}\n", cur.iteration(), cur.stage(), episodes, seen,
                               base::num_float(success_rate_), seen ? base::num_float(double(seen_success) / seen) : "",
                               episodes ? base::num_float(reward_sum / episodes) : "")
                << std::flush;
  }
  std::fill(count_.begin(), count_.end(), 0);
  std::fill(reward_.begin(), reward_.end(), 0.0);
  std::fill(epte_vx_.begin(), epte_vx_.end(), 0.0);
  std::fill(epte_wz_.begin(), epte_wz_.end(), 0.0);
  std::fill(alive_.begin(), alive_.end(), 0.0);
}

std::string StageLog::save_state() const {
  std::vector<int64_t> tasks, steps;
  std::vector<double> sums;
  for (const auto& tr : trackers_) {
    const curriculum::EpisodeTracker::Raw r = tr.raw();
    tasks.push_back(r.task);
    steps.push_back(r.vx_steps), steps.push_back(r.wz_steps);
    sums.push_back(r.vx_sum), sums.push_back(r.wz_sum), sums.push_back(r.reward);
  }
  base::SectionWriter w(kStageLogFormat);
  write_vector(w, "tracker_tasks", tasks);
  write_vector(w, "tracker_steps", steps);
  write_vector(w, "tracker_sums", sums);
  write_vector(w, "partial", partial_);
  write_vector(w, "counts", count_);
  write_vector(w, "rewards", reward_);
  write_vector(w, "epte_vx", epte_vx_);
  write_vector(w, "epte_wz", epte_wz_);
  write_vector(w, "alive", alive_);
  write_vector(w, "status", status_);
  write_vector(w, "last_stage", std::vector<double>{success_rate_, double(last_episodes_)});
  return w.finish();
}

void StageLog::load_state(const std::string& blob) {
  const size_t E = trackers_.size(), N = num_tasks_;
  base::SectionReader r(blob, kStageLogFormat, "stage log");
  const auto tasks = read_vector<int64_t>(r, "tracker_tasks", E);
  const auto steps = read_vector<int64_t>(r, "tracker_steps", 2 * E);
  const auto sums = read_vector<double>(r, "tracker_sums", 3 * E);
  auto partial = read_vector<int8_t>(r, "partial", E);
  auto count = read_vector<int64_t>(r, "counts", N);
  auto reward = read_vector<double>(r, "rewards", N);
  auto vx = read_vector<double>(r, "epte_vx", N);
  auto wz = read_vector<double>(r, "epte_wz", N);
  auto alive = read_vector<double>(r, "alive", N);
  auto status = read_vector<int8_t>(r, "status", N);
  const auto last = read_vector<double>(r, "last_stage", 2);
  r.finish();
  for (const auto* v : {&reward, &vx, &wz, &alive}) check_finite(*v, "stage log: a sum");
  check_finite(sums, "stage log: a tracker's sum");
  check_finite(last, "stage log: the last stage's success rate");
  for (size_t t = 0; t < N; ++t)
    if (count[t] < 0 || status[t] < -1 || status[t] > 1)
      throw std::runtime_error(fmt::format("stage log: task {} has count {} and status {}", t, count[t], int(status[t])));
  std::vector<curriculum::EpisodeTracker> trackers(E);
  try {
    for (size_t e = 0; e < E; ++e) {
      if (tasks[e] < 0 || tasks[e] >= int64_t(N)) throw std::invalid_argument(fmt::format("task {}", tasks[e]));
      trackers[e].restore({int(tasks[e]), sums[3 * e], sums[3 * e + 1], sums[3 * e + 2], int(steps[2 * e]), int(steps[2 * e + 1])});
    }
  } catch (const std::invalid_argument& ex) {
    throw std::runtime_error(std::string("stage log: a tracker: ") + ex.what());
  }
  trackers_ = std::move(trackers);
  count_ = std::move(count);
  reward_ = std::move(reward);
  epte_vx_ = std::move(vx);
  epte_wz_ = std::move(wz);
  alive_ = std::move(alive);
  status_ = std::move(status);
  partial_ = std::move(partial);
  success_rate_ = last[0];
  last_episodes_ = long(last[1]);
}

}  // namespace rl
