// The PPO algorithm: rollout recording, GAE, and the clipped-surrogate update with manual gradients.
#include "rl/ppo/ppo.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "rl/ppo/gae.h"

namespace rl {

double adapt_learning_rate(const PpoConfig& cfg, double lr, double kl) {
  if (cfg.schedule != LrSchedule::Adaptive) return lr;
  if (kl > cfg.desired_kl * 2.0) return std::max(cfg.lr_min, lr / cfg.lr_factor);
  if (kl < cfg.desired_kl / 2.0 && kl > 0.0) return std::min(cfg.lr_max, lr * cfg.lr_factor);
  return lr;
}

template <class S>
double clip_grad_norm(std::span<S> a, std::span<S> b, double max_norm) {
  double ss = 0;
  for (S g : a) ss += double(g) * double(g);
  for (S g : b) ss += double(g) * double(g);
  const double norm = std::sqrt(ss);
  // torch: clip_coef = max_norm / (norm + 1e-6), applied when < 1
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1.0) {
    const S c = S(coef);
    for (S& g : a) g *= c;
    for (S& g : b) g *= c;
  }
  return norm;
}

namespace {

// minibatch columns per sample: 2 with the symmetry augmentation (each sample and its mirror)
int minibatch_copies(const PpoConfig& cfg) { return cfg.symmetry.use_data_augmentation ? 2 : 1; }

int max_batch_of(const PpoConfig& cfg, int num_envs) {
  validate(cfg);
  if (num_envs < 1) throw std::invalid_argument("rl::Ppo: num_envs " + std::to_string(num_envs) + " must be >= 1");
  const int batch = num_envs * cfg.num_steps_per_env;
  if (cfg.num_mini_batches > batch)
    throw std::invalid_argument("ppo config: num_mini_batches = " + std::to_string(cfg.num_mini_batches) +
                                " exceeds the batch of " + std::to_string(batch) + " samples");
  return std::max(num_envs, minibatch_copies(cfg) * (batch / cfg.num_mini_batches));
}

}  // namespace

template <class S>
Ppo<S>::Ppo(const PpoConfig& cfg, int num_envs, int num_obs, int num_critic_obs, int num_actions, base::ThreadPool& pool)
    : Ppo(cfg, num_envs, num_obs, num_critic_obs, num_actions, &pool) {}

template <class S>
Ppo<S>::Ppo(const PpoConfig& cfg, int num_envs, int num_obs, int num_critic_obs, int num_actions)
    : Ppo(cfg, num_envs, num_obs, num_critic_obs, num_actions, nullptr) {}

template <class S>
Ppo<S>::Ppo(const PpoConfig& cfg, int num_envs, int num_obs, int num_critic_obs, int num_actions, base::ThreadPool* pool)
    : cfg_(cfg),
      num_envs_(num_envs),
      own_pool_(pool ? nullptr : std::make_unique<base::ThreadPool>(std::max(1, cfg.num_threads))),
      parts_{pool ? pool : own_pool_.get(), cfg.num_chunks, cfg.num_threads},
      policy_(num_obs, num_critic_obs > 0 ? num_critic_obs : num_obs, num_actions, cfg.actor_hidden,
              cfg.critic_hidden, cfg.init_noise_std, max_batch_of(cfg, num_envs), cfg.backend),
      optimizer_(policy_.params().size(), cfg.adam_beta1, cfg.adam_beta2, cfg.adam_eps),
      storage_(num_envs, cfg.num_steps_per_env, num_obs, num_critic_obs, num_actions),
      mb_(storage_.make_minibatch(cfg.num_mini_batches, minibatch_copies(cfg))),
      lr_(cfg.learning_rate),
      infer_obs_(MatX<S>::Zero(num_obs, policy_.max_batch())),
      last_critic_obs_(MatX<S>::Zero(storage_.num_critic_obs(), num_envs)),
      d_mu_(MatX<S>::Zero(num_actions, mb_.size)),
      d_value_(VecX<S>::Zero(mb_.size)),
      d_sigma_(VecX<double>::Zero(num_actions)),
      part_sums_(MatX<double>::Zero(3 + num_actions, parts_.count)) {
  if (cfg.empirical_normalization) {
    obs_norm_.emplace(num_obs, cfg.normalizer_eps, cfg.normalizer_until);
    if (storage_.separate_critic_obs())
      critic_obs_norm_.emplace(num_critic_obs, cfg.normalizer_eps, cfg.normalizer_until);
  }
  policy_.set_parts(parts_);
}

