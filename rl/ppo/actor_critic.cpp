// The Gaussian actor-critic: sampling, log-probabilities, entropy and KL of diagonal Gaussians.
#include "rl/ppo/actor_critic.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace rl {

namespace {

std::vector<int> layer_sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}

}  // namespace

template <class S>
S gaussian_log_prob(const S* a, const S* mu, const S* sigma, int n) {
  // log p = sum_i -(a_i - mu_i)^2 / (2 sigma_i^2) - log sigma_i - log sqrt(2 pi)
  const S log_sqrt_2pi = S(0.5 * std::log(2.0 * std::numbers::pi));
  S lp = 0;
  for (int i = 0; i < n; ++i) {
    const S d = a[i] - mu[i];
    lp += -(d * d) / (S(2) * sigma[i] * sigma[i]) - std::log(sigma[i]) - log_sqrt_2pi;
  }
  return lp;
}

template <class S>
S gaussian_entropy(const S* sigma, int n) {
  const S c = S(0.5 + 0.5 * std::log(2.0 * std::numbers::pi));
  S h = 0;
  for (int i = 0; i < n; ++i) h += c + std::log(sigma[i]);
  return h;
}

template <class S>
S gaussian_kl(const S* mu_old, const S* sigma_old, const S* mu_new, const S* sigma_new, int n) {
  S kl = 0;
  for (int i = 0; i < n; ++i) {
    const S dm = mu_old[i] - mu_new[i];
    kl += std::log(sigma_new[i] / sigma_old[i] + S(1e-5)) +
          (sigma_old[i] * sigma_old[i] + dm * dm) / (S(2) * sigma_new[i] * sigma_new[i]) - S(0.5);
  }
  return kl;
}

template <class S>
ActorCritic<S>::ActorCritic(int num_obs, int num_critic_obs, int num_actions, const std::vector<int>& actor_hidden,
                            const std::vector<int>& critic_hidden, double init_noise_std, int max_batch,
                            Backend backend)
    : params_(VecX<S>::Zero(Mlp<S>::param_count(layer_sizes(num_obs, actor_hidden, num_actions)) +
                            Mlp<S>::param_count(layer_sizes(num_critic_obs, critic_hidden, 1)) + num_actions)),
      grads_(VecX<S>::Zero(params_.size())),
      actor_(layer_sizes(num_obs, actor_hidden, num_actions), params_.data(), grads_.data(), max_batch, backend),
      critic_(layer_sizes(num_critic_obs, critic_hidden, 1), params_.data() + actor_.num_params(),
              grads_.data() + actor_.num_params(), max_batch, backend) {
  for (int i = 0; i < num_actions; ++i) std()[i] = S(init_noise_std);
}

template <class S>
void ActorCritic<S>::init(Rng& rng) {
  actor_.init_default(rng);
  critic_.init_default(rng);
}

template <class S>
void ActorCritic<S>::check_std() const {
  for (int i = 0; i < num_actions(); ++i) {
    if (!(std::isfinite(double(std()[i])) && std()[i] > S(0))) {
      std::ostringstream s;
      s << "rl::ActorCritic: action std[" << i << "] = " << std()[i]
        << " is not a finite number > 0 (as torch.distributions.Normal, the policy cannot go on)";
      throw std::runtime_error(s.str());
    }
  }
}

template <class S>
const S* ActorCritic<S>::act_inference(const S* obs, int b) {
  return actor_.forward(obs, b);
}

template <class S>
const S* ActorCritic<S>::act(const S* obs, int b, Rng& rng, S* actions) {
  check_std();
  const S* mu = actor_.forward(obs, b);
  const int na = num_actions();
  const S* sigma = std();
  // a = mu + sigma * eps
  for (int j = 0; j < b; ++j)
    for (int i = 0; i < na; ++i)
      actions[j * na + i] = mu[j * na + i] + sigma[i] * S(rng.normal());
  return mu;
}

template <class S>
const S* ActorCritic<S>::evaluate(const S* critic_obs, int b) {
  return critic_.forward(critic_obs, b);
}

template <class S>
double ActorCritic<S>::mean_std() const {
  double m = 0;
  for (int i = 0; i < num_actions(); ++i) m += double(std()[i]);
  return m / num_actions();
}

template float gaussian_log_prob(const float*, const float*, const float*, int);
template double gaussian_log_prob(const double*, const double*, const double*, int);
template float gaussian_entropy(const float*, int);
template double gaussian_entropy(const double*, int);
template float gaussian_kl(const float*, const float*, const float*, const float*, int);
template double gaussian_kl(const double*, const double*, const double*, const double*, int);
template class ActorCritic<float>;
template class ActorCritic<double>;

}  // namespace rl
