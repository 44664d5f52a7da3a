// Adam, operation for operation as torch.optim.Adam's single-tensor path.
#include "rl/ppo/adam.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rl {

template <class S>
Adam<S>::Adam(Eigen::Index num_params, double beta1, double beta2, double eps)
    : beta1_(beta1), beta2_(beta2), eps_(eps), m_(VecX<S>::Zero(num_params)), v_(VecX<S>::Zero(num_params)) {}

template <class S>
void Adam<S>::step(S* params, const S* grads, double lr) {
  ++t_;
  // bias corrections in double, as PyTorch computes them as Python floats
  const double bc1 = 1.0 - std::pow(beta1_, double(t_));
  const double bc2_sqrt = std::sqrt(1.0 - std::pow(beta2_, double(t_)));
  const S step_size = S(lr / bc1);
  const S w1 = S(1.0 - beta1_), b2 = S(beta2_), w2 = S(1.0 - beta2_), inv_bc2 = S(bc2_sqrt), eps = S(eps_);
  S* m = m_.data();
  S* v = v_.data();
  const Eigen::Index n = m_.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    const S g = grads[i];
    m[i] += w1 * (g - m[i]);
    v[i] = v[i] * b2 + w2 * (g * g);
    const S denom = std::sqrt(v[i]) / inv_bc2 + eps;
    params[i] -= step_size * (m[i] / denom);
  }
}

template <class S>
void Adam<S>::set_state(int64_t step_count, const VecX<S>& m, const VecX<S>& v) {
  if (m.size() != m_.size() || v.size() != v_.size())
    throw std::invalid_argument("rl::Adam::set_state: " + std::to_string(m.size()) + " moments for " +
                                std::to_string(m_.size()) + " parameters");
  if (step_count < 0) throw std::invalid_argument("rl::Adam::set_state: step count " + std::to_string(step_count) + " < 0");
  t_ = step_count;
  m_ = m;
  v_ = v;
}

template class Adam<float>;
template class Adam<double>;

}  // namespace rl