template <class S>
void Ppo<S>::init(Rng& rng) {
  policy_.init(rng);
}

template <class S>
void Ppo<S>::set_comm(base::Comm& comm) {
  if (storage_.step() != 0 || iteration_ != 0 || returns_ready_)
    throw std::logic_error("rl::Ppo::set_comm: call it before the first act");
  comm_ = &comm;
  storage_.set_ranks(comm.rank(), comm.size());
  if (base::single(comm_)) return;
  if (cfg_.num_mini_batches > storage_.global_batch_size())
    throw std::invalid_argument("ppo config: num_mini_batches = " + std::to_string(cfg_.num_mini_batches) +
                                " exceeds the batch of " + std::to_string(storage_.global_batch_size()) + " samples");
  // a rank's share of a minibatch: mean B / R, hypergeometric spread below sqrt(B / R); room for 8 of
  // those (a larger share grows the buffers)
  const int B = storage_.minibatch_size(cfg_.num_mini_batches);
  const double mean = double(B) / comm.size();
  mb_ = Minibatch<S>{};
  mb_.copies = minibatch_copies(cfg_);
  mb_.obs.resize(storage_.num_obs(), 0);
  reserve_minibatch(std::min(B, int(std::ceil(mean + 8.0 * std::sqrt(mean) + 16.0))));
  reduce_buf_.assign(size_t(policy_.params().size()) + 4, S(0));
}

template <class S>
void Ppo<S>::reserve_minibatch(int b) {
  const int copies = minibatch_copies(cfg_);
  const Eigen::Index c = Eigen::Index(b) * copies;
  if (c > mb_.obs.cols()) {
    mb_.obs.resize(mb_.obs.rows(), c);
    if (mb_.critic_obs.size() || storage_.separate_critic_obs()) mb_.critic_obs.resize(storage_.num_critic_obs(), c);
    for (MatX<S>* m : {&mb_.actions, &mb_.old_mu, &mb_.old_sigma}) m->resize(policy_.num_actions(), c);
    for (VecX<S>* v : {&mb_.old_log_prob, &mb_.old_values, &mb_.returns, &mb_.advantages}) v->resize(c);
  }
  if (c > d_mu_.cols()) {
    d_mu_.resize(policy_.num_actions(), c);
    d_value_.resize(c);
  }
  policy_.reserve(int(c));
  if (policy_.max_batch() > infer_obs_.cols()) infer_obs_.resize(infer_obs_.rows(), policy_.max_batch());
}

template <class S>
void Ppo<S>::set_symmetry(const Symmetry& sym) {
  sym.obs.validate(storage_.num_obs(), "observation mirror");
  if (storage_.separate_critic_obs())
    sym.critic_obs.validate(storage_.num_critic_obs(), "critic observation mirror");
  else if (sym.critic_obs.size() != 0)
    throw std::invalid_argument("symmetry: a critic observation mirror was given, but the critic sees the actor's observations");
  sym.actions.validate(policy_.num_actions(), "action mirror");
  sym_ = sym;
  has_symmetry_ = true;
  refresh_mirrors();
}

template <class S>
void Ppo<S>::require_symmetry() const {
  if (!has_symmetry_) throw std::logic_error("rl::Ppo: ppo.symmetry is on but the task gave no mirror maps (set_symmetry)");
}

template <class S>
void Ppo<S>::refresh_mirrors() {
  obs_mirror_.set(sym_.obs, obs_norm_ ? &*obs_norm_ : nullptr);
  if (storage_.separate_critic_obs())
    critic_obs_mirror_.set(sym_.critic_obs, critic_obs_norm_ ? &*critic_obs_norm_ : nullptr);
}

