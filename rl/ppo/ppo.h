// PPO (Schulman et al. 2017) with rsl_rl's behaviour: act, process_env_step, compute_returns, update.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/comm.h"
#include "rl/ppo/actor_critic.h"
#include "rl/ppo/adam.h"
#include "rl/ppo/config.h"
#include "rl/ppo/normalizer.h"
#include "rl/ppo/rng.h"
#include "rl/ppo/rollout_storage.h"
#include "rl/ppo/symmetry.h"

namespace rl {

// what one update did: losses are means over the num_epochs x num_mini_batches gradient steps
struct PpoStats {
  double value_loss = 0;
  double surrogate_loss = 0;
  double entropy = 0;
  double kl = 0;              // mean over the steps of the minibatch KL(old || current), before each step
  double learning_rate = 0;   // after the update
  double mean_std = 0;        // mean action std after the update
  double grad_norm = 0;       // mean total gradient norm before clipping
  double mirror_loss = 0;     // mean symmetry (mirror) loss, 0 without ppo.symmetry.use_mirror_loss
  int num_updates = 0;
};

// the loss of one minibatch: total = surrogate + value_coef * value - entropy_coef * entropy
//   (+ mirror_loss_coeff * mirror with the mirror loss)
struct LossTerms {
  double surrogate = 0, value = 0, entropy = 0, kl = 0, mirror = 0, total = 0;
};

// the adaptive schedule of rsl_rl: lr / f if kl > 2 kl*, lr * f if 0 < kl < kl* / 2, within [lr_min, lr_max];
// with LrSchedule::Fixed the lr is returned unchanged
double adapt_learning_rate(const PpoConfig& cfg, double lr, double kl);

// torch.nn.utils.clip_grad_norm_ over the union of a and b: g *= max_norm / (|g| + 1e-6) when that
// is < 1; returns |g| before clipping
template <class S>
double clip_grad_norm(std::span<S> a, std::span<S> b, double max_norm);

// Buffers are column-major with one column per env: obs is num_obs x num_envs (env n at
// obs + n * num_obs). dones / time_outs are 0/1 bytes; dones = 1 when the episode ended at this
// step for any reason, time_outs = 1 when it ended by a time limit (then dones must be 1 too).
template <class S>
class Ppo {
 public:
  // num_critic_obs = 0: the critic sees the actor's observations. The work of act, update and
  // act_inference is cut into cfg.num_chunks chunks run by cfg.num_threads threads of pool (0: all),
  // which must outlive the Ppo; results depend on the chunk count, not on the threads
  Ppo(const PpoConfig& cfg, int num_envs, int num_obs, int num_critic_obs, int num_actions, base::ThreadPool& pool);
  // as above on a pool of its own with max(1, cfg.num_threads) threads (tests, small tools)
  Ppo(const PpoConfig& cfg, int num_envs, int num_obs, int num_critic_obs, int num_actions);
  Ppo(const Ppo&) = delete;
  Ppo& operator=(const Ppo&) = delete;

  // PyTorch default initialization of the networks
  void init(Rng& rng);

  // data parallel over comm's ranks, this Ppo holding envs rank * N .. rank * N + N - 1 of ranks x N
  // (N = num_envs): every rank walks the whole action-noise stream and takes its envs' draws; the
  // normalizer merges every rank's batch; the advantages are normalized over all ranks; the
  // minibatches are those of the whole batch (the same rng on every rank), each rank taking its
  // samples; each gradient step adds the ranks' gradients and loss sums in rank order (one
  // allreduce) before the clip and Adam, so every rank takes the same step as one process with
  // ranks x N envs. Call before the first act; comm must outlive the Ppo; one rank changes nothing
  void set_comm(base::Comm& comm);
  base::Comm* comm() const { return comm_; }

  // sample actions for the current observations and record the step's obs, action, value,
  // log-prob, mu, sigma; critic_obs may be nullptr when num_critic_obs = 0; returns the actions
  // (num_actions x num_envs), valid until the next act
  const S* act(const S* obs, const S* critic_obs, Rng& rng);
  // record the env's answer to the last act (rewards, dones, time-outs; time_outs may be nullptr)
  void process_env_step(const S* rewards, const uint8_t* dones, const uint8_t* time_outs);
  // after num_steps_per_env steps: V of the observations after the last step, then GAE
  void compute_returns(const S* last_critic_obs);
  // num_epochs x num_mini_batches gradient steps on the collected batch, then clears the storage
  PpoStats update(Rng& rng);

