#include "curriculum/task_stats.h"

#include <cmath>
#include <stdexcept>

#include "base/format.h"

namespace curriculum {

EstimatorKind estimator_from_name(const std::string& name) {
  if (name == "mean") return EstimatorKind::Mean;
  if (name == "ema") return EstimatorKind::Ema;
  if (name == "window") return EstimatorKind::Window;
  throw std::invalid_argument("unknown estimator '" + name + "' (expected mean, ema or window)");
}

const char* estimator_name(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::Mean: return "mean";
    case EstimatorKind::Ema: return "ema";
    case EstimatorKind::Window: return "window";
  }
  return "?";
}

UnsampledPolicy unsampled_from_name(const std::string& name) {
  if (name == "carry") return UnsampledPolicy::Carry;
  if (name == "hold") return UnsampledPolicy::Hold;
  throw std::invalid_argument("unknown unsampled-task policy '" + name + "' (expected carry or hold)");
}

const char* unsampled_name(UnsampledPolicy policy) { return policy == UnsampledPolicy::Carry ? "carry" : "hold"; }

void validate(const EstimatorConfig& c, const std::string& prefix) {
  if (!(c.ema_alpha > 0.0 && c.ema_alpha <= 1.0))
    throw std::invalid_argument(prefix + ".ema_alpha = " + base::num(c.ema_alpha) + ": needs 0 < alpha <= 1");
  if (c.window < 1 || c.window > (1 << 20))
    throw std::invalid_argument(prefix + ".window = " + std::to_string(c.window) + ": needs 1 <= window <= 2^20");
}

TaskStats::TaskStats(int num_tasks, EstimatorConfig config) : num_tasks_(num_tasks), config_(config) {
  if (num_tasks < 1) throw std::invalid_argument("task statistics: num_tasks = " + std::to_string(num_tasks));
  validate(config_, "estimator");
  const auto n = static_cast<std::size_t>(num_tasks);
  open_sum_.assign(n, 0.0);
  open_count_.assign(n, 0);
  last_count_.assign(n, 0);
  total_count_.assign(n, 0);
  cur_.assign(n, 0.0);
  prev_.assign(n, 0.0);
  has_cur_.assign(n, 0);
  has_prev_.assign(n, 0);
  if (config_.kind == EstimatorKind::Window) {
    ring_.assign(n * static_cast<std::size_t>(config_.window), 0.0);
    ring_size_.assign(n, 0);
    ring_head_.assign(n, 0);
  }
}

void TaskStats::add(int task, double value) {
  if (task < 0 || task >= num_tasks_)
    throw std::invalid_argument("episode for task " + std::to_string(task) + ", outside [0, " +
                                std::to_string(num_tasks_) + ")");
  if (!std::isfinite(value))
    throw std::invalid_argument("episode value " + base::num(value) + " for task " + std::to_string(task) +
                                " is not finite");
  open_sum_[task] += value;
  open_count_[task] += 1;
  total_count_[task] += 1;
  if (config_.kind == EstimatorKind::Window) {
    const std::size_t w = static_cast<std::size_t>(config_.window);
    ring_[static_cast<std::size_t>(task) * w + static_cast<std::size_t>(ring_head_[task])] = value;
    ring_head_[task] = (ring_head_[task] + 1) % config_.window;
    if (ring_size_[task] < config_.window) ring_size_[task] += 1;
  }
}