template <class S>
void Ppo<S>::augment(Minibatch<S>& mb) {
  require_symmetry();
  const int B = mb.originals;
  if (mb.size != 2 * B) throw std::invalid_argument("rl::Ppo::augment: a minibatch of " + std::to_string(mb.size) +
                                                    " columns for " + std::to_string(B) + " samples and their mirrors");
  // each part mirrors a range of samples
  auto job = [&](int part, int parts) {
    int j0, j1;
    split_range(B, part, parts, j0, j1);
    for (int j = j0; j < j1; ++j) {
      const int k = B + j;
      obs_mirror_.apply(mb.obs.col(j).data(), mb.obs.col(k).data());
      if (mb.critic_obs.size()) critic_obs_mirror_.apply(mb.critic_obs.col(j).data(), mb.critic_obs.col(k).data());
      sym_.actions.apply(mb.actions.col(j).data(), mb.actions.col(k).data());
      sym_.actions.apply(mb.old_mu.col(j).data(), mb.old_mu.col(k).data());
      // the std is state-independent: the mirrored sample's is the permuted one (signs do not apply)
      for (int i = 0; i < sym_.actions.size(); ++i) mb.old_sigma(i, k) = mb.old_sigma(sym_.actions.perm[i], j);
      mb.old_log_prob[k] = mb.old_log_prob[j];
      mb.old_values[k] = mb.old_values[j];
      mb.returns[k] = mb.returns[j];
      mb.advantages[k] = mb.advantages[j];
    }
  };
  parts_.run(job);
}

template <class S>
void Ppo<S>::check_finite(const S* x, int rows, const char* what) const {
  const Eigen::Index n = Eigen::Index(rows) * num_envs_;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!std::isfinite(double(x[k]))) {
      std::ostringstream s;
      s << "rl::Ppo: " << what << " entry " << (k % rows) << " of env " << (k / rows) << " is " << x[k];
      throw std::invalid_argument(s.str());
    }
  }
}

template <class S>
const S* Ppo<S>::act(const S* obs, const S* critic_obs, Rng& rng) {
  if (storage_.full())
    throw std::logic_error("rl::Ppo::act: the storage holds " + std::to_string(storage_.num_steps()) +
                           " steps already (compute_returns and update first)");
  const int t = storage_.step(), n = num_envs_, na = policy_.num_actions();
  check_finite(obs, storage_.num_obs(), "observation");
  // observations as the networks see them, into the storage (rsl_rl v2: the normalizer learns each obs)
  S* o = RolloutStorage<S>::at(storage_.observations, t, n);
  if (obs_norm_) {
    if (comm_) obs_norm_->update(obs, n, *comm_);
    else obs_norm_->update(obs, n);
    obs_norm_->normalize(obs, n, o);
  } else {
    std::copy(obs, obs + Eigen::Index(storage_.num_obs()) * n, o);
  }
  const S* c = o;
  if (storage_.separate_critic_obs()) {
    if (critic_obs == nullptr) throw std::invalid_argument("rl::Ppo::act: critic observations expected, got nullptr");
    check_finite(critic_obs, storage_.num_critic_obs(), "critic observation");
    S* co = RolloutStorage<S>::at(storage_.critic_observations, t, n);
    if (critic_obs_norm_) {
      if (comm_) critic_obs_norm_->update(critic_obs, n, *comm_);
      else critic_obs_norm_->update(critic_obs, n);
      critic_obs_norm_->normalize(critic_obs, n, co);
    } else {
      std::copy(critic_obs, critic_obs + Eigen::Index(storage_.num_critic_obs()) * n, co);
    }
    c = co;
  }
  // a ~ N(mu(s), sigma), log pi(a | s), V(s)
  S* a = RolloutStorage<S>::at(storage_.actions, t, n);
  // eps of env g of ranks x N at draws 2 na g .. (a normal takes two): skip the ranks before, then after
  const bool parallel = !base::single(comm_);
  const uint64_t per_rank = 2ULL * uint64_t(na) * uint64_t(n);
  if (parallel) rng.discard(per_rank * uint64_t(comm_->rank()));
  const S* mu = policy_.act(o, n, rng, a);
  if (parallel) rng.discard(per_rank * uint64_t(comm_->size() - 1 - comm_->rank()));
  S* mu_dst = RolloutStorage<S>::at(storage_.mu, t, n);
  S* sigma_dst = RolloutStorage<S>::at(storage_.sigma, t, n);
  std::copy(mu, mu + Eigen::Index(na) * n, mu_dst);
  const S* sigma = policy_.std();
  for (int j = 0; j < n; ++j) std::copy(sigma, sigma + na, sigma_dst + Eigen::Index(j) * na);
  S* lp = storage_.log_probs.data() + Eigen::Index(t) * n;
  for (int j = 0; j < n; ++j)
    lp[j] = gaussian_log_prob(a + Eigen::Index(j) * na, mu_dst + Eigen::Index(j) * na, sigma, na);
  const S* v = policy_.evaluate(c, n);
  std::copy(v, v + n, storage_.values.data() + Eigen::Index(t) * n);
  return a;
}

