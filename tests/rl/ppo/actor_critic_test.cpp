// Tests of rl/ppo/actor_critic: Gaussian log-prob, entropy, KL, sampling, std checks.
#include "rl/ppo/actor_critic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

TEST(Gaussian, LogProbEntropyKlClosedForm) {
  const double a[2] = {0.5, -1.0}, mu[2] = {0.0, -0.5}, s[2] = {1.0, 2.0};
  const double c = 0.5 * std::log(2 * std::numbers::pi);
  EXPECT_NEAR(rl::gaussian_log_prob(a, mu, s, 2), (-0.125 - c) + (-0.25 / 8 - std::log(2.0) - c), 1e-15);
  EXPECT_NEAR(rl::gaussian_entropy(s, 2), 2 * (0.5 + c) + std::log(2.0), 1e-15);
  // KL(N(0,1) || N(1,2)) = log 2 + (1 + 1) / 8 - 0.5 (up to rsl_rl's + 1e-5 inside the log)
  const double m0[1] = {0}, s0[1] = {1}, m1[1] = {1}, s1[1] = {2};
  EXPECT_NEAR(rl::gaussian_kl(m0, s0, m1, s1, 1), std::log(2.0 + 1e-5) + 0.25 - 0.5, 1e-15);
  EXPECT_NEAR(rl::gaussian_kl(m0, s0, m0, s0, 1), std::log(1.0 + 1e-5), 1e-15);
}

TEST(ActorCritic, LayoutAndInitialStd) {
  rl::ActorCritic<float> ac(48, 48, 12, {128, 128, 128}, {128, 128, 128}, 1.0, 16);
  EXPECT_EQ(ac.params().size(), ac.actor_size() + ac.critic_size() + 12);
  EXPECT_EQ(ac.actor_size(), rl::Mlp<float>::param_count({48, 128, 128, 128, 12}));
  EXPECT_EQ(ac.critic_size(), rl::Mlp<float>::param_count({48, 128, 128, 128, 1}));
  for (int i = 0; i < 12; ++i) EXPECT_EQ(ac.std()[i], 1.0f);
  EXPECT_EQ(ac.num_actions(), 12);
  EXPECT_EQ(ac.critic().out_dim(), 1);
}

TEST(ActorCritic, SamplesAroundTheMeanWithTheStd) {
  const int b = 20000;
  rl::ActorCritic<double> ac(3, 3, 2, {8}, {8}, 1.0, b);
  rl::Rng rng(11);
  ac.init(rng);
  ac.std()[0] = 0.5;
  ac.std()[1] = 2.0;
  std::vector<double> obs(3 * b, 0.0), act(2 * b);
  for (int j = 0; j < b; ++j) obs[size_t(3 * j)] = 0.3;  // all samples see the same observation
  const double* mu = ac.act(obs.data(), b, rng, act.data());
  for (int i = 0; i < 2; ++i) {
    double m = 0, v = 0;
    for (int j = 0; j < b; ++j) m += act[size_t(2 * j + i)] - mu[2 * j + i];
    m /= b;
    for (int j = 0; j < b; ++j) v += std::pow(act[size_t(2 * j + i)] - mu[2 * j + i] - m, 2);
    v /= b - 1;
    const double s = ac.std()[i];
    EXPECT_NEAR(m, 0.0, 4 * s / std::sqrt(b));
    EXPECT_NEAR(std::sqrt(v), s, 0.03 * s);
  }
  // act_inference is the mean
  const double* mean = ac.act_inference(obs.data(), 1);
  EXPECT_EQ(mean[0], mu[0]);
}

TEST(ActorCritic, SameSeedSameActions) {
  rl::ActorCritic<float> a(4, 4, 3, {16}, {16}, 1.0, 8), b(4, 4, 3, {16}, {16}, 1.0, 8);
  rl::Rng ra(5), rb(5);
  a.init(ra);
  b.init(rb);
  std::vector<float> obs(32, 0.25f), xa(24), xb(24);
  a.act(obs.data(), 8, ra, xa.data());
  b.act(obs.data(), 8, rb, xb.data());
  EXPECT_EQ(xa, xb);
}

TEST(ActorCritic, RejectsNonPositiveStd) {
  rl::ActorCritic<float> ac(2, 2, 2, {4}, {4}, 1.0, 1);
  ac.std()[1] = -0.1f;
  std::vector<float> obs(2), act(2);
  rl::Rng rng(1);
  try {
    ac.act(obs.data(), 1, rng, act.data());
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("std[1]"), std::string::npos) << e.what();
  }
  ac.std()[1] = std::nanf("");
  EXPECT_THROW(ac.check_std(), std::runtime_error);
}

TEST(ActorCritic, ValueHasOneOutputPerSample) {
  rl::ActorCritic<double> ac(2, 5, 1, {4}, {6, 6}, 1.0, 3);
  rl::Rng rng(2);
  ac.init(rng);
  std::vector<double> c(15);
  for (double& x : c) x = rng.normal();
  const double* v = ac.evaluate(c.data(), 3);
  const double v1 = v[1];
  EXPECT_NEAR(ac.evaluate(c.data() + 5, 1)[0], v1, 1e-14);
}

}  // namespace
