// Mirror symmetry for PPO (rsl_rl's symmetry_cfg): data augmentation with mirrored samples and the
// mirror loss of Mittal et al. 2024 ("Symmetry considerations for learning task symmetric robot
// policies"), over maps handed in by the task; PPO knows only signed permutations.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rl/ppo/mlp.h"
#include "rl/ppo/normalizer.h"

namespace rl {

// y = M x with y_i = sign_i x_{perm_i}: a mirror is a signed permutation that is its own inverse
struct SignedPermutation {
  std::vector<int> perm;
  std::vector<float> sign;  // +1 or -1
  int size() const { return int(perm.size()); }
  // throws std::invalid_argument naming `what` and the entry when the sizes differ from n, a sign is
  // not +-1, perm is not a permutation of 0..n-1, or M M != I
  void validate(int n, const std::string& what) const;
  template <class S>
  void apply(const S* x, S* y) const {
    for (int i = 0; i < size(); ++i) y[i] = S(sign[i]) * x[perm[i]];
  }
};

// the task's mirror of its observations (the critic's too when they differ) and of its actions
struct Symmetry {
  SignedPermutation obs, critic_obs, actions;  // critic_obs empty: the critic sees obs
};

// the mirror of normalized observations: with n = (x - m) / (s + eps) and x' = M x,
//   n'_i = a_i n_{perm_i} + b_i,  a_i = sign_i (s_{perm_i} + eps) / (s_i + eps),
//   b_i = (sign_i m_{perm_i} - m_i) / (s_i + eps);  without a normalizer a = sign, b = 0
template <class S>
struct NormalizedMirror {
  std::vector<int> perm;
  VecX<S> a, b;
  // norm nullptr: no normalizer
  void set(const SignedPermutation& m, const EmpiricalNormalizer<S>* norm);
  void apply(const S* x, S* y) const {
    for (int i = 0; i < int(perm.size()); ++i) y[i] = a[i] * x[perm[i]] + b[i];
  }
};

extern template struct NormalizedMirror<float>;
extern template struct NormalizedMirror<double>;

}  // namespace rl