template <class S>
void Ppo<S>::process_env_step(const S* rewards, const uint8_t* dones, const uint8_t* time_outs) {
  if (storage_.full()) throw std::logic_error("rl::Ppo::process_env_step: no act() to answer (storage full)");
  const int t = storage_.step(), n = num_envs_;
  const Eigen::Index base = Eigen::Index(t) * n;
  for (int j = 0; j < n; ++j) {
    if (!std::isfinite(double(rewards[j])))
      throw std::invalid_argument("rl::Ppo::process_env_step: reward of env " + std::to_string(j) + " is " +
                                  std::to_string(double(rewards[j])));
    if (dones[j] > 1 || (time_outs && time_outs[j] > 1))
      throw std::invalid_argument("rl::Ppo::process_env_step: dones / time_outs of env " + std::to_string(j) +
                                  " must be 0 or 1");
    if (time_outs && time_outs[j] && !dones[j])
      throw std::invalid_argument("rl::Ppo::process_env_step: env " + std::to_string(j) +
                                  " timed out but is not done (a time-out ends the episode)");
    storage_.rewards[base + j] = rewards[j];
    storage_.dones[base + j] = S(dones[j]);
    storage_.time_outs[base + j] = time_outs ? S(time_outs[j]) : S(0);
  }
  // r += gamma V(s) time_out: the cut episode keeps the value of its state
  bootstrap_time_outs(n, S(cfg_.gamma), storage_.values.data() + base, storage_.time_outs.data() + base,
                      storage_.rewards.data() + base);
  storage_.add_step();
}

template <class S>
void Ppo<S>::compute_returns(const S* last_critic_obs) {
  if (!storage_.full())
    throw std::logic_error("rl::Ppo::compute_returns: " + std::to_string(storage_.step()) + " of " +
                           std::to_string(storage_.num_steps()) + " steps recorded");
  const int n = num_envs_, nc = storage_.num_critic_obs();
  check_finite(last_critic_obs, nc, "last critic observation");
  // the same normalizer as the critic's input at act(), without learning from these samples
  const std::optional<EmpiricalNormalizer<S>>& norm = storage_.separate_critic_obs() ? critic_obs_norm_ : obs_norm_;
  if (norm)
    norm->normalize(last_critic_obs, n, last_critic_obs_.data());
  else
    std::copy(last_critic_obs, last_critic_obs + Eigen::Index(nc) * n, last_critic_obs_.data());
  const S* last_values = policy_.evaluate(last_critic_obs_.data(), n);
  compute_gae(storage_.num_steps(), n, S(cfg_.gamma), S(cfg_.lam), storage_.rewards.data(), storage_.dones.data(),
              storage_.values.data(), last_values, storage_.returns.data(), storage_.advantages.data());
  if (!cfg_.normalize_advantage_per_mini_batch) {
    if (comm_) normalize_advantages(storage_.advantages.data(), storage_.advantages.size(), *comm_);
    else normalize_advantages(storage_.advantages.data(), storage_.advantages.size());
  }
  returns_ready_ = true;
}

