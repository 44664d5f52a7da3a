// A curriculum over a TaskSpace: the training loop feeds finished episodes, ends every PPO iteration,
// and draws a task for every env it resets. Every `stage_length` iterations the stage j closes: the
// per-task estimates R_j are updated (TaskStats) and the strategy computes c_{j+1} (strategy.h).
//
//   curriculum::Curriculum cur(space, config);
//   for each PPO iteration k:
//     for each env reset:  task = cur.sample_task();  cmd = cur.draw_command(task, vx_dim) ...
//     for each finished episode:  cur.add_episode(task, episodic_reward, mean_abs_gae);
//     cur.end_iteration();        // true when a new stage (new distribution) begins
//     log cur.distribution(), cur.stage(), cur.rewards().estimate(t) ...
//   checkpoint: blob = cur.save_state();  resume: cur.load_state(blob)
//
// Episodes count towards the stage in which they are fed (the stage in which they finish).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "curriculum/rng.h"
#include "curriculum/strategy.h"
#include "curriculum/task_space.h"
#include "curriculum/task_stats.h"

namespace curriculum {

// the defaults are the bandit measurements' choice (curriculum/README.md, "Defaults")
struct CurriculumConfig {
  std::string method = "lp";  // lp | alp | plr | lrpc | sc | uniform
  double beta = 1.0;            // softmax temperature (units of the score: episodic reward for lp/alp/lrpc)
  double floor = 0.1;           // probability mass mixed in uniformly, so no task starves
  int stage_length = 5;         // PPO iterations per curriculum stage
  EstimatorConfig estimator;    // how R_j is estimated from few episodes, and unsampled tasks
  ScConfig sc;                  // SC's schedule
  PlrConfig plr;                // PLR's prioritization (rank by default)
  std::uint64_t seed = 1;       // task sampling and command RNG
};

class Curriculum {
 public:
  // validates `config` against `space`; throws std::invalid_argument naming the key and value
  Curriculum(TaskSpace space, CurriculumConfig config);

  const TaskSpace& space() const { return space_; }
  const CurriculumConfig& config() const { return config_; }
  StrategyKind strategy() const { return strategy_.kind; }

  // one finished episode of `task`: its episodic reward, and for PLR its mean |GAE| (the mean over the
  // episode's steps of |advantage|); PLR without a finite mean_abs_gae throws
  void add_episode(int task, double episodic_reward);
  void add_episode(int task, double episodic_reward, double mean_abs_gae);

  // end of PPO iteration k: k += 1, and every stage_length iterations the stage closes and the
  // distribution is recomputed (SC: every iteration). Returns true when a stage closed.
  bool end_iteration();
  long iteration() const { return iteration_; }  // PPO iterations ended so far (k)
  long stage() const { return stage_; }          // stages closed so far (j)

  // the current task-sampling distribution c_j (num_tasks values summing to 1)
  const std::vector<double>& distribution() const { return dist_; }
  // a task id drawn from c_j, with the curriculum's own RNG or an explicit one
  int sample_task();
  int sample_task(Pcg32& rng) const;

  // the command interval of `task` on continuous dimension d: the cell's interval, clipped to SC's
  // current range on SC's dimension; draw_command: magnitude uniform inside it, random sign
  Interval command_interval(int task, int d) const;
  double draw_command(int task, int d);
  double draw_command(int task, int d, Pcg32& rng) const;

  // statistics for logs: episodic reward R_j (and LP through .progress()), PLR's |GAE| score
  const TaskStats& rewards() const { return reward_; }
  const TaskStats& gae_scores() const { return gae_; }
  // the strategy's per-task score before / beta (LP, |LP|, S, -R; 0 for sc / uniform)
  std::vector<double> scores() const;

  Pcg32& rng() { return rng_; }

  // checkpoint blob (base/sections.h): estimates, distribution, stage, iteration, RNG. load_state
  // throws std::runtime_error naming the section and what is wrong (truncated, bad magic, version,
  // checksum, another task space or config, invalid values) and then leaves *this unchanged.
  std::vector<std::uint8_t> save_state() const;
  void load_state(const std::vector<std::uint8_t>& blob);

  static constexpr std::uint32_t kStateVersion = 2;

 private:
  void update_distribution();
  static int validated_num_tasks(const TaskSpace& space, const CurriculumConfig& config);

  TaskSpace space_;
  CurriculumConfig config_;
  StrategyConfig strategy_;
  int sc_dim_ = -1;
  TaskStats reward_;
  TaskStats gae_;
  std::vector<double> dist_;
  std::vector<double> cdf_;
  long iteration_ = 0;
  long stage_ = 0;
  Pcg32 rng_;
};

// throws std::invalid_argument naming the key and value
void validate(const CurriculumConfig& config, const TaskSpace& space);

}  // namespace curriculum
