// The discrete task space of LP-ACRL (paper, "Discrete Task Space"): a grid whose dimensions are
// categorical (named options, e.g. terrain type) or continuous ranges cut into equal sub-intervals
// (e.g. |v_x*| in [0, 2.5] cut into 5). A task instance zeta is one cell of the grid; it has an id.
//
// Task id <-> cell: mixed radix, row-major (the LAST dimension varies fastest, like a C array):
//   id = (((c_0 * n_1 + c_1) * n_2 + c_2) * ...) + c_{D-1},   0 <= c_d < n_d.
// Experiment C with dimensions (vx, wz, terrain, level) of sizes (5, 6, 5, 4):
//   id = ((vx * 6 + wz) * 5 + terrain) * 4 + level, so ids 0..3 are vx[0,0.5] wz[0,0.5] <terrain 0> L0..L3.
//
// Commands: a continuous dimension gives the interval [a, b] of a magnitude; draw_signed() draws
// uniformly inside it with a uniform random sign (SPEC section 5). The caller draws the commands
// (it knows which dimension is which command), through these interval lookups and an explicit RNG.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "curriculum/rng.h"

namespace curriculum {

enum class DimKind { Categorical, Continuous };

// one dimension as the config (YAML, later) spells it
struct DimensionConfig {
  std::string name;                  // unique, e.g. "vx", "wz", "terrain", "level"
  DimKind kind = DimKind::Continuous;
  std::vector<std::string> options;  // categorical: option names, unique, at least 1
  double lo = 0.0;                   // continuous: range [lo, hi], lo < hi, both finite
  double hi = 1.0;
  int cells = 1;                     // continuous: number of equal sub-intervals, >= 1
};

struct TaskSpaceConfig {
  std::vector<DimensionConfig> dims;  // at least one; the order fixes the id layout (see above)
};

struct Interval {
  double a = 0.0;
  double b = 0.0;
  double width() const { return b - a; }
  bool contains(double x) const { return x >= a && x <= b; }
};

// magnitude uniform in [iv.a, iv.b), sign +1 or -1 with probability 1/2 each
double draw_signed(const Interval& iv, Pcg32& rng);

class TaskSpace {
 public:
  // validates the config; throws std::invalid_argument naming the dimension and the bad value
  explicit TaskSpace(TaskSpaceConfig config);

  int num_tasks() const { return num_tasks_; }
  int num_dims() const { return static_cast<int>(config_.dims.size()); }
  const DimensionConfig& dim(int d) const { return config_.dims.at(d); }
  int dim_size(int d) const { return sizes_.at(d); }   // options or cells of dimension d
  int dim_index(const std::string& name) const;        // throws std::out_of_range naming it
  bool has_dim(const std::string& name) const;

  // id <-> cell (mixed radix, last dimension fastest); both throw std::out_of_range when out of range
  std::vector<int> cell(int task) const;
  int coordinate(int task, int d) const;                // cell(task)[d] without the vector
  int task_id(const std::vector<int>& cell) const;

  // what a task is on dimension d
  Interval interval(int task, int d) const;             // continuous only (throws otherwise)
  Interval cell_interval(int d, int c) const;           // continuous dimension d, cell c
  int category(int task, int d) const;                  // categorical only: option index
  const std::string& category_name(int task, int d) const;

  // "vx[1.0,1.5] wz[0.5,1.0] stairs_up L2": continuous as name[a,b], categorical as the option
  std::string task_name(int task) const;
  std::string dim_value_name(int task, int d) const;

  // 64-bit FNV-1a over the dimensions (names, kinds, options, ranges): identifies a layout in checkpoints
  std::uint64_t fingerprint() const;

  const TaskSpaceConfig& config() const { return config_; }

 private:
  TaskSpaceConfig config_;
  std::vector<int> sizes_;    // n_d
  std::vector<int> strides_;  // product of n_{d+1..D-1}
  int num_tasks_ = 0;
};

// Experiment C's 600-task space of SPEC section 5: vx [0,2.5]/5, wz [0,3]/6, 5 terrain types, 4 levels
TaskSpaceConfig experiment_c_config();
// Experiment A: |v_x*| in [0, 4] in 8 cells of 0.5
TaskSpaceConfig experiment_a_config();
// Experiment B: the 6 terrain types
TaskSpaceConfig experiment_b_config();

}  // namespace curriculum
