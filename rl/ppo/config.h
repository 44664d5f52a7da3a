// Every hyper-parameter of PPO, defaults = SPEC section 7 (rsl_rl's ANYmal D settings).
#pragma once
#include <cstdint>
#include <vector>

namespace rl {

enum class LrSchedule { Fixed, Adaptive };

// the library behind the MLPs' products: Eigen (the reference) or oneDNN's matmul (float only)
enum class Backend { Eigen, Onednn };

struct PpoConfig {
  // networks: hidden layer widths, ELU between layers; [512, 256, 128] rough, [128, 128, 128] flat
  std::vector<int> actor_hidden{512, 256, 128};
  std::vector<int> critic_hidden{512, 256, 128};
  double init_noise_std = 1.0;  // initial value of the learned state-independent std ("scalar" type)

  // rollout
  int num_steps_per_env = 24;  // T of the time-major [T, N, dim] storage
  double gamma = 0.99;         // discount
  double lam = 0.95;           // GAE lambda

  // update
  int num_learning_epochs = 5;
  int num_mini_batches = 4;
  double clip_param = 0.2;         // surrogate ratio clip and value clip
  bool use_clipped_value_loss = true;
  double value_loss_coef = 1.0;
  double entropy_coef = 0.005;
  double max_grad_norm = 1.0;
  bool clip_grad_per_network = false;  // false: one global norm over actor, critic and std (rsl_rl 2.x);
                                       // true: actor (+ std) and critic clipped apart (rsl_rl >= 4)
  bool normalize_advantage_per_mini_batch = false;  // false: over the whole batch (rsl_rl default)
  bool reshuffle_each_epoch = false;  // false: one permutation per update, reused by every epoch (rsl_rl)

  // Adam (PyTorch semantics) and the learning-rate schedule
  double learning_rate = 1e-3;
  LrSchedule schedule = LrSchedule::Adaptive;
  double desired_kl = 0.01;   // adaptive: lr / factor if KL > 2 desired, lr * factor if KL < desired / 2
  double lr_factor = 1.5;
  double lr_min = 1e-5;
  double lr_max = 1e-2;
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double adam_eps = 1e-8;

  // empirical observation normalization (rsl_rl EmpiricalNormalization), off by default as in rsl_rl
  bool empirical_normalization = false;
  double normalizer_eps = 1e-2;           // (x - mean) / (std + eps)
  int64_t normalizer_until = 100000000;   // stop updating after this many samples (rsl_rl runner: 1e8)

  // mirror symmetry (rsl_rl's symmetry_cfg; the maps come from the task through Ppo::set_symmetry):
  // use_data_augmentation: every minibatch gets the mirror of each sample (twice the samples per
  // gradient step, the same advantages, returns and old log-probabilities; the KL of the lr schedule
  // over the original half, as rsl_rl); use_mirror_loss (needs the augmentation here): adds
  // mirror_loss_coeff * mean |mu(M s) - M mu(s)|^2 with mu(s) held fixed
  struct Symmetry {
    bool use_data_augmentation = false;
    bool use_mirror_loss = false;
    double mirror_loss_coeff = 0.0;
  } symmetry;

  // the chunks every minibatch, rollout step and inference batch is cut into; each chunk's products and
  // sums are its own and the chunks' sums are added in chunk order, so the results depend on num_chunks
  // alone, never on num_threads
  int num_chunks = 8;
  Backend backend = Backend::Eigen;
  // the threads of the caller's pool that run the chunks: 1 the caller alone, 0 every pool thread.
  // 1: faster in wall-clock time on this (shared, oversubscribed) machine; see herd_bench_ppo
  int num_threads = 1;
};

// throws std::invalid_argument naming the key and its value when a field is out of range
void validate(const PpoConfig& cfg);

}  // namespace rl