  // the deterministic policy (mean action) on b <= max_batch() observations, normalizer not updated
  const S* act_inference(const S* obs, int b);

  // the task's mirror maps (needed by cfg.symmetry); throws std::invalid_argument on a map that
  // does not fit the observation / action sizes or is not a mirror
  void set_symmetry(const Symmetry& sym);
  bool has_symmetry() const { return has_symmetry_; }
  // fills columns originals .. 2 originals - 1 of mb with the mirrors of the originals: mirrored
  // (normalized) observations and actions; the same old log-prob, value, return and advantage (rsl_rl)
  void augment(Minibatch<S>& mb);

  // loss of one minibatch and its gradient into policy().grads() (set to zero first); the KL is
  // over the mb.originals first samples, the other terms over all mb.size
  LossTerms loss_and_grad(const Minibatch<S>& mb);

  const PpoConfig& config() const { return cfg_; }
  const Parts& parts() const { return parts_; }
  int num_envs() const { return num_envs_; }
  int max_batch() const { return policy_.max_batch(); }
  ActorCritic<S>& policy() { return policy_; }
  const ActorCritic<S>& policy() const { return policy_; }
  Adam<S>& optimizer() { return optimizer_; }
  const Adam<S>& optimizer() const { return optimizer_; }
  RolloutStorage<S>& storage() { return storage_; }
  const RolloutStorage<S>& storage() const { return storage_; }
  bool separate_critic_obs() const { return storage_.separate_critic_obs(); }
  // empty unless cfg.empirical_normalization; the critic one only with separate critic observations
  std::optional<EmpiricalNormalizer<S>>& obs_normalizer() { return obs_norm_; }
  std::optional<EmpiricalNormalizer<S>>& critic_obs_normalizer() { return critic_obs_norm_; }
  const std::optional<EmpiricalNormalizer<S>>& obs_normalizer() const { return obs_norm_; }
  const std::optional<EmpiricalNormalizer<S>>& critic_obs_normalizer() const { return critic_obs_norm_; }
  double learning_rate() const { return lr_; }
  void set_learning_rate(double lr) { lr_ = lr; }
  // the first parameter, Adam moment or normalizer statistic that is not finite, e.g. "critic
  // parameter 17 = nan"; empty when every one is
  std::string non_finite() const;
  // completed updates (PPO iterations)
  int64_t iteration() const { return iteration_; }
  void set_iteration(int64_t it) { iteration_ = it; }

 private:
  Ppo(const PpoConfig& cfg, int num_envs, int num_obs, int num_critic_obs, int num_actions, base::ThreadPool* pool);
  void check_finite(const S* x, int rows, const char* what) const;
  // throws std::logic_error when cfg.symmetry is on and set_symmetry was not called
  void require_symmetry() const;
  // the mirrors of the stored (normalized) observations from the normalizers' current statistics
  void refresh_mirrors();

  // room for minibatches of up to b local columns
  void reserve_minibatch(int b);

  PpoConfig cfg_;
  int num_envs_;
  base::Comm* comm_ = nullptr;      // null or one rank: the single-process path
  std::vector<S> reduce_buf_;       // the allreduce's flat buffer: gradient, then 4 loss sums
  std::unique_ptr<base::ThreadPool> own_pool_;  // without a given pool
  Parts parts_;
  ActorCritic<S> policy_;
  Adam<S> optimizer_;
  RolloutStorage<S> storage_;
  std::optional<EmpiricalNormalizer<S>> obs_norm_, critic_obs_norm_;
  Minibatch<S> mb_;
  double lr_;
  int64_t iteration_ = 0;
  bool returns_ready_ = false;
  Symmetry sym_;
  bool has_symmetry_ = false;
  NormalizedMirror<S> obs_mirror_, critic_obs_mirror_;  // set at each update from the normalizers
  // scratch, sized once
  MatX<S> infer_obs_;       // num_obs x max_batch (act_inference)
  MatX<S> last_critic_obs_; // num_critic_obs x num_envs (compute_returns)
  MatX<S> d_mu_;            // num_actions x minibatch
  VecX<S> d_value_;         // minibatch
  VecX<double> d_sigma_;    // num_actions
  MatX<double> part_sums_;  // (3 + num_actions) x chunks: each chunk's loss sums
};

extern template class Ppo<float>;
extern template class Ppo<double>;

}  // namespace rl