void TaskStats::end_stage() {
  const std::size_t w = static_cast<std::size_t>(config_.window);
  for (int t = 0; t < num_tasks_; ++t) {
    last_count_[t] = open_count_[t];
    if (open_count_[t] == 0) {
      // no episode this stage: carry R_{j-1} = R_j (progress 0), or hold both (progress kept)
      if (config_.unsampled == UnsampledPolicy::Carry && has_cur_[t]) {
        prev_[t] = cur_[t];
        has_prev_[t] = 1;
      }
    } else {
      const double stage_mean = open_sum_[t] / static_cast<double>(open_count_[t]);
      double r = stage_mean;
      if (config_.kind == EstimatorKind::Ema && has_cur_[t]) {
        r = config_.ema_alpha * stage_mean + (1.0 - config_.ema_alpha) * cur_[t];
      } else if (config_.kind == EstimatorKind::Window) {
        double s = 0.0;
        const double* v = &ring_[static_cast<std::size_t>(t) * w];
        for (std::int64_t i = 0; i < ring_size_[t]; ++i) s += v[i];
        r = s / static_cast<double>(ring_size_[t]);
      }
      if (has_cur_[t]) {
        prev_[t] = cur_[t];
        has_prev_[t] = 1;
      }
      cur_[t] = r;
      has_cur_[t] = 1;
    }
    open_sum_[t] = 0.0;
    open_count_[t] = 0;
  }
}

TaskStats::Raw TaskStats::raw() const {
  Raw r;
  r.open_sum = open_sum_;
  r.cur = cur_;
  r.prev = prev_;
  r.ring = ring_;
  r.open_count = open_count_;
  r.last_count = last_count_;
  r.total_count = total_count_;
  r.ring_size = ring_size_;
  r.ring_head = ring_head_;
  r.has_cur = has_cur_;
  r.has_prev = has_prev_;
  return r;
}

void TaskStats::set_raw(Raw r) {
  const auto n = static_cast<std::size_t>(num_tasks_);
  const std::size_t ring_n = config_.kind == EstimatorKind::Window ? n * static_cast<std::size_t>(config_.window) : 0;
  const std::size_t ring_t = config_.kind == EstimatorKind::Window ? n : 0;
  auto need = [](const char* field, std::size_t have, std::size_t want) {
    if (have != want)
      throw std::invalid_argument(std::string("task statistics: ") + field + " has " + std::to_string(have) +
                                  " entries, expected " + std::to_string(want));
  };
  need("open_sum", r.open_sum.size(), n);
  need("estimate", r.cur.size(), n);
  need("previous", r.prev.size(), n);
  need("window values", r.ring.size(), ring_n);
  need("open_count", r.open_count.size(), n);
  need("stage_count", r.last_count.size(), n);
  need("total_count", r.total_count.size(), n);
  need("window sizes", r.ring_size.size(), ring_t);
  need("window heads", r.ring_head.size(), ring_t);
  need("has_estimate", r.has_cur.size(), n);
  need("has_progress", r.has_prev.size(), n);
  for (std::size_t t = 0; t < n; ++t) {
    const std::string task = " of task " + std::to_string(t);
    if (!std::isfinite(r.open_sum[t]) || !std::isfinite(r.cur[t]) || !std::isfinite(r.prev[t]))
      throw std::invalid_argument("task statistics: non-finite sum or estimate" + task);
    if (r.open_count[t] < 0 || r.last_count[t] < 0 || r.total_count[t] < r.open_count[t])
      throw std::invalid_argument("task statistics: inconsistent episode counts" + task);
    if (r.has_cur[t] > 1 || r.has_prev[t] > 1 || (r.has_prev[t] && !r.has_cur[t]))
      throw std::invalid_argument("task statistics: inconsistent estimate flags" + task);
    if (ring_t) {
      if (r.ring_size[t] < 0 || r.ring_size[t] > config_.window || r.ring_head[t] < 0 || r.ring_head[t] >= config_.window)
        throw std::invalid_argument("task statistics: window size or head out of range" + task);
    }
  }
  for (double v : r.ring)
    if (!std::isfinite(v)) throw std::invalid_argument("task statistics: non-finite window value");
  open_sum_ = std::move(r.open_sum);
  cur_ = std::move(r.cur);
  prev_ = std::move(r.prev);
  ring_ = std::move(r.ring);
  open_count_ = std::move(r.open_count);
  last_count_ = std::move(r.last_count);
  total_count_ = std::move(r.total_count);
  ring_size_ = std::move(r.ring_size);
  ring_head_ = std::move(r.ring_head);
  has_cur_ = std::move(r.has_cur);
  has_prev_ = std::move(r.has_prev);
}

}  // namespace curriculum
