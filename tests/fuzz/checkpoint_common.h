// The small PPO whose checkpoints the checkpoint harness loads, and the harness's input layout.
#pragma once
#include <cstdint>
#include <memory>

#include "rl/ppo/checkpoint.h"
#include "rl/ppo/ppo.h"

namespace fuzz {

// the input: one control byte, then the checkpoint's bytes. Control bit 0: load into Ppo<double>
// (else Ppo<float>); bit 1: recompute the checksums of the header and of every section whose bounds
// fit, so that mutations reach the sections' contents.
inline constexpr uint8_t kDouble = 1, kFixChecksums = 2;

// observation normalization on, a separate critic observation: every section of the format present
template <class S>
std::unique_ptr<rl::Ppo<S>> small_ppo() {
  rl::PpoConfig c;
  c.actor_hidden = {4};
  c.critic_hidden = {3};
  c.num_steps_per_env = 2;
  c.num_mini_batches = 1;
  c.num_chunks = 1;
  c.empirical_normalization = true;
  c.num_threads = 1;
  return std::make_unique<rl::Ppo<S>>(c, /*num_envs=*/2, /*num_obs=*/3, /*num_critic_obs=*/2, /*num_actions=*/2);
}

}  // namespace fuzz
