// Adam with PyTorch's semantics (torch.optim.Adam, no weight decay, no amsgrad); lr given per step.
#pragma once
#include <Eigen/Core>
#include <cstdint>

#include "rl/ppo/mlp.h"

namespace rl {

template <class S>
class Adam {
 public:
  Adam(Eigen::Index num_params, double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-8);

  // one step over all parameters (Kingma & Ba 2015, Algorithm 1, as PyTorch orders the operations):
  //   t += 1;  m = lerp(m, g, 1 - b1);  v = b2 v + (1 - b2) g^2
  //   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
  void step(S* params, const S* grads, double lr);

  Eigen::Index size() const { return m_.size(); }
  int64_t step_count() const { return t_; }
  const VecX<S>& m() const { return m_; }
  const VecX<S>& v() const { return v_; }
  // restores the moments and step count (a resume); sizes must match
  void set_state(int64_t step_count, const VecX<S>& m, const VecX<S>& v);

 private:
  double beta1_, beta2_, eps_;
  int64_t t_ = 0;
  VecX<S> m_, v_;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace rl