template <class S>
LossTerms Ppo<S>::loss_and_grad(const Minibatch<S>& mb) {
  const int B = mb.size, B0 = mb.originals > 0 ? mb.originals : mb.size, na = policy_.num_actions();
  // the means are over the minibatch of all ranks (this rank may hold none of it)
  const int B_all = mb.total > 0 ? mb.total : B, B0_all = mb.total_originals > 0 ? mb.total_originals : B0;
  const S clip = S(cfg_.clip_param);
  policy_.grads().setZero();
  const S* mu = B > 0 ? policy_.actor().forward(mb.obs.data(), B) : nullptr;
  const S* values = B > 0 ? policy_.critic().forward(mb.critic_input(), B) : nullptr;
  const S* sigma = policy_.std();
  const double inv_b = 1.0 / B_all;
  // per-sample terms in parts, each a range of samples; its sums in a column of part_sums_ (surrogate,
  // value loss, KL, then d sigma), added in part order (the same result for the same part count)
  auto job = [&](int part, int parts) {
    int j0, j1;
    split_range(B, part, parts, j0, j1);
    double surrogate = 0, value_loss = 0, kl = 0;
    double* d_sigma = part_sums_.col(part).data() + 3;
    std::fill(d_sigma, d_sigma + na, 0.0);
    for (int j = j0; j < j1; ++j) {
      const S* a = mb.actions.data() + Eigen::Index(j) * na;
      const S* m = mu + Eigen::Index(j) * na;
      // KL(old || current) over the original samples, without gradient (rsl_rl adapts the lr with it)
      if (j < B0)
        kl += double(gaussian_kl(mb.old_mu.data() + Eigen::Index(j) * na, mb.old_sigma.data() + Eigen::Index(j) * na, m,
                               sigma, na));
      // clipped surrogate: max(-A r, -A clip(r, 1 - c, 1 + c)), r = exp(log pi - log pi_old)
      const S lp = gaussian_log_prob(a, m, sigma, na);
      const S ratio = std::exp(lp - mb.old_log_prob[j]);
      const S adv = mb.advantages[j];
      const S s1 = -adv * ratio;
      const S s2 = -adv * std::clamp(ratio, S(1) - clip, S(1) + clip);
      surrogate += double(std::max(s1, s2));
      // d max / d r as torch (a tie splits the gradient); clamp passes it inside [1 - c, 1 + c]
      const S inside = (ratio >= S(1) - clip && ratio <= S(1) + clip) ? S(1) : S(0);
      const S w1 = s1 > s2 ? S(1) : (s1 == s2 ? S(0.5) : S(0));
      const S w2 = s2 > s1 ? S(1) : (s1 == s2 ? S(0.5) : S(0));
      const S d_ratio = S(inv_b) * (-adv) * (w1 + w2 * inside);
      const S d_lp = d_ratio * ratio;
      // d log pi / d mu_i = (a_i - mu_i) / sigma_i^2;  d log pi / d sigma_i = (a_i - mu_i)^2 / sigma_i^3 - 1 / sigma_i
      for (int i = 0; i < na; ++i) {
        const S e = a[i] - m[i];
        d_mu_(i, j) = d_lp * e / (sigma[i] * sigma[i]);
        d_sigma[i] += double(d_lp) * (double(e) * double(e) / (double(sigma[i]) * sigma[i] * sigma[i]) - 1.0 / sigma[i]);
      }
      // value loss: max((V - R)^2, (V_old + clip(V - V_old, -c, c) - R)^2), or (V - R)^2
      const S v = values[j], v_old = mb.old_values[j], ret = mb.returns[j];
      const S vcoef = S(cfg_.value_loss_coef * inv_b);
      if (cfg_.use_clipped_value_loss) {
        const S dv = v - v_old;
        const S vc = v_old + std::clamp(dv, -clip, clip);
        const S l1 = (v - ret) * (v - ret), l2 = (vc - ret) * (vc - ret);
        value_loss += double(std::max(l1, l2));
        const S v_inside = (dv >= -clip && dv <= clip) ? S(1) : S(0);
        const S u1 = l1 > l2 ? S(1) : (l1 == l2 ? S(0.5) : S(0));
        const S u2 = l2 > l1 ? S(1) : (l1 == l2 ? S(0.5) : S(0));
        d_value_[j] = vcoef * (u1 * S(2) * (v - ret) + u2 * S(2) * (vc - ret) * v_inside);
      } else {
        value_loss += double((ret - v) * (ret - v));
        d_value_[j] = vcoef * S(2) * (v - ret);
      }
    }
    part_sums_(0, part) = surrogate;
    part_sums_(1, part) = value_loss;
    part_sums_(2, part) = kl;
  };
  parts_.run(job);
  // mirror loss (rsl_rl): coeff * mean over the mirrored half of (mu(M s) - M mu(s))^2, mu(s) detached
  double mirror = 0;
  if (cfg_.symmetry.use_mirror_loss && B == 2 * B0) {
    const double inv_n = 1.0 / (double(B0_all) * na);
    const S g = S(2.0 * cfg_.symmetry.mirror_loss_coeff * inv_n);
    for (int j = 0; j < B0; ++j) {
      const S* m = mu + Eigen::Index(j) * na;
      const S* mm = mu + Eigen::Index(B0 + j) * na;
      for (int i = 0; i < na; ++i) {
        const S d = mm[i] - S(sym_.actions.sign[i]) * m[sym_.actions.perm[i]];
        mirror += double(d) * double(d);
        d_mu_(i, B0 + j) += g * d;
      }
    }
    mirror *= inv_n;
  }
  double surrogate = 0, value_loss = 0, kl = 0;
  d_sigma_.setZero();
  for (int p = 0; p < parts_.count; ++p) {
    surrogate += part_sums_(0, p);
    value_loss += part_sums_(1, p);
    kl += part_sums_(2, p);
    for (int i = 0; i < na; ++i) d_sigma_[i] += part_sums_(3 + i, p);
  }
  // entropy bonus: the std is state-independent, so every sample has the same entropy
  const double entropy = double(gaussian_entropy(sigma, na));
  // (once over the ranks: rank 0 adds it)
  if (comm_ == nullptr || comm_->rank() == 0)
    for (int i = 0; i < na; ++i) d_sigma_[i] -= cfg_.entropy_coef / double(sigma[i]);
  if (B > 0) {
    policy_.actor().backward(mb.obs.data(), d_mu_.data(), B);
    policy_.critic().backward(mb.critic_input(), d_value_.data(), B);
  }
  S* g_std = policy_.grads().data() + policy_.std_offset();
  for (int i = 0; i < na; ++i) g_std[i] += S(d_sigma_[i]);

  LossTerms out;
  out.surrogate = surrogate * inv_b;
  out.value = value_loss * inv_b;
  out.entropy = entropy;
  out.kl = kl / B0_all;
  out.mirror = mirror;
  out.total = out.surrogate + cfg_.value_loss_coef * out.value - cfg_.entropy_coef * out.entropy +
              cfg_.symmetry.mirror_loss_coeff * mirror;
  return out;
}

