#include "curriculum/strategy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/format.h"

namespace curriculum {

StrategyKind strategy_from_name(const std::string& name) {
  if (name == "lp") return StrategyKind::LpAcrl;
  if (name == "alp") return StrategyKind::Alp;
  if (name == "plr") return StrategyKind::Plr;
  if (name == "lrpc") return StrategyKind::Lrpc;
  if (name == "sc") return StrategyKind::Sc;
  if (name == "uniform") return StrategyKind::Uniform;
  throw std::invalid_argument("unknown curriculum strategy '" + name + "' (expected lp, alp, plr, lrpc, sc or uniform)");
}

const char* strategy_name(StrategyKind kind) {
  switch (kind) {
    case StrategyKind::LpAcrl: return "lp";
    case StrategyKind::Alp: return "alp";
    case StrategyKind::Plr: return "plr";
    case StrategyKind::Lrpc: return "lrpc";
    case StrategyKind::Sc: return "sc";
    case StrategyKind::Uniform: return "uniform";
  }
  return "?";
}

// Ji et al. 2022 via the LP-ACRL paper, eq. (vxmax)
double sc_max(const ScConfig& sc, double k) { return sc.base + sc.gain / (1.0 + std::exp(-sc.rate * (k - sc.center))); }

void validate(const StrategyConfig& c, const TaskSpace& space) {
  if (!(std::isfinite(c.beta) && c.beta > 0.0))
    throw std::invalid_argument("curriculum.beta = " + base::num(c.beta) + ": needs a finite beta > 0");
  if (!(c.floor >= 0.0 && c.floor < 1.0))
    throw std::invalid_argument("curriculum.floor = " + base::num(c.floor) + ": needs 0 <= floor < 1");
  if (c.plr.prioritization != "rank" && c.plr.prioritization != "softmax")
    throw std::invalid_argument("curriculum.plr.prioritization = '" + c.plr.prioritization + "': expected rank or softmax");
  if (!(std::isfinite(c.plr.beta) && c.plr.beta > 0.0))
    throw std::invalid_argument("curriculum.plr.beta = " + base::num(c.plr.beta) + ": needs a finite beta > 0");
  if (c.kind != StrategyKind::Sc) return;
  const ScConfig& sc = c.sc;
  if (!space.has_dim(sc.dim))
    throw std::invalid_argument("curriculum.sc.dim = '" + sc.dim + "': the task space has no such dimension");
  const DimensionConfig& d = space.dim(space.dim_index(sc.dim));
  if (d.kind != DimKind::Continuous)
    throw std::invalid_argument("curriculum.sc.dim = '" + sc.dim + "': SC needs a continuous dimension");
  for (const auto& [key, v] : {std::pair{"base", sc.base}, {"gain", sc.gain}, {"rate", sc.rate}, {"center", sc.center}})
    if (!std::isfinite(v))
      throw std::invalid_argument(std::string("curriculum.sc.") + key + " = " + base::num(v) + " is not finite");
  if (sc.gain < 0.0 || sc.rate < 0.0)
    throw std::invalid_argument("curriculum.sc: gain = " + base::num(sc.gain) + ", rate = " + base::num(sc.rate) +
                                ": need >= 0");
  if (!(d.lo < sc.base))
    throw std::invalid_argument("curriculum.sc.base = " + base::num(sc.base) + ": must exceed the lower end " +
                                base::num(d.lo) + " of dimension '" + sc.dim + "'");
}

void strategy_scores(StrategyKind kind, const TaskStats& reward, const TaskStats& gae, std::vector<double>& score,
                     std::vector<unsigned char>* known) {
  const int n = reward.num_tasks();
  score.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<unsigned char> have(static_cast<std::size_t>(n), 0);
  for (int t = 0; t < n; ++t) {
    switch (kind) {
      case StrategyKind::LpAcrl:
        have[t] = reward.has_progress(t);
        score[t] = reward.progress(t);
        break;
      case StrategyKind::Alp:
        have[t] = reward.has_progress(t);
        score[t] = std::abs(reward.progress(t));
        break;
      case StrategyKind::Plr:
        have[t] = gae.has_estimate(t);
        score[t] = gae.estimate(t);
        break;
      case StrategyKind::Lrpc:
        have[t] = reward.has_estimate(t);
        score[t] = -reward.estimate(t);
        break;
      case StrategyKind::Sc:
      case StrategyKind::Uniform:
        break;
    }
  }
  // tasks without a score of their own get the mean of the known scores (0 when none is known)
  double sum = 0.0;
  int count = 0;
  for (int t = 0; t < n; ++t)
    if (have[t]) sum += score[t], ++count;
  const double fill = count ? sum / count : 0.0;
  for (int t = 0; t < n; ++t)
    if (!have[t]) score[t] = fill;
  if (known) *known = std::move(have);
}

void softmax_with_floor(const std::vector<double>& score, double beta, double floor, std::vector<double>& c) {
  const std::size_t n = score.size();
  c.resize(n);
  double top = score[0];
  for (double s : score) top = std::max(top, s);
  // softmax(s / beta), shifted by the maximum so exp never overflows
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    c[i] = std::exp((score[i] - top) / beta);
    sum += c[i];
  }
  const double uniform = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = (1.0 - floor) * c[i] / sum + floor * uniform;
}

