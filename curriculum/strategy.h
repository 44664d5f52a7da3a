// The curricula of SPEC section 5 as task-sampling distributions c over a TaskSpace.
//   lp       LP-ACRL  c_{j+1} = softmax(LP_j / beta),  LP_j = R_j - R_{j-1}     (paper, eq. LP-ACRL)
//   alp      ALP      softmax(|R_j - R_{j-1}| / beta)                          (Portelas et al. 2019)
//   plr      PLR      S = the task's mean |GAE| per episode (Jiang et al. 2021), by default ranked:
//                     c ∝ (1 / rank(S))^(1 / plr.beta) (their eq. 2, scale-free); plr.prioritization
//                     softmax gives the paper's softmax(S / beta)
//   lrpc     LRPC     softmax(-R_j / beta)
//   sc       SC       |v_x,max|(k) = 1 + 3 / (1 + exp(-0.002 (k - 1000))), commands uniform in range
//   uniform  Uniform  1 / N
// The softmax strategies mix with uniform: c = (1 - floor) softmax(score / beta) + floor / N, so every
// task keeps at least floor / N (floor = 0 is the paper's plain softmax).
// A task without the estimate its score needs (never seen; for lp/alp seen in only one stage) gets the
// mean score of the tasks that have one: it neither dominates nor starves, and the floor samples it.
// When no task has a score the distribution is uniform (this is also every curriculum's c_0).
//
// SC is a command-range function expressed over the task space: on its dimension (default "vx",
// continuous over [lo, hi]) the current range is [lo, min(hi, v_max(k))]; each cell gets the fraction of
// that range it covers, times 1/M over the cells of the other dimensions. A task drawn from this
// distribution whose command is then drawn uniformly in command_interval() (the cell clipped to the
// range) gives a command uniform over the whole current range, exactly the paper's SC. Its floor is 0
// (cells outside the range cannot be commanded) and it is recomputed every PPO iteration.
#pragma once
#include <string>
#include <vector>

#include "curriculum/task_space.h"
#include "curriculum/task_stats.h"

namespace curriculum {

enum class StrategyKind { LpAcrl, Alp, Plr, Lrpc, Sc, Uniform };

// the factory's names: lp | alp | plr | lrpc | sc | uniform; an unknown name throws
// std::invalid_argument listing the known ones
StrategyKind strategy_from_name(const std::string& name);
const char* strategy_name(StrategyKind kind);

// the SC schedule |v_max|(k) = base + gain / (1 + exp(-rate (k - center)))
struct ScConfig {
  std::string dim = "vx";  // the continuous dimension whose range grows
  double base = 1.0;
  double gain = 3.0;
  double rate = 0.002;
  double center = 1000.0;
};
double sc_max(const ScConfig& sc, double k);

// PLR's prioritization: rank (Jiang et al. 2021: h = 1 / rank(S), c ∝ h^(1 / beta)) or softmax(S / beta)
struct PlrConfig {
  std::string prioritization = "rank";  // rank | softmax
  double beta = 1.0;                    // rank: the exponent's temperature (1: c ∝ 1 / rank)
};

struct StrategyConfig {
  StrategyKind kind = StrategyKind::LpAcrl;
  double beta = 1.0;   // softmax temperature, in the units of the score (episodic reward for lp/alp/lrpc)
  double floor = 0.1;  // total probability mass mixed in uniformly, in [0, 1)
  ScConfig sc;
  PlrConfig plr;
};

// throws std::invalid_argument naming the key and value (beta, floor, sc.*; sc.dim must be a
// continuous dimension of `space` whose lo is below sc.base)
void validate(const StrategyConfig& config, const TaskSpace& space);

// per-task softmax argument before the division by beta: LP, |LP|, S or -R (mean-filled, see above);
// `known` (optional) gets 1 for the tasks that had their own score
void strategy_scores(StrategyKind kind, const TaskStats& reward, const TaskStats& gae, std::vector<double>& score,
                     std::vector<unsigned char>* known = nullptr);

// c = (1 - floor) softmax(score / beta) + floor / N (max-shifted, so any finite score is safe)
void softmax_with_floor(const std::vector<double>& score, double beta, double floor, std::vector<double>& c);

// c = (1 - floor) h / sum(h) + floor / N, h_i = (1 / rank_i)^(1 / beta), rank 1 the largest score;
// tied scores share the mean h of the ranks they span (all tied: uniform)
void rank_with_floor(const std::vector<double>& score, double beta, double floor, std::vector<double>& c);

// SC's distribution at PPO iteration k (see above)
void sc_distribution(const ScConfig& sc, const TaskSpace& space, double k, std::vector<double>& c);

// the distribution of `config.kind` for the next stage (Uniform / SC ignore the statistics)
void compute_distribution(const StrategyConfig& config, const TaskSpace& space, const TaskStats& reward,
                          const TaskStats& gae, double k, std::vector<double>& c);

}  // namespace curriculum
