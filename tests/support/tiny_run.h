// A tiny training run for the runner's tests: 4 envs, one iteration of 4 steps, networks of 8 units.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "rl/runner/train_loop.h"

namespace test_support {

// trains it under logs (emptied first) and returns its run folder; extra: more overrides
inline std::string train_tiny_run(const std::string& logs, const std::vector<std::string>& extra = {}) {
  std::filesystem::remove_all(logs);
  std::vector<std::string> ov = {"num_envs=4",           "num_threads=1",           "max_iterations=1",
                                 "env.episode_length_s=0.2", "ppo.num_steps_per_env=4", "ppo.num_mini_batches=1",
                                 "ppo.num_learning_epochs=1", "ppo.actor_hidden=[8]", "ppo.critic_hidden=[8]"};
  ov.insert(ov.end(), extra.begin(), extra.end());
  rl::TrainOptions opt;
  opt.cfg = rl::parse_train_config("", "tiny", ov);
  opt.logs_root = logs;
  return rl::train(opt);
}

}  // namespace test_support
