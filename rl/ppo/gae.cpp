// GAE as rsl_rl's compute_returns, one env column at a time.
#include "rl/ppo/gae.h"

#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace rl {

template <class S>
void bootstrap_time_outs(int num_envs, S gamma, const S* values, const S* time_outs, S* rewards) {
  for (int n = 0; n < num_envs; ++n) rewards[n] += gamma * (values[n] * time_outs[n]);
}

template <class S>
void compute_gae(int num_steps, int num_envs, S gamma, S lam, const S* rewards, const S* dones, const S* values,
                 const S* last_values, S* returns, S* advantages) {
  for (int n = 0; n < num_envs; ++n) {
    S advantage = 0;
    for (int t = num_steps - 1; t >= 0; --t) {
      const Eigen::Index i = Eigen::Index(t) * num_envs + n;
      const S next_value = (t == num_steps - 1) ? last_values[n] : values[i + num_envs];
      const S not_terminal = S(1) - dones[i];
      // delta_t = r_t + (1 - d_t) gamma V_{t+1} - V_t
      const S delta = rewards[i] + not_terminal * gamma * next_value - values[i];
      // A_t = delta_t + (1 - d_t) gamma lambda A_{t+1}
      advantage = delta + not_terminal * gamma * lam * advantage;
      returns[i] = advantage + values[i];
    }
  }
  // advantages = returns - values (as rsl_rl: the difference, not the accumulator)
  const Eigen::Index total = Eigen::Index(num_steps) * num_envs;
  for (Eigen::Index i = 0; i < total; ++i) advantages[i] = returns[i] - values[i];
}

template <class S>
void normalize_advantages(S* a, Eigen::Index n) {
  if (n < 2) throw std::invalid_argument("rl::normalize_advantages: needs >= 2 samples, got " + std::to_string(n));
  double mean = 0;
  for (Eigen::Index i = 0; i < n; ++i) mean += double(a[i]);
  mean /= double(n);
  double ss = 0;
  for (Eigen::Index i = 0; i < n; ++i) ss += (double(a[i]) - mean) * (double(a[i]) - mean);
  const S m = S(mean);
  const S inv = S(1.0 / (std::sqrt(ss / double(n - 1)) + 1e-8));
  for (Eigen::Index i = 0; i < n; ++i) a[i] = (a[i] - m) * inv;
}

template <class S>
void normalize_advantages(S* a, Eigen::Index n, base::Comm& comm) {
  if (base::single(&comm)) return normalize_advantages(a, n);
  double sums[2] = {double(n), 0};
  for (Eigen::Index i = 0; i < n; ++i) sums[1] += double(a[i]);
  comm.allreduce_sum(std::span<double>(sums, 2));
  if (sums[0] < 2) throw std::invalid_argument("rl::normalize_advantages: needs >= 2 samples over all ranks, got " +
                                               std::to_string(int64_t(sums[0])));
  const double mean = sums[1] / sums[0];
  double ss = 0;
  for (Eigen::Index i = 0; i < n; ++i) ss += (double(a[i]) - mean) * (double(a[i]) - mean);
  comm.allreduce_sum(std::span<double>(&ss, 1));
  const S m = S(mean);
  const S inv = S(1.0 / (std::sqrt(ss / (sums[0] - 1)) + 1e-8));
  for (Eigen::Index i = 0; i < n; ++i) a[i] = (a[i] - m) * inv;
}

template void bootstrap_time_outs(int, float, const float*, const float*, float*);
template void bootstrap_time_outs(int, double, const double*, const double*, double*);
template void compute_gae(int, int, float, float, const float*, const float*, const float*, const float*, float*, float*);
template void compute_gae(int, int, double, double, const double*, const double*, const double*, const double*, double*,
                          double*);
template void normalize_advantages(float*, Eigen::Index);
template void normalize_advantages(double*, Eigen::Index);
template void normalize_advantages(float*, Eigen::Index, base::Comm&);
template void normalize_advantages(double*, Eigen::Index, base::Comm&);

}  // namespace rl
