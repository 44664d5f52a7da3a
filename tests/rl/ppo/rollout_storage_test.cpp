// Tests of rl/ppo/rollout_storage: time-major layout, overflow, minibatch partition and gathering.
#include "rl/ppo/rollout_storage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace {

TEST(RolloutStorage, TimeMajorLayout) {
  rl::RolloutStorage<float> s(4, 3, 2, 0, 1);
  EXPECT_EQ(s.batch_size(), 12);
  EXPECT_FALSE(s.separate_critic_obs());
  EXPECT_EQ(s.num_critic_obs(), 2);
  // env 1 at step 2 is column 2 * 4 + 1
  float* step2 = rl::RolloutStorage<float>::at(s.observations, 2, 4);
  step2[1 * 2 + 1] = 7.0f;
  EXPECT_EQ(s.observations(1, 9), 7.0f);
}

TEST(RolloutStorage, OverflowThrows) {
  rl::RolloutStorage<float> s(2, 2, 1, 0, 1);
  s.add_step();
  s.add_step();
  EXPECT_TRUE(s.full());
  EXPECT_THROW(s.add_step(), std::logic_error);
  s.clear();
  EXPECT_EQ(s.step(), 0);
}

TEST(RolloutStorage, MinibatchesPartitionTheBatch) {
  const int N = 5, T = 4, M = 4;  // 20 samples, minibatches of 5
  rl::RolloutStorage<double> s(N, T, 2, 3, 2);
  for (int k = 0; k < N * T; ++k) {
    s.observations.col(k).setConstant(k);
    s.critic_observations.col(k).setConstant(100 + k);
    s.actions.col(k).setConstant(-k);
    s.mu.col(k).setConstant(2 * k);
    s.sigma.col(k).setConstant(3 * k);
    s.values[k] = 0.5 * k;
    s.returns[k] = 0.25 * k;
    s.advantages[k] = 4 * k;
    s.log_probs[k] = -0.1 * k;
  }
  rl::Rng rng(9);
  s.shuffle(rng, M);
  rl::Minibatch<double> mb = s.make_minibatch(M);
  EXPECT_EQ(mb.size, 5);
  std::vector<int> seen;
  for (int i = 0; i < M; ++i) {
    s.gather(i, M, mb);
    for (int j = 0; j < mb.size; ++j) {
      const int k = int(mb.obs(0, j));
      seen.push_back(k);
      EXPECT_EQ(mb.critic_obs(2, j), 100 + k);
      EXPECT_EQ(mb.actions(1, j), -k);
      EXPECT_EQ(mb.old_mu(0, j), 2 * k);
      EXPECT_EQ(mb.old_sigma(1, j), 3 * k);
      EXPECT_EQ(mb.old_values[j], 0.5 * k);
      EXPECT_EQ(mb.returns[j], 0.25 * k);
      EXPECT_EQ(mb.advantages[j], 4 * k);
      EXPECT_EQ(mb.old_log_prob[j], -0.1 * k);
    }
  }
  std::vector<int> sorted = seen;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < N * T; ++k) EXPECT_EQ(sorted[size_t(k)], k);
  // shuffled: not the identity order
  bool identity = true;
  for (int k = 0; k < N * T; ++k) identity = identity && seen[size_t(k)] == k;
  EXPECT_FALSE(identity);
}

TEST(RolloutStorage, RemainderIsLeftOutAsRslRl) {
  // 3 x 3 = 9 samples, 2 minibatches of 4: randperm(8), sample 8 never used
  rl::RolloutStorage<float> s(3, 3, 1, 0, 1);
  rl::Rng rng(1);
  for (int rep = 0; rep < 20; ++rep) {
    s.shuffle(rng, 2);
    for (int i = 0; i < 8; ++i) EXPECT_LT(s.indices()[size_t(i)], 8);
  }
  EXPECT_THROW(s.make_minibatch(10), std::invalid_argument);
}

TEST(RolloutStorage, SameSeedSameMinibatches) {
  rl::RolloutStorage<float> a(8, 3, 1, 0, 1), b(8, 3, 1, 0, 1);
  rl::Rng ra(3), rb(3);
  a.shuffle(ra, 4);
  b.shuffle(rb, 4);
  EXPECT_EQ(a.indices(), b.indices());
}

}  // namespace
