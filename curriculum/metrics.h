// Evaluation metrics of the paper (section "EPTE-SP") and experiment C's success criterion.
//
// EPTE-SP of one episode and one commanded quantity (v_x or w_z):
//   e_t  = min(1, |cmd_t - actual_t| / max(|cmd_t|, d_min))   per-step percentage error, d_min = 0.1
//          (the denominator keeps near-zero commands finite; the clip makes a step count at most 100%)
//   eps  = mean of e_t over the non-fallen steps t = 0 .. k_f - 1
//   eps~ = (eps k_f + (K - k_f)) / K                         K = episode length, k_f = first fall step
//          (k_f = K without a fall: eps~ = eps; the K - k_f steps after a fall count as 100% each)
// A step is fed while the robot stands; the number of steps fed is k_f. An episode that ends by a fall
// at step k_f has been fed k_f steps; one that runs to its end has been fed K.
//
// Success of a task (experiment C): more than `min_alive_steps` (900) alive steps and EPTE-SP of both
// v_x and w_z below `max_epte` (0.30). An episode is a success when it meets this; a task is a success
// when its means over its evaluation episodes do (mean alive steps, mean EPTE-SP of v_x and of w_z).
#pragma once
#include <cstdint>
#include <vector>

namespace curriculum {

struct EpteConfig {
  double d_min = 0.1;  // denominator floor for |cmd|, in the command's units (m/s or rad/s)
};

struct SuccessConfig {
  int min_alive_steps = 900;  // strictly more alive steps than this
  double max_epte = 0.30;     // strictly below, for v_x and for w_z
};

// e_t of one step (throws std::invalid_argument on non-finite input or d_min <= 0)
double percentage_error(double cmd, double actual, double d_min);

// EPTE-SP accumulator for one env and one commanded quantity; reset() at every episode start
class EpteAccumulator {
 public:
  explicit EpteAccumulator(EpteConfig config = {});
  void reset();
  void add_step(double cmd, double actual);  // one non-fallen step
  int steps() const { return steps_; }       // k_f so far
  double mean_error() const;                 // eps (0 before any step)
  // eps~ for an episode of length K whose first fall came after steps() alive steps (none if steps() == K);
  // throws std::invalid_argument when K < 1 or steps() > K
  double epte_sp(int episode_length) const;

  // the running sum of e_t, for checkpoints; restore throws std::invalid_argument on a negative or
  // non-finite sum or a negative step count
  double error_sum() const { return sum_; }
  void restore(double error_sum, int steps);

 private:
  EpteConfig config_;
  double sum_ = 0.0;
  int steps_ = 0;
};

// one evaluated episode
struct EpisodeResult {
  int task = 0;
  double epte_vx = 1.0;   // eps~ of v_x
  double epte_wz = 1.0;   // eps~ of w_z
  int alive_steps = 0;    // k_f
  int length = 1000;      // K
  double reward = 0.0;    // episodic reward
};

// per-env tracker: v_x and w_z accumulators, alive steps and episodic reward of the running episode
class EpisodeTracker {
 public:
  explicit EpisodeTracker(EpteConfig config = {}) : vx_(config), wz_(config) {}
  void reset(int task);
  // one non-fallen step: commands, measured base velocities, the step's reward
  void add_step(double cmd_vx, double vx, double cmd_wz, double wz, double reward);
  // the result of the episode that ran `episode_length` steps or fell after the steps fed
  EpisodeResult finish(int episode_length) const;

  // the running episode, for checkpoints (restore validates like EpteAccumulator::restore)
  struct Raw {
    int task = 0;
    double vx_sum = 0.0, wz_sum = 0.0, reward = 0.0;
    int vx_steps = 0, wz_steps = 0;
  };
  Raw raw() const { return {task_, vx_.error_sum(), wz_.error_sum(), reward_, vx_.steps(), wz_.steps()}; }
  void restore(const Raw& r);

 private:
  int task_ = 0;
  EpteAccumulator vx_, wz_;
  double reward_ = 0.0;
};

bool episode_success(const EpisodeResult& r, const SuccessConfig& config = {});

// aggregate of one task's evaluation episodes
struct TaskMetrics {
  long episodes = 0;
  double mean_epte_vx = 0.0;
  double mean_epte_wz = 0.0;
  double mean_alive_steps = 0.0;
  double survival_rate = 0.0;  // fraction of episodes without a fall (alive_steps == length)
  double mean_reward = 0.0;
  double success_rate = 0.0;   // fraction of episodes that are a success
  bool success = false;        // the task is a success (criterion on its means, see above)
};

class MetricsAggregator {
 public:
  explicit MetricsAggregator(int num_tasks, SuccessConfig config = {});
  void add(const EpisodeResult& r);  // throws std::invalid_argument on a bad task id or values
  TaskMetrics task(int task) const;
  std::vector<TaskMetrics> all() const;
  // fraction of tasks that are a success, over the tasks with at least one episode (0 if none)
  double success_fraction() const;
  // mean of the tasks' mean reward over the task ids in `set` (tasks without episodes are skipped)
  double mean_reward_over(const std::vector<int>& set) const;
  int num_tasks() const { return static_cast<int>(count_.size()); }

 private:
  SuccessConfig config_;
  std::vector<long> count_, survived_, succeeded_;
  std::vector<double> sum_vx_, sum_wz_, sum_alive_, sum_reward_;
};

}  // namespace curriculum