template <class S>
PpoStats Ppo<S>::update(Rng& rng) {
  if (!returns_ready_) throw std::logic_error("rl::Ppo::update: compute_returns first");
  const int M = cfg_.num_mini_batches;
  PpoStats st;
  storage_.shuffle(rng, M);
  VecX<S>& g = policy_.grads();
  const bool augmented = cfg_.symmetry.use_data_augmentation;
  if (augmented) {
    require_symmetry();
    // the stored observations are normalized: mirror them through the normalizers' current statistics
    refresh_mirrors();
  }
  const bool parallel = !base::single(comm_);
  // room for this rank's largest share of a minibatch of this permutation
  auto reserve_shares = [&] {
    if (!parallel) return;
    int most = 0;
    for (int i = 0; i < M; ++i) most = std::max(most, storage_.local_count(i, M));
    reserve_minibatch(most);
  };
  reserve_shares();
  for (int epoch = 0; epoch < cfg_.num_learning_epochs; ++epoch) {
    if (cfg_.reshuffle_each_epoch && epoch > 0) storage_.shuffle(rng, M), reserve_shares();
    for (int i = 0; i < M; ++i) {
      storage_.gather(i, M, mb_, parts_);
      if (cfg_.normalize_advantage_per_mini_batch) {
        if (parallel) normalize_advantages(mb_.advantages.data(), mb_.originals, *comm_);
        else normalize_advantages(mb_.advantages.data(), mb_.originals);
      }
      if (augmented) augment(mb_);
      LossTerms terms = loss_and_grad(mb_);
      if (parallel) {
        // the one allreduce of the step: [gradient | surrogate, value, KL, mirror], added in rank order
        S* buf = reduce_buf_.data();
        const Eigen::Index np = g.size();
        std::copy(g.data(), g.data() + np, buf);
        buf[np] = S(terms.surrogate), buf[np + 1] = S(terms.value), buf[np + 2] = S(terms.kl), buf[np + 3] = S(terms.mirror);
        comm_->allreduce_sum(std::span<S>(reduce_buf_));
        std::copy(buf, buf + np, g.data());
        terms.surrogate = buf[np], terms.value = buf[np + 1], terms.kl = buf[np + 2], terms.mirror = buf[np + 3];
        terms.total = terms.surrogate + cfg_.value_loss_coef * terms.value - cfg_.entropy_coef * terms.entropy +
                      cfg_.symmetry.mirror_loss_coeff * terms.mirror;
      }
      // the lr of this step already follows this minibatch's KL (rsl_rl order)
      lr_ = adapt_learning_rate(cfg_, lr_, terms.kl);
      if (cfg_.clip_grad_per_network) {
        // actor with its std, then the critic
        st.grad_norm += clip_grad_norm(std::span<S>(g.data(), policy_.actor_size()),
                                       std::span<S>(g.data() + policy_.std_offset(), policy_.num_actions()),
                                       cfg_.max_grad_norm);
        clip_grad_norm(std::span<S>(g.data() + policy_.critic_offset(), policy_.critic_size()), std::span<S>(),
                       cfg_.max_grad_norm);
      } else {
        st.grad_norm += clip_grad_norm(std::span<S>(g.data(), g.size()), std::span<S>(), cfg_.max_grad_norm);
      }
      optimizer_.step(policy_.params().data(), g.data(), lr_);
      st.value_loss += terms.value;
      st.surrogate_loss += terms.surrogate;
      st.entropy += terms.entropy;
      st.kl += terms.kl;
      st.mirror_loss += terms.mirror;
      ++st.num_updates;
    }
  }
  const double k = 1.0 / st.num_updates;
  st.value_loss *= k;
  st.surrogate_loss *= k;
  st.entropy *= k;
  st.kl *= k;
  st.grad_norm *= k;
  st.mirror_loss *= k;
  st.learning_rate = lr_;
  st.mean_std = policy_.mean_std();
  storage_.clear();
  returns_ready_ = false;
  ++iteration_;
  return st;
}

