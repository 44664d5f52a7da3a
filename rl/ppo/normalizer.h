// Empirical observation normalization: running mean / variance over all samples seen (rsl_rl).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "base/comm.h"
#include "rl/ppo/mlp.h"

namespace rl {

// rsl_rl EmpiricalNormalization: y = (x - mean) / (std + eps); mean 0, var 1 before any update;
// update merges a batch (population variance) until `until` samples have been counted
template <class S>
class EmpiricalNormalizer {
 public:
  // until < 0: no limit
  EmpiricalNormalizer(int dim, double eps = 1e-2, int64_t until = -1);

  // merges b samples x (dim x b, column-major); no-op once count >= until
  //   count += b;  rate = b / count;  d = mean_x - mean
  //   mean += rate d;  var += rate (var_x - var + d (mean_x - mean_new));  std = sqrt(var)
  void update(const S* x, int b);
  // the same over every rank's batch (b samples here): each rank's count, mean and population
  // variance gathered and merged count-weighted in rank order (Chan et al. 1979), so every rank
  // merges the one batch of all ranks as update() would
  //   n = sum_r n_r;  mean_x = sum_r n_r mean_r / n;  var_x = sum_r n_r (var_r + (mean_r - mean_x)^2) / n
  void update(const S* x, int b, base::Comm& comm);
  // out = (x - mean) / (std + eps), dim x b; out may equal x
  void normalize(const S* x, int b, S* out) const;

  int dim() const { return int(mean_.size()); }
  double eps() const { return eps_; }
  int64_t until() const { return until_; }
  int64_t count() const { return count_; }
  const VecX<S>& mean() const { return mean_; }
  const VecX<S>& var() const { return var_; }
  const VecX<S>& std() const { return std_; }
  // restores a saved state (a resume); sizes must match, count >= 0
  void set_state(int64_t count, const VecX<S>& mean, const VecX<S>& var);

 private:
  void batch_moments(const S* x, int b);   // batch_mean_, batch_var_ of b samples
  void merge(int64_t b);                   // count_, mean_, var_, std_ with a batch of b samples

  double eps_;
  int64_t until_;
  int64_t count_ = 0;
  VecX<S> mean_, var_, std_;
  VecX<double> batch_mean_, batch_var_;  // scratch of update, sized once
  std::vector<double> mine_, ranks_;      // scratch of the merged update: (1 + 2 dim) per rank
};

extern template class EmpiricalNormalizer<float>;
extern template class EmpiricalNormalizer<double>;

}  // namespace rl
