// Tests of rl/ppo/config: defaults are SPEC section 7; bad values name their key.
#include "rl/ppo/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

TEST(PpoConfig, DefaultsAreSpecSection7) {
  const rl::PpoConfig c;
  EXPECT_EQ(c.actor_hidden, (std::vector<int>{512, 256, 128}));
  EXPECT_EQ(c.critic_hidden, (std::vector<int>{512, 256, 128}));
  EXPECT_EQ(c.init_noise_std, 1.0);
  EXPECT_EQ(c.clip_param, 0.2);
  EXPECT_EQ(c.value_loss_coef, 1.0);
  EXPECT_TRUE(c.use_clipped_value_loss);
  EXPECT_EQ(c.entropy_coef, 0.005);
  EXPECT_EQ(c.num_learning_epochs, 5);
  EXPECT_EQ(c.num_mini_batches, 4);
  EXPECT_EQ(c.learning_rate, 1e-3);
  EXPECT_EQ(c.schedule, rl::LrSchedule::Adaptive);
  EXPECT_EQ(c.desired_kl, 0.01);
  EXPECT_EQ(c.lr_min, 1e-5);
  EXPECT_EQ(c.lr_max, 1e-2);
  EXPECT_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.lam, 0.95);
  EXPECT_EQ(c.max_grad_norm, 1.0);
  EXPECT_EQ(c.num_steps_per_env, 24);
  EXPECT_NO_THROW(rl::validate(c));
}

void expect_rejected(void (*edit)(rl::PpoConfig&), const std::string& key) {
  rl::PpoConfig c;
  edit(c);
  try {
    rl::validate(c);
    FAIL() << key << " accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(PpoConfig, RejectsBadValuesByName) {
  expect_rejected([](rl::PpoConfig& c) { c.clip_param = -0.2; }, "clip_param");
  expect_rejected([](rl::PpoConfig& c) { c.gamma = 1.5; }, "gamma");
  expect_rejected([](rl::PpoConfig& c) { c.learning_rate = std::nan(""); }, "learning_rate");
  expect_rejected([](rl::PpoConfig& c) { c.actor_hidden = {}; }, "actor_hidden");
  expect_rejected([](rl::PpoConfig& c) { c.critic_hidden = {64, 0}; }, "critic_hidden");
  expect_rejected([](rl::PpoConfig& c) { c.num_mini_batches = 0; }, "num_mini_batches");
  expect_rejected([](rl::PpoConfig& c) { c.lr_min = 0.1; }, "lr_min");
  expect_rejected([](rl::PpoConfig& c) { c.adam_beta2 = 1.0; }, "adam_beta2");
  expect_rejected([](rl::PpoConfig& c) { c.lr_factor = 1.0; }, "lr_factor");
  expect_rejected([](rl::PpoConfig& c) { c.num_threads = -1; }, "num_threads");
  expect_rejected([](rl::PpoConfig& c) { c.num_chunks = 0; }, "num_chunks");
}

}  // namespace
