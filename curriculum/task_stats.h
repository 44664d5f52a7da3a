// Per-task statistics over curriculum stages: the caller feeds one value per finished episode
// (its episodic reward, or PLR's mean |GAE|), end_stage() closes stage j and turns what the stage
// collected into the estimate R_j(zeta) of every task (paper: R_{c_j}(zeta) = E_{tau ~ c_j}[R_tau]).
//
// Estimators (config, EstimatorConfig::kind):
//   mean    R_j = mean of the values task zeta received during stage j
//   ema     R_j = alpha * (stage-j mean) + (1 - alpha) * R_{j-1}   (the first estimate is the stage mean)
//   window  R_j = mean of the task's last `window` values, over stage boundaries
// A task with no value in stage j (policy UnsampledPolicy):
//   carry   R_j = R_{j-1}: the estimate is carried, so its progress R_j - R_{j-1} is 0
//   hold    nothing moves: R_j and R_{j-1} stay those of the task's last stage with data, so its
//           progress stays the last one measured (the task keeps its score until it is seen again)
// A task that has never received a value has no estimate; one seen in only one stage has an estimate
// but no progress (has_progress() false).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace curriculum {

enum class EstimatorKind { Mean, Ema, Window };
enum class UnsampledPolicy { Carry, Hold };

struct EstimatorConfig {
  EstimatorKind kind = EstimatorKind::Ema;
  double ema_alpha = 0.5;  // ema: weight of the newest stage, in (0, 1]
  int window = 16;         // window: values kept per task, >= 1
  UnsampledPolicy unsampled = UnsampledPolicy::Carry;
};

// names as configs spell them; the parsers throw std::invalid_argument naming the value
EstimatorKind estimator_from_name(const std::string& name);   // mean | ema | window
const char* estimator_name(EstimatorKind kind);
UnsampledPolicy unsampled_from_name(const std::string& name);  // carry | hold
const char* unsampled_name(UnsampledPolicy policy);
// throws std::invalid_argument naming the key (prefix + ".ema_alpha", ...) and its value
void validate(const EstimatorConfig& config, const std::string& prefix);

class TaskStats {
 public:
  TaskStats(int num_tasks, EstimatorConfig config);

  // one finished episode's value for `task`; throws std::invalid_argument on a bad id or a non-finite value
  void add(int task, double value);
  // close the current stage: estimates R_j for every task, then open stage j + 1
  void end_stage();

  int num_tasks() const { return num_tasks_; }
  const EstimatorConfig& config() const { return config_; }

  // after the last end_stage()
  bool has_estimate(int task) const { return has_cur_[task] != 0; }
  bool has_progress(int task) const { return has_prev_[task] != 0; }
  double estimate(int task) const { return cur_[task]; }    // R_j (0 without an estimate)
  double previous(int task) const { return prev_[task]; }   // R_{j-1} (0 without progress)
  double progress(int task) const { return has_prev_[task] ? cur_[task] - prev_[task] : 0.0; }
  long stage_count(int task) const { return last_count_[task]; }   // values in the stage just closed
  long total_count(int task) const { return total_count_[task]; }  // values since the start
  long open_count(int task) const { return open_count_[task]; }    // values in the open stage

  // raw fields, for the curriculum's checkpoint (curriculum.cpp); sizes are checked by the loader
  struct Raw {
    std::vector<double> open_sum, cur, prev, ring;
    std::vector<std::int64_t> open_count, last_count, total_count, ring_size, ring_head;
    std::vector<std::uint8_t> has_cur, has_prev;
  };
  Raw raw() const;
  void set_raw(Raw raw);  // throws std::invalid_argument when a size or value does not fit

 private:
  int num_tasks_;
  EstimatorConfig config_;
  std::vector<double> open_sum_;        // sum of values in the open stage
  std::vector<std::int64_t> open_count_;
  std::vector<std::int64_t> last_count_;
  std::vector<std::int64_t> total_count_;
  std::vector<double> cur_, prev_;      // R_j, R_{j-1}
  std::vector<std::uint8_t> has_cur_, has_prev_;
  std::vector<double> ring_;            // window: num_tasks x window values
  std::vector<std::int64_t> ring_size_, ring_head_;
};

}  // namespace curriculum
