// The training config: one YAML file (a named task in rl/tasks/<name>.yaml, or a user's own), then
// dotted command-line overrides (key.path=value), read into TrainConfig. Every field has a default
// (the struct initializers); a key the struct does not have is an error naming the key and where it
// came from (the file, or the override); a value of the wrong type names the key and the value.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "curriculum/curriculum.h"
#include "rl/locomotion.h"
#include "rl/ppo/config.h"
#include "terrain/layout.h"

namespace rl {

// one command axis of the task space: |cmd| in [lo, hi] cut into `cells` tasks (a curriculum
// dimension when cells > 1 or lo < hi; a constant range otherwise)
struct CommandAxisConfig {
  double lo = 0.0;
  double hi = 0.0;
  int cells = 1;
};

// the task space of the run (SPEC §5): command axes and the terrain
struct TaskSpaceSpec {
  CommandAxisConfig vx{0.0, 4.0, 8};
  CommandAxisConfig vy;
  CommandAxisConfig wz;
  std::vector<std::string> terrain{"flat"};  // terrain type names (terrain/generators.h), a dimension when > 1
  int terrain_level = 2;                     // level of the non-flat types, 0..3
  // levels as a task dimension "level" (options "L<k>"), when given: they replace terrain_level;
  // a dimension when > 1 (experiment C: [0, 1, 2, 3])
  std::vector<int> terrain_levels;
};

struct TrainConfig {
  std::string experiment_name = "flat";  // logs/<experiment_name>/...
  std::string run_name;                  // suffix of the run folder (empty: none)
  uint64_t seed = 1;
  int num_envs = 4096;
  int max_iterations = 300;
  int save_interval = 50;     // checkpoint every this many iterations (and at the end)
  int num_threads = 2;        // threads of the run's pool: env steps and PPO's parts (ppo.num_threads)
  // rsl_rl's learn(init_at_random_ep_len=True), as legged_gym's and IsaacLab's train scripts call it:
  // each env's first episode starts at a random step, so time-outs do not all fall on one iteration
  bool init_at_random_ep_len = true;
  // training stops when more than this share of the envs blow up in one iteration (rl::Locomotion::blown_up)
  double max_blown_up_share = 0.01;
  // rsl_rl's logger key: "tensorboard" writes TensorBoard event files beside metrics.csv, "none" only
  // the CSV / JSONL metrics
  std::string logger = "tensorboard";
  rl::LocomotionConfig env;
  TaskSpaceSpec tasks;
  curriculum::CurriculumConfig curriculum;
  rl::PpoConfig ppo;
};

// rl/tasks/ in the source tree, and the file of a named task (throws naming the task and the folder
// when it has no file)
std::string task_config_dir();
std::string task_config_path(const std::string& task);

// reads `file` over the defaults, then applies `overrides` ("a.b.c=value", value parsed as YAML).
// Throws std::invalid_argument naming the file (or override), the key and the value.
TrainConfig load_train_config(const std::string& file, const std::vector<std::string>& overrides = {});
// the same from YAML text (source names the text in errors)
TrainConfig parse_train_config(const std::string& yaml_text, const std::string& source,
                               const std::vector<std::string>& overrides = {});

// the resolved config as YAML (every field); parse_train_config(to_yaml(c)) == c
std::string to_yaml(const TrainConfig& c);

// checks ranges (num_envs >= 1, ...) and the PPO and task settings; throws naming key and value
void validate(const TrainConfig& c);

// the curriculum task space of the spec (continuous dims vx, vy, wz when they vary; terrain when > 1;
// level when terrain_levels has > 1 entries)
curriculum::TaskSpaceConfig task_space_config(const TaskSpaceSpec& t);

// the terrain of a task of the spec's task space (its terrain and level cells, else the spec's single
// type and level), and every terrain a task of the spec can have
terrain::TerrainKey task_terrain(const TaskSpaceSpec& t, const curriculum::TaskSpace& space, int task);
std::vector<terrain::TerrainKey> task_terrain_keys(const TaskSpaceSpec& t);

// the env's TaskInfo of a task: a command axis that is a dimension of the space gets interval(dim)
// (the task's cell, or a curriculum's range in it), any other axis its constant range; the terrain
// of task_terrain. Throws std::out_of_range for a task outside the space.
rl::TaskInfo task_info_from_cells(const TaskSpaceSpec& t, const curriculum::TaskSpace& space, int task,
                                  const std::function<curriculum::Interval(int dim)>& interval);

}  // namespace rl
