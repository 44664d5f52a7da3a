// Gaussian policy (MLP mean, learned state-independent std) and value MLP, as rsl_rl's ActorCritic.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "rl/ppo/mlp.h"
#include "rl/ppo/rng.h"

namespace rl {

// log N(a; mu, diag(sigma^2)) summed over the n action dimensions
template <class S>
S gaussian_log_prob(const S* a, const S* mu, const S* sigma, int n);

// entropy of N(mu, diag(sigma^2)): sum_i 0.5 + 0.5 log(2 pi) + log sigma_i
template <class S>
S gaussian_entropy(const S* sigma, int n);

// KL(old || new) of two diagonal Gaussians as rsl_rl computes it (with its 1e-5 inside the log):
//   sum_i log(s_new / s_old + 1e-5) + (s_old^2 + (mu_old - mu_new)^2) / (2 s_new^2) - 0.5
template <class S>
S gaussian_kl(const S* mu_old, const S* sigma_old, const S* mu_new, const S* sigma_new, int n);

template <class S>
class ActorCritic {
 public:
  // actor: num_obs -> actor_hidden -> num_actions; critic: num_critic_obs -> critic_hidden -> 1;
  // max_batch: the largest batch of any call (max of the env count and the minibatch size)
  ActorCritic(int num_obs, int num_critic_obs, int num_actions, const std::vector<int>& actor_hidden,
              const std::vector<int>& critic_hidden, double init_noise_std, int max_batch,
              Backend backend = Backend::Eigen);
  ActorCritic(const ActorCritic&) = delete;  // the MLPs point into params_
  ActorCritic& operator=(const ActorCritic&) = delete;

  // PyTorch default init of both MLPs (actor first, then critic), std = init_noise_std
  void init(Rng& rng);

  // the mean action on b observations (num_obs x b); returns num_actions x b
  const S* act_inference(const S* obs, int b);
  // a = mu + sigma * eps, eps ~ N(0, I) drawn in column order; writes actions (num_actions x b);
  // returns the mean (num_actions x b) of this forward
  const S* act(const S* obs, int b, Rng& rng, S* actions);
  // V(s) on b critic observations; returns 1 x b
  const S* evaluate(const S* critic_obs, int b);
  // throws std::runtime_error when a std entry is not finite and > 0 (torch's Normal refuses it)
  void check_std() const;
  // the parts both MLPs cut their batches into (Mlp::set_parts)
  void set_parts(const Parts& parts) {
    actor_.set_parts(parts);
    critic_.set_parts(parts);
  }

  int num_obs() const { return actor_.in_dim(); }
  int num_critic_obs() const { return critic_.in_dim(); }
  int num_actions() const { return actor_.out_dim(); }
  int max_batch() const { return actor_.max_batch(); }
  // room for batches of up to b samples in both MLPs
  void reserve(int b) {
    actor_.reserve(b);
    critic_.reserve(b);
  }
  Mlp<S>& actor() { return actor_; }
  Mlp<S>& critic() { return critic_; }
  const Mlp<S>& actor() const { return actor_; }
  const Mlp<S>& critic() const { return critic_; }

  // all trainable parameters in one vector: [actor | critic | std]; grads alike
  VecX<S>& params() { return params_; }
  const VecX<S>& params() const { return params_; }
  VecX<S>& grads() { return grads_; }
  Eigen::Index actor_size() const { return actor_.num_params(); }
  Eigen::Index critic_size() const { return critic_.num_params(); }
  Eigen::Index actor_offset() const { return 0; }
  Eigen::Index critic_offset() const { return actor_size(); }
  Eigen::Index std_offset() const { return actor_size() + critic_size(); }
  const S* std() const { return params_.data() + std_offset(); }
  S* std() { return params_.data() + std_offset(); }
  double mean_std() const;

 private:
  VecX<S> params_, grads_;
  Mlp<S> actor_, critic_;
};

extern template class ActorCritic<float>;
extern template class ActorCritic<double>;

}  // namespace rl