void rank_with_floor(const std::vector<double>& score, double beta, double floor, std::vector<double>& c) {
  const std::size_t n = score.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  c.assign(n, 0.0);
  double sum = 0.0;
  for (std::size_t lo = 0; lo < n;) {
    std::size_t hi = lo + 1;
    while (hi < n && score[order[hi]] == score[order[lo]]) ++hi;
    // h = (1 / rank)^(1 / beta), averaged over the tied ranks lo + 1 .. hi
    double h = 0.0;
    for (std::size_t r = lo; r < hi; ++r) h += std::pow(1.0 / static_cast<double>(r + 1), 1.0 / beta);
    h /= static_cast<double>(hi - lo);
    for (std::size_t r = lo; r < hi; ++r) c[order[r]] = h;
    sum += h * static_cast<double>(hi - lo);
    lo = hi;
  }
  const double uniform = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = (1.0 - floor) * c[i] / sum + floor * uniform;
}

void sc_distribution(const ScConfig& sc, const TaskSpace& space, double k, std::vector<double>& c) {
  const int d = space.dim_index(sc.dim);
  const DimensionConfig& dim = space.dim(d);
  const double top = std::min(dim.hi, sc_max(sc, k));
  const double range = top - dim.lo;  // > 0: validate() keeps base above lo
  const int others = space.num_tasks() / dim.cells;
  c.resize(static_cast<std::size_t>(space.num_tasks()));
  for (int t = 0; t < space.num_tasks(); ++t) {
    const Interval iv = space.interval(t, d);
    const double covered = std::max(0.0, std::min(iv.b, top) - iv.a);
    c[t] = covered / range / others;
  }
}

void compute_distribution(const StrategyConfig& config, const TaskSpace& space, const TaskStats& reward,
                          const TaskStats& gae, double k, std::vector<double>& c) {
  const auto n = static_cast<std::size_t>(space.num_tasks());
  if (config.kind == StrategyKind::Uniform) {
    c.assign(n, 1.0 / static_cast<double>(n));
    return;
  }
  if (config.kind == StrategyKind::Sc) {
    sc_distribution(config.sc, space, k, c);
    return;
  }
  std::vector<double> score;
  strategy_scores(config.kind, reward, gae, score);
  if (config.kind == StrategyKind::Plr && config.plr.prioritization == "rank")
    rank_with_floor(score, config.plr.beta, config.floor, c);
  else
    softmax_with_floor(score, config.beta, config.floor, c);
}

}  // namespace curriculum
