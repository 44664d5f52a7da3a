#include "curriculum/report.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <vector>

#include "base/format.h"

namespace curriculum {

namespace {
std::string prefix(const Curriculum& cur) { return std::to_string(cur.iteration()) + "," + std::to_string(cur.stage()); }
}  // namespace

std::string csv_header(const TaskSpace& space) {
  std::string s = "iteration,stage";
  for (int t = 0; t < space.num_tasks(); ++t) s += ",\"" + space.task_name(t) + "\"";
  return s;
}

std::string distribution_csv_row(const Curriculum& cur) {
  std::string s = prefix(cur);
  for (double p : cur.distribution()) {
    s += ',';
    s += base::num_float(p);
  }
  return s;
}

std::string reward_csv_row(const Curriculum& cur) {
  std::string s = prefix(cur);
  const TaskStats& r = cur.rewards();
  for (int t = 0; t < r.num_tasks(); ++t) {
    s += ',';
    if (r.has_estimate(t)) s += base::num_float(r.estimate(t));
  }
  return s;
}

std::string summary(const Curriculum& cur, int top) {
  const std::vector<double>& c = cur.distribution();
  std::vector<int> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  // most probable first; ties by id, so the line is deterministic
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return c[a] > c[b]; });
  const std::vector<double> score = cur.scores();
  std::string s = "stage " + std::to_string(cur.stage()) + " (iteration " + std::to_string(cur.iteration()) + "):";
  const int n = std::min<int>(std::max(top, 0), static_cast<int>(order.size()));
  for (int i = 0; i < n; ++i) {
    const int t = order[i];
    char buf[96];
    if (cur.rewards().has_estimate(t))
      std::snprintf(buf, sizeof buf, " p=%.3f R=%.3g score=%+.3g", c[t], cur.rewards().estimate(t), score[t]);
    else
      std::snprintf(buf, sizeof buf, " p=%.3f R=- score=%+.3g", c[t], score[t]);
    s += (i ? "; " : " ") + cur.space().task_name(t) + buf;
  }
  return s;
}

}  // namespace curriculum
