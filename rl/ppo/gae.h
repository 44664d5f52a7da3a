// Time-out bootstrapping, generalized advantage estimation and advantage normalization (rsl_rl).
#pragma once
#include <Eigen/Core>

#include "base/comm.h"

namespace rl {

// rsl_rl ppo.py process_env_step: on a time-out the episode is cut, not ended, so the reward of
// that step takes the discounted value of the state it was collected in:
//   r_n += gamma * V(s_n) * time_out_n    (n = 0 .. num_envs - 1, one step)
template <class S>
void bootstrap_time_outs(int num_envs, S gamma, const S* values, const S* time_outs, S* rewards);

// GAE (Schulman et al. 2016) over time-major [T, N] arrays (index t * N + n), as rsl_rl's
// compute_returns; done_t = 1 cuts the recursion (termination or time-out, the latter already
// bootstrapped into the reward):
//   delta_t = r_t + (1 - done_t) gamma V_{t+1} - V_t,   V_T = last_values
//   A_t     = delta_t + (1 - done_t) gamma lambda A_{t+1}
//   R_t     = A_t + V_t
template <class S>
void compute_gae(int num_steps, int num_envs, S gamma, S lam, const S* rewards, const S* dones, const S* values,
                 const S* last_values, S* returns, S* advantages);

// a = (a - mean(a)) / (std(a) + 1e-8), std with Bessel's correction as torch.Tensor.std()
template <class S>
void normalize_advantages(S* advantages, Eigen::Index n);
// the same over every rank's n samples (n may differ per rank): the sum, then the sum of squared
// deviations from the global mean, each added over the ranks in rank order (the one-process formula)
template <class S>
void normalize_advantages(S* advantages, Eigen::Index n, base::Comm& comm);

}  // namespace rl
