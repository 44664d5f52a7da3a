#include "curriculum/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/format.h"

namespace curriculum {

double percentage_error(double cmd, double actual, double d_min) {
  if (!std::isfinite(cmd) || !std::isfinite(actual))
    throw std::invalid_argument("EPTE-SP: non-finite step (cmd " + base::num(cmd) + ", actual " +
                                base::num(actual) + ")");
  if (!(d_min > 0.0)) throw std::invalid_argument("EPTE-SP: d_min = " + base::num(d_min) + ", needs > 0");
  // e_t = min(1, |cmd - actual| / max(|cmd|, d_min))
  return std::min(1.0, std::abs(cmd - actual) / std::max(std::abs(cmd), d_min));
}

EpteAccumulator::EpteAccumulator(EpteConfig config) : config_(config) {
  if (!(config_.d_min > 0.0 && std::isfinite(config_.d_min)))
    throw std::invalid_argument("metrics.d_min = " + base::num(config_.d_min) + ": needs a finite value > 0");
}

void EpteAccumulator::reset() {
  sum_ = 0.0;
  steps_ = 0;
}

void EpteAccumulator::add_step(double cmd, double actual) {
  sum_ += percentage_error(cmd, actual, config_.d_min);
  steps_ += 1;
}

double EpteAccumulator::mean_error() const { return steps_ ? sum_ / steps_ : 0.0; }

double EpteAccumulator::epte_sp(int K) const {
  if (K < 1) throw std::invalid_argument("EPTE-SP: episode length " + std::to_string(K) + ", needs >= 1");
  if (steps_ > K)
    throw std::invalid_argument("EPTE-SP: " + std::to_string(steps_) + " alive steps in an episode of length " +
                                std::to_string(K));
  // eps~ = (eps k_f + (K - k_f)) / K, with eps k_f = the sum of e_t over the alive steps
  return (sum_ + static_cast<double>(K - steps_)) / static_cast<double>(K);
}

void EpteAccumulator::restore(double error_sum, int steps) {
  if (!std::isfinite(error_sum) || error_sum < 0.0 || steps < 0 || error_sum > steps)
    throw std::invalid_argument("EPTE-SP accumulator: error sum " + std::to_string(error_sum) + " over " +
                                std::to_string(steps) + " steps is not a valid state");
  sum_ = error_sum;
  steps_ = steps;
}

void EpisodeTracker::restore(const Raw& r) {
  if (!std::isfinite(r.reward))
    throw std::invalid_argument("episode tracker: reward " + std::to_string(r.reward) + " is not finite");
  vx_.restore(r.vx_sum, r.vx_steps);
  wz_.restore(r.wz_sum, r.wz_steps);
  task_ = r.task;
  reward_ = r.reward;
}

void EpisodeTracker::reset(int task) {
  task_ = task;
  vx_.reset();
  wz_.reset();
  reward_ = 0.0;
}

void EpisodeTracker::add_step(double cmd_vx, double vx, double cmd_wz, double wz, double reward) {
  if (!std::isfinite(reward))
    throw std::invalid_argument("episode tracker: non-finite step reward " + base::num(reward));
  vx_.add_step(cmd_vx, vx);
  wz_.add_step(cmd_wz, wz);
  reward_ += reward;
}

EpisodeResult EpisodeTracker::finish(int K) const {
  EpisodeResult r;
  r.task = task_;
  r.epte_vx = vx_.epte_sp(K);
  r.epte_wz = wz_.epte_sp(K);
  r.alive_steps = vx_.steps();
  r.length = K;
  r.reward = reward_;
  return r;
}

bool episode_success(const EpisodeResult& r, const SuccessConfig& c) {
  return r.alive_steps > c.min_alive_steps && r.epte_vx < c.max_epte && r.epte_wz < c.max_epte;
}

MetricsAggregator::MetricsAggregator(int num_tasks, SuccessConfig config) : config_(config) {
  if (num_tasks < 1) throw std::invalid_argument("metrics: num_tasks = " + std::to_string(num_tasks));
  const auto n = static_cast<std::size_t>(num_tasks);
  count_.assign(n, 0);
  survived_.assign(n, 0);
  succeeded_.assign(n, 0);
  sum_vx_.assign(n, 0.0);
  sum_wz_.assign(n, 0.0);
  sum_alive_.assign(n, 0.0);
  sum_reward_.assign(n, 0.0);
}

void MetricsAggregator::add(const EpisodeResult& r) {
  if (r.task < 0 || r.task >= num_tasks())
    throw std::invalid_argument("metrics: task " + std::to_string(r.task) + " outside [0, " + std::to_string(num_tasks()) + ")");
  if (!(r.epte_vx >= 0.0 && r.epte_vx <= 1.0) || !(r.epte_wz >= 0.0 && r.epte_wz <= 1.0))
    throw std::invalid_argument("metrics: EPTE-SP (" + base::num(r.epte_vx) + ", " + base::num(r.epte_wz) +
                                ") of task " + std::to_string(r.task) + " outside [0, 1]");
  if (r.length < 1 || r.alive_steps < 0 || r.alive_steps > r.length)
    throw std::invalid_argument("metrics: alive steps " + std::to_string(r.alive_steps) + " / length " +
                                std::to_string(r.length) + " of task " + std::to_string(r.task));
  if (!std::isfinite(r.reward)) throw std::invalid_argument("metrics: non-finite reward of task " + std::to_string(r.task));
  const auto t = static_cast<std::size_t>(r.task);
  count_[t] += 1;
  survived_[t] += r.alive_steps == r.length;
  succeeded_[t] += episode_success(r, config_);
  sum_vx_[t] += r.epte_vx;
  sum_wz_[t] += r.epte_wz;
  sum_alive_[t] += r.alive_steps;
  sum_reward_[t] += r.reward;
}

TaskMetrics MetricsAggregator::task(int task) const {
  if (task < 0 || task >= num_tasks())
    throw std::invalid_argument("metrics: task " + std::to_string(task) + " outside [0, " + std::to_string(num_tasks()) + ")");
  const auto t = static_cast<std::size_t>(task);
  TaskMetrics m;
  m.episodes = count_[t];
  if (!m.episodes) return m;
  const double n = static_cast<double>(m.episodes);
  m.mean_epte_vx = sum_vx_[t] / n;
  m.mean_epte_wz = sum_wz_[t] / n;
  m.mean_alive_steps = sum_alive_[t] / n;
  m.survival_rate = survived_[t] / n;
  m.mean_reward = sum_reward_[t] / n;
  m.success_rate = succeeded_[t] / n;
  m.success = m.mean_alive_steps > config_.min_alive_steps && m.mean_epte_vx < config_.max_epte &&
              m.mean_epte_wz < config_.max_epte;
  return m;
}

std::vector<TaskMetrics> MetricsAggregator::all() const {
  std::vector<TaskMetrics> v;
  for (int t = 0; t < num_tasks(); ++t) v.push_back(task(t));
  return v;
}

double MetricsAggregator::success_fraction() const {
  int seen = 0, ok = 0;
  for (int t = 0; t < num_tasks(); ++t) {
    const TaskMetrics m = task(t);
    if (!m.episodes) continue;
    ++seen;
    ok += m.success;
  }
  return seen ? static_cast<double>(ok) / seen : 0.0;
}

double MetricsAggregator::mean_reward_over(const std::vector<int>& set) const {
  double s = 0.0;
  int n = 0;
  for (int t : set) {
    const TaskMetrics m = task(t);
    if (!m.episodes) continue;
    s += m.mean_reward;
    ++n;
  }
  return n ? s / n : 0.0;
}

}  // namespace curriculum
