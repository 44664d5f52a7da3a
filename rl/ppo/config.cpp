// Range checks of PpoConfig: bad values are reported with their key, never silently replaced.
#include "rl/ppo/config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rl {

namespace {

[[noreturn]] void fail(const char* key, double value, const char* rule) {
  std::ostringstream s;
  s << "ppo config: " << key << " = " << value << " " << rule;
  throw std::invalid_argument(s.str());
}

void positive(const char* key, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(key, v, "must be a finite number > 0");
}

void non_negative(const char* key, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(key, v, "must be a finite number >= 0");
}

void unit_open(const char* key, double v) {
  if (!std::isfinite(v) || v < 0.0 || v >= 1.0) fail(key, v, "must lie in [0, 1)");
}

void widths(const char* key, const std::vector<int>& w) {
  if (w.empty()) fail(key, 0, "(number of hidden layers) must be >= 1");
  for (int x : w)
    if (x < 1) fail(key, x, "(a hidden width) must be >= 1");
}

}  // namespace

void validate(const PpoConfig& c) {
  widths("actor_hidden", c.actor_hidden);
  widths("critic_hidden", c.critic_hidden);
  positive("init_noise_std", c.init_noise_std);
  if (c.num_steps_per_env < 1) fail("num_steps_per_env", c.num_steps_per_env, "must be >= 1");
  if (!std::isfinite(c.gamma) || c.gamma < 0.0 || c.gamma > 1.0) fail("gamma", c.gamma, "must lie in [0, 1]");
  if (!std::isfinite(c.lam) || c.lam < 0.0 || c.lam > 1.0) fail("lam", c.lam, "must lie in [0, 1]");
  if (c.num_learning_epochs < 1) fail("num_learning_epochs", c.num_learning_epochs, "must be >= 1");
  if (c.num_mini_batches < 1) fail("num_mini_batches", c.num_mini_batches, "must be >= 1");
  positive("clip_param", c.clip_param);
  non_negative("value_loss_coef", c.value_loss_coef);
  non_negative("entropy_coef", c.entropy_coef);
  positive("max_grad_norm", c.max_grad_norm);
  positive("learning_rate", c.learning_rate);
  positive("desired_kl", c.desired_kl);
  if (!std::isfinite(c.lr_factor) || c.lr_factor <= 1.0) fail("lr_factor", c.lr_factor, "must be > 1");
  positive("lr_min", c.lr_min);
  positive("lr_max", c.lr_max);
  if (c.lr_min > c.lr_max) fail("lr_min", c.lr_min, "must be <= lr_max");
  unit_open("adam_beta1", c.adam_beta1);
  unit_open("adam_beta2", c.adam_beta2);
  positive("adam_eps", c.adam_eps);
  positive("normalizer_eps", c.normalizer_eps);
  if (c.normalizer_until < 0) fail("normalizer_until", double(c.normalizer_until), "must be >= 0");
  non_negative("symmetry.mirror_loss_coeff", c.symmetry.mirror_loss_coeff);
  if (c.symmetry.use_mirror_loss && !c.symmetry.use_data_augmentation)
    fail("symmetry.use_mirror_loss", 1, "needs symmetry.use_data_augmentation (the mirror loss reads the mirrored half)");
  if (c.num_chunks < 1) fail("num_chunks", c.num_chunks, "must be >= 1");
  if (c.num_threads < 0) fail("num_threads", c.num_threads, "must be >= 0 (0 = every thread of the pool)");
}

}  // namespace rl