template <class S>
const S* Ppo<S>::act_inference(const S* obs, int b) {
  if (b < 1 || b > max_batch())
    throw std::invalid_argument("rl::Ppo::act_inference: batch " + std::to_string(b) + " outside [1, " +
                                std::to_string(max_batch()) + "]");
  if (!obs_norm_) return policy_.act_inference(obs, b);
  obs_norm_->normalize(obs, b, infer_obs_.data());
  return policy_.act_inference(infer_obs_.data(), b);
}

template <class S>
std::string Ppo<S>::non_finite() const {
  auto first = [](const char* what, const S* x, Eigen::Index n) -> std::string {
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite(double(x[i]))) return std::string(what) + " " + std::to_string(i) + " = " + std::to_string(double(x[i]));
    return "";
  };
  const ActorCritic<S>& ac = policy_;
  std::string bad = first("actor parameter", ac.params().data() + ac.actor_offset(), ac.actor_size());
  if (bad.empty()) bad = first("critic parameter", ac.params().data() + ac.critic_offset(), ac.critic_size());
  if (bad.empty()) bad = first("action std", ac.std(), ac.num_actions());
  if (bad.empty()) bad = first("Adam first moment", optimizer_.m().data(), optimizer_.size());
  if (bad.empty()) bad = first("Adam second moment", optimizer_.v().data(), optimizer_.size());
  for (const auto* n : {&obs_norm_, &critic_obs_norm_}) {
    if (!bad.empty() || !n->has_value()) continue;
    bad = first(n == &obs_norm_ ? "observation normalizer mean" : "critic observation normalizer mean", (*n)->mean().data(),
                (*n)->mean().size());
    if (bad.empty())
      bad = first(n == &obs_norm_ ? "observation normalizer variance" : "critic observation normalizer variance",
                  (*n)->var().data(), (*n)->var().size());
  }
  if (bad.empty() && !std::isfinite(lr_)) bad = "learning rate = " + std::to_string(lr_);
  return bad;
}

template double clip_grad_norm(std::span<float>, std::span<float>, double);
template double clip_grad_norm(std::span<double>, std::span<double>, double);
template class Ppo<float>;
template class Ppo<double>;

}  // namespace rl
