#include "curriculum/task_space.h"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "base/format.h"

namespace curriculum {

namespace {

std::string dim_label(const DimensionConfig& d, std::size_t index) {
  return "task space dimension " + std::to_string(index) + " ('" + d.name + "')";
}

// 1.0 -> "1.0", 0.25 -> "0.25": short, but always with a decimal point
std::string fmt_bound(double x) {
  std::string s = base::num(x);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

void fnv_bytes(std::uint64_t& h, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ULL;
  }
}

}  // namespace

double draw_signed(const Interval& iv, Pcg32& rng) {
  const double magnitude = rng.uniform(iv.a, iv.b);
  return rng.sign() * magnitude;
}

TaskSpace::TaskSpace(TaskSpaceConfig config) : config_(std::move(config)) {
  if (config_.dims.empty()) throw std::invalid_argument("task space: no dimensions");
  std::set<std::string> names;
  for (std::size_t i = 0; i < config_.dims.size(); ++i) {
    const DimensionConfig& d = config_.dims[i];
    const std::string where = dim_label(d, i);
    if (d.name.empty()) throw std::invalid_argument(where + ": empty name");
    if (!names.insert(d.name).second) throw std::invalid_argument(where + ": duplicate name '" + d.name + "'");
    int n = 0;
    if (d.kind == DimKind::Categorical) {
      if (d.options.empty()) throw std::invalid_argument(where + ": categorical dimension without options");
      std::set<std::string> opts;
      for (const std::string& o : d.options) {
        if (o.empty()) throw std::invalid_argument(where + ": empty option name");
        if (!opts.insert(o).second) throw std::invalid_argument(where + ": duplicate option '" + o + "'");
      }
      n = static_cast<int>(d.options.size());
    } else {
      if (!std::isfinite(d.lo)) throw std::invalid_argument(where + ": lo = " + base::num(d.lo) + " is not finite");
      if (!std::isfinite(d.hi)) throw std::invalid_argument(where + ": hi = " + base::num(d.hi) + " is not finite");
      if (!(d.lo < d.hi))
        throw std::invalid_argument(where + ": range [" + base::num(d.lo) + ", " + base::num(d.hi) + "] needs lo < hi");
      if (d.cells < 1) throw std::invalid_argument(where + ": cells = " + std::to_string(d.cells) + ", needs >= 1");
      if (!d.options.empty()) throw std::invalid_argument(where + ": continuous dimension with options");
      n = d.cells;
    }
    sizes_.push_back(n);
  }
  // strides, last dimension fastest; reject spaces whose id would overflow an int
  strides_.assign(sizes_.size(), 1);
  long long total = 1;
  for (int d = static_cast<int>(sizes_.size()) - 1; d >= 0; --d) {
    strides_[d] = static_cast<int>(total);
    total *= sizes_[d];
    if (total > std::numeric_limits<int>::max())
      throw std::invalid_argument("task space: more than 2^31 - 1 tasks (at " + dim_label(config_.dims[d], d) + ")");
  }
  num_tasks_ = static_cast<int>(total);
}

int TaskSpace::dim_index(const std::string& name) const {
  for (std::size_t d = 0; d < config_.dims.size(); ++d)
    if (config_.dims[d].name == name) return static_cast<int>(d);
  throw std::out_of_range("task space: no dimension named '" + name + "'");
}

bool TaskSpace::has_dim(const std::string& name) const {
  for (const DimensionConfig& d : config_.dims)
    if (d.name == name) return true;
  return false;
}

std::vector<int> TaskSpace::cell(int task) const {
  if (task < 0 || task >= num_tasks_)
    throw std::out_of_range("task id " + std::to_string(task) + " outside [0, " + std::to_string(num_tasks_) + ")");
  std::vector<int> c(sizes_.size());
  for (std::size_t d = 0; d < sizes_.size(); ++d) c[d] = (task / strides_[d]) % sizes_[d];
  return c;
}

int TaskSpace::coordinate(int task, int d) const {
  if (task < 0 || task >= num_tasks_)
    throw std::out_of_range("task id " + std::to_string(task) + " outside [0, " + std::to_string(num_tasks_) + ")");
  if (d < 0 || d >= num_dims()) throw std::out_of_range("task space: no dimension " + std::to_string(d));
  return (task / strides_[d]) % sizes_[d];
}

int TaskSpace::task_id(const std::vector<int>& c) const {
  if (c.size() != sizes_.size())
    throw std::out_of_range("task cell has " + std::to_string(c.size()) + " coordinates, the space has " +
                            std::to_string(sizes_.size()) + " dimensions");
  int id = 0;
  for (std::size_t d = 0; d < sizes_.size(); ++d) {
    if (c[d] < 0 || c[d] >= sizes_[d])
      throw std::out_of_range(dim_label(config_.dims[d], d) + ": coordinate " + std::to_string(c[d]) +
                              " outside [0, " + std::to_string(sizes_[d]) + ")");
    id += c[d] * strides_[d];
  }
  return id;
}

Interval TaskSpace::cell_interval(int d, int c) const {
  const DimensionConfig& dc = dim(d);
  if (dc.kind != DimKind::Continuous)
    throw std::invalid_argument(dim_label(dc, d) + " is categorical: it has no interval");
  if (c < 0 || c >= dc.cells)
    throw std::out_of_range(dim_label(dc, d) + ": cell " + std::to_string(c) + " outside [0, " +
                            std::to_string(dc.cells) + ")");
  // both ends from the same formula, so neighbouring cells share their boundary exactly
  const double w = (dc.hi - dc.lo) / dc.cells;
  const double a = dc.lo + w * c;
  const double b = (c + 1 == dc.cells) ? dc.hi : dc.lo + w * (c + 1);
  return {a, b};
}

Interval TaskSpace::interval(int task, int d) const { return cell_interval(d, coordinate(task, d)); }

int TaskSpace::category(int task, int d) const {
  const DimensionConfig& dc = dim(d);
  if (dc.kind != DimKind::Categorical)
    throw std::invalid_argument(dim_label(dc, d) + " is continuous: it has no category");
  return coordinate(task, d);
}

const std::string& TaskSpace::category_name(int task, int d) const { return dim(d).options[category(task, d)]; }

std::string TaskSpace::dim_value_name(int task, int d) const {
  if (dim(d).kind == DimKind::Categorical) return category_name(task, d);
  const Interval iv = interval(task, d);
  return dim(d).name + "[" + fmt_bound(iv.a) + "," + fmt_bound(iv.b) + "]";
}

std::string TaskSpace::task_name(int task) const {
  std::string s;
  for (int d = 0; d < num_dims(); ++d) {
    if (d) s += ' ';
    s += dim_value_name(task, d);
  }
  return s;
}

std::uint64_t TaskSpace::fingerprint() const {
  std::uint64_t h = 14695981039346656037ULL;
  for (const DimensionConfig& d : config_.dims) {
    fnv_bytes(h, d.name.data(), d.name.size() + 0);
    const int kind = d.kind == DimKind::Categorical ? 1 : 2;
    fnv_bytes(h, &kind, sizeof kind);
    if (d.kind == DimKind::Categorical) {
      for (const std::string& o : d.options) {
        fnv_bytes(h, o.data(), o.size());
        fnv_bytes(h, "", 1);
      }
    } else {
      fnv_bytes(h, &d.lo, sizeof d.lo);
      fnv_bytes(h, &d.hi, sizeof d.hi);
      fnv_bytes(h, &d.cells, sizeof d.cells);
    }
    fnv_bytes(h, "|", 1);
  }
  return h;
}

TaskSpaceConfig experiment_a_config() {
  TaskSpaceConfig c;
  c.dims.push_back({"vx", DimKind::Continuous, {}, 0.0, 4.0, 8});
  return c;
}

TaskSpaceConfig experiment_b_config() {
  TaskSpaceConfig c;
  // the paper's order of Fig. b3: 0 descending stairs ... 5 flat
  c.dims.push_back({"terrain", DimKind::Categorical,
                    {"stairs_down", "stairs_up", "slope_up", "slope_down", "rough", "flat"}, 0.0, 0.0, 0});
  return c;
}

TaskSpaceConfig experiment_c_config() {
  TaskSpaceConfig c;
  c.dims.push_back({"vx", DimKind::Continuous, {}, 0.0, 2.5, 5});
  c.dims.push_back({"wz", DimKind::Continuous, {}, 0.0, 3.0, 6});
  c.dims.push_back({"terrain", DimKind::Categorical,
                    {"stairs_down", "stairs_up", "slope_up", "slope_down", "rough"}, 0.0, 0.0, 0});
  c.dims.push_back({"level", DimKind::Categorical, {"L0", "L1", "L2", "L3"}, 0.0, 0.0, 0});
  return c;
}

}  // namespace curriculum
