// Evaluation of a trained policy over the tasks of its run's task space (`herd eval`, `herd experiment`).
//
// Every evaluated task runs `episodes` full episodes with the mean action (observation noise and pushes
// off), commands drawn inside the task's cells. Per task (curriculum/metrics.h): EPTE-SP of v_x and w_z
// (SPEC §6, denominator max(|cmd|, 0.1)), survival (no fall in the whole episode), mean alive steps,
// mean episodic reward, the fraction of successful episodes and the task's success (> 900 mean alive
// steps and both mean EPTE-SP < 30%). The success rate = successful tasks / evaluated tasks.
//
// Files, next to the checkpoint model_<it>.ckpt in the run folder:
//   model_<it>_eval.csv   one row per task:
//     task,name,<dimension columns>,episodes,epte_sp_vx,epte_sp_wz,survival,mean_alive_steps,mean_reward,
//     episode_success_rate,success
//     dimension columns: a continuous dimension d gives d_lo,d_hi (its |cmd| cell), a categorical one d
//     (the option name), in the task space's order
//   model_<it>_eval.json  {"checkpoint", "iteration", "tasks", "episodes_per_task", "success_rate",
//                          "mean_epte_sp_vx", "mean_epte_sp_wz", "mean_survival", "mean_reward", "seconds"}
#pragma once
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "curriculum/metrics.h"
#include "curriculum/task_space.h"
#include "rl/locomotion.h"
#include "rl/runner/config.h"

namespace rl {

// every task of a task space in turn: env e runs task e / envs_per_task, commands inside the cell
class EvalTaskSource : public rl::TaskSource {
 public:
  EvalTaskSource(const TaskSpaceSpec& spec, int envs_per_task);
  int next_task(int env) override { return env / per_task_; }
  rl::TaskInfo task_info(int task) const override;
  const curriculum::TaskSpace& space() const { return space_; }
  std::vector<terrain::TerrainKey> terrain_keys() const;

 private:
  TaskSpaceSpec spec_;
  curriculum::TaskSpace space_;
  int per_task_;
};

struct EvalOptions {
  int episodes = 16;        // per task
  uint64_t seed = 7;        // spawns and commands
  std::vector<int> tasks;   // task ids to evaluate (empty: all)
  int max_envs = 0;         // envs stepped at once (0: all tasks x episodes at once); tasks are never split
  std::ostream* out = nullptr;  // the per-task table (nullptr: silent)
};

struct EvalReport {
  std::string checkpoint, csv_path, json_path;
  std::vector<int> tasks;                          // evaluated task ids
  std::vector<curriculum::TaskMetrics> metrics;    // per entry of tasks
  double success_rate = 0.0, mean_epte_vx = 0.0, mean_epte_wz = 0.0, mean_survival = 0.0, mean_reward = 0.0;
  double seconds = 0.0;
};

// "all" or a comma-separated list of ids and ranges ("0,3,5-7"); throws std::invalid_argument naming
// the bad entry (not a number, outside 0..num_tasks-1, a duplicate)
std::vector<int> parse_task_list(const std::string& text, int num_tasks);

// the CSV header of a task space's eval file (see above)
std::vector<std::string> eval_csv_header(const curriculum::TaskSpace& space);

// evaluates checkpoint `ckpt` of the run in `run_dir` and writes the CSV and JSON next to it
EvalReport evaluate_run(const std::string& run_dir, const std::string& ckpt, const EvalOptions& opt);

// the success rate, means and seconds of an eval JSON (model_<it>_eval.json); nullopt when the file
// is missing or not JSON
std::optional<EvalReport> read_eval_summary(const std::string& json_path);

}  // namespace rl
