// A synthetic multi-task learner, for the curriculum's tests and the defaults sweep
// (tools/bench/curriculum_sweep.cpp). It is not a locomotion model: each task's competence is a known
// function of how much it has been trained, so a curriculum's choices can be checked against the truth.
//
//   competence p_t(n) = 1 / (1 + exp(-(n - onset_t) / width_t)),  n = training units of task t
//   episodic reward   R  = r_min + (r_max - r_min) p_t(n) + N(0, noise_sd^2)
//   training: every env collects data on its task, 1 / episode_iterations units per PPO iteration, applied
//   at the end of the iteration (so one episode = one unit); with episode_iterations = 1 every env finishes
//   one episode per iteration
//   an unlearnable task has p = 0 forever; a gated task gains no units until its prerequisite's
//   competence reaches `mastery` (then it stays unlocked); `forget` units per iteration are lost by
//   every task (n never below 0)
//   transfer: a task also gains `transfer` x the units of each of its neighbours (grid: the cells one
//   vx, wz or level step away on the same terrain), the way a gait learnt at 1 m/s helps at 1.5 m/s
//   PLR's mean |GAE| proxy: (r_max - r_min) |p_t(n) - p_t(n - gae_lag)| + |N(0, noise_sd^2)| / 10,
//   the error of a critic that lags gae_lag units behind the policy
#pragma once
#include <string>
#include <vector>

#include "curriculum/curriculum.h"
#include "curriculum/rng.h"

namespace curriculum {

struct BanditTask {
  std::string name;
  double onset = 1000.0;   // units at which p = 0.5 (counted from the unlock)
  double width = 200.0;    // logistic width, units
  bool learnable = true;
  int prerequisite = -1;   // task that must be mastered first, -1 for none
  std::vector<int> neighbours{};  // tasks whose training transfers to this one
  double r_min = 0.0;
  double r_max = 20.0;
};

struct BanditConfig {
  std::vector<BanditTask> tasks;
  double noise_sd = 2.0;   // per-episode reward noise
  double mastery = 0.9;    // competence at which a task counts as mastered
  double forget = 0.0;     // units lost per iteration by every task
  double gae_lag = 200.0;  // PLR proxy's critic lag, units
  double transfer = 0.0;   // fraction of a neighbour's units this task gains
};

class Bandit {
 public:
  explicit Bandit(BanditConfig config);  // throws std::invalid_argument on a bad task
  int num_tasks() const { return static_cast<int>(config_.tasks.size()); }
  const BanditConfig& config() const { return config_; }

  double competence(int task) const;
  bool unlocked(int task) const { return unlocked_[task]; }
  bool mastered(int task) const { return competence(task) >= config_.mastery; }
  double units(int task) const { return units_[task]; }
  // one episode's noisy reward and PLR proxy at the current competence (does not train)
  double reward(int task, Pcg32& rng) const;
  double mean_abs_gae(int task, Pcg32& rng) const;
  // end of an iteration: train each task by its units of data, forget, unlock gated tasks
  void train(const std::vector<double>& units_per_task);

 private:
  double competence_at(int task, double n) const;
  BanditConfig config_;
  std::vector<double> units_;
  std::vector<unsigned char> unlocked_;
};

// The loop of a PPO run: episodes_per_iteration x episode_iterations envs, staggered so that
// episodes_per_iteration of them finish each iteration (as rsl_rl's random initial episode lengths do);
// an env draws its task from the current distribution when it resets, and its episode's reward is fed
// when it finishes, episode_iterations iterations later.
struct BanditRunConfig {
  int iterations = 1000;
  int episodes_per_iteration = 100;  // ~ 4096 envs x 24 steps / 1000-step episodes
  int episode_iterations = 1;        // PPO iterations an episode lasts (~ 1000 / 24 = 42 for full episodes)
  std::uint64_t seed = 7;            // rewards' noise (the curriculum samples with its own RNG)
  bool record = false;               // keep the distribution of every iteration
};

struct BanditRun {
  std::vector<int> master_iteration;       // per task: first iteration it was mastered, -1 never
  int all_mastered_iteration = -1;         // first iteration with every learnable task mastered
  std::vector<long> episodes;              // finished episodes per task
  double unlearnable_share = 0.0;          // fraction of all training data on unlearnable tasks
  double min_mastered_prob = 1.0;          // lowest probability of a task after its mastery
  std::vector<double> final_competence;
  std::vector<std::vector<double>> history;  // distribution at the start of each iteration (record)
};

// drive `cur` against `bandit` (both must have the same number of tasks)
BanditRun run_bandit(Curriculum& cur, Bandit& bandit, const BanditRunConfig& config);
// first iteration at which `fraction` of the learnable tasks were mastered (-1 if never)
int iteration_to_master_fraction(const BanditRun& run, const BanditConfig& bandit, double fraction);

// scenarios: "ladder" = 5 tasks (easy, medium, slow, gated on medium, unlearnable)
BanditConfig ladder_scenario();
// "grid" = experiment C's 600 cells with a synthetic difficulty over (vx, wz, terrain, level): onsets
// grow with difficulty, vx cells >= 3 are gated on the cell one vx level lower, the hardest 20% unlearnable
// transfer: see BanditConfig::transfer (0 = independent cells)
BanditConfig grid_scenario(const TaskSpace& experiment_c, double transfer = 0.0);

}  // namespace curriculum
