// PPO's symmetry terms (rsl_rl's symmetry_cfg): the augmented minibatch holds the mirrors of its
// samples, its loss is the loss of that explicit batch (KL over the originals), the mirror loss's
// gradient against finite differences, and the errors of a missing or wrong map.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "rl/ppo/ppo.h"

namespace {

constexpr int kN = 4, kObs = 3, kAct = 2, kCritic = 4;

// obs: swap 0 and 1, flip 2; critic obs: swap 2 and 3 with a flip; actions: swap with a flip
rl::Symmetry maps(bool critic) {
  rl::Symmetry s;
  s.obs = {{1, 0, 2}, {1, 1, -1}};
  if (critic) s.critic_obs = {{0, 1, 3, 2}, {1, -1, -1, -1}};
  s.actions = {{1, 0}, {-1, -1}};
  return s;
}

rl::PpoConfig config(bool augment, double mirror_coeff) {
  rl::PpoConfig c;
  c.actor_hidden = {6, 5};
  c.critic_hidden = {7};
  c.num_steps_per_env = 3;
  c.num_mini_batches = 2;
  c.entropy_coef = 0.05;
  c.num_threads = 1;
  c.symmetry.use_data_augmentation = augment;
  c.symmetry.use_mirror_loss = mirror_coeff > 0;
  c.symmetry.mirror_loss_coeff = mirror_coeff;
  return c;
}

// three steps of random data, returns computed, the policy moved off the collecting one
void collect(rl::Ppo<double>& ppo, bool critic, uint64_t seed) {
  rl::Rng rng(seed);
  ppo.init(rng);
  std::vector<double> obs(kObs * kN), cobs(kCritic * kN), rew(kN);
  std::vector<uint8_t> done(kN, 0);
  for (int t = 0; t < 3; ++t) {
    for (double& x : obs) x = rng.normal();
    for (double& x : cobs) x = rng.normal();
    ppo.act(obs.data(), critic ? cobs.data() : nullptr, rng);
    for (double& r : rew) r = 3 * rng.normal();
    ppo.process_env_step(rew.data(), done.data(), nullptr);
  }
  ppo.compute_returns(critic ? cobs.data() : obs.data());
  rl::VecX<double>& p = ppo.policy().params();
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += 0.2 * rng.normal();
  ppo.storage().shuffle(rng, 2);
}

void expect_mirrored(const rl::SignedPermutation& m, const rl::MatX<double>& x, int j, int k) {
  for (int i = 0; i < m.size(); ++i) EXPECT_EQ(x(i, k), m.sign[size_t(i)] * x(m.perm[size_t(i)], j)) << "row " << i;
}

class PpoSymmetry : public ::testing::TestWithParam<bool> {};

TEST_P(PpoSymmetry, AugmentedMinibatchHoldsTheMirrors) {
  const bool critic = GetParam();
  rl::Ppo<double> ppo(config(true, 0), kN, kObs, critic ? kCritic : 0, kAct);
  ppo.set_symmetry(maps(critic));
  collect(ppo, critic, 7);
  rl::Minibatch<double> mb = ppo.storage().make_minibatch(2, 2);
  ASSERT_EQ(mb.originals, 6);
  ASSERT_EQ(mb.size, 12);
  ppo.storage().gather(1, 2, mb);
  ppo.augment(mb);
  for (int j = 0; j < 6; ++j) {
    const int k = 6 + j;
    expect_mirrored(maps(critic).obs, mb.obs, j, k);
    if (critic) expect_mirrored(maps(critic).critic_obs, mb.critic_obs, j, k);
    expect_mirrored(maps(critic).actions, mb.actions, j, k);
    expect_mirrored(maps(critic).actions, mb.old_mu, j, k);
    EXPECT_EQ(mb.old_sigma(0, k), mb.old_sigma(1, j));
    EXPECT_EQ(mb.old_log_prob[k], mb.old_log_prob[j]);
    EXPECT_EQ(mb.old_values[k], mb.old_values[j]);
    EXPECT_EQ(mb.returns[k], mb.returns[j]);
    EXPECT_EQ(mb.advantages[k], mb.advantages[j]);
  }
}

TEST_P(PpoSymmetry, AugmentedLossIsTheLossOfTheExplicitBatch) {
  const bool critic = GetParam();
  rl::Ppo<double> aug(config(true, 0), kN, kObs, critic ? kCritic : 0, kAct);
  aug.set_symmetry(maps(critic));
  collect(aug, critic, 11);
  rl::Minibatch<double> mb = aug.storage().make_minibatch(2, 2);
  aug.storage().gather(0, 2, mb);
  aug.augment(mb);
  const rl::LossTerms la = aug.loss_and_grad(mb);
  const rl::VecX<double> ga = aug.policy().grads();

  // the same parameters without symmetry, on the 12 samples as one plain minibatch
  rl::PpoConfig c = config(false, 0);
  c.num_mini_batches = 1;
  rl::Ppo<double> plain(c, kN, kObs, critic ? kCritic : 0, kAct);
  plain.policy().params() = aug.policy().params();
  rl::Minibatch<double> all = mb;
  all.originals = all.size;
  const rl::LossTerms lp = plain.loss_and_grad(all);
  EXPECT_NEAR(la.surrogate, lp.surrogate, 1e-12);
  EXPECT_NEAR(la.value, lp.value, 1e-12);
  EXPECT_NEAR(la.entropy, lp.entropy, 1e-12);
  EXPECT_NEAR((ga - plain.policy().grads()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  // the KL of the lr schedule is over the original half (rsl_rl)
  const double* mu = plain.policy().actor().forward(mb.obs.data(), mb.size);
  double kl = 0;
  for (int j = 0; j < 6; ++j)
    kl += rl::gaussian_kl(mb.old_mu.col(j).data(), mb.old_sigma.col(j).data(), mu + kAct * j, plain.policy().std(), kAct);
  EXPECT_NEAR(la.kl, kl / 6, 1e-12);
  EXPECT_EQ(la.mirror, 0.0);
}

TEST_P(PpoSymmetry, MirrorLossGradientMatchesFiniteDifferences) {
  const bool critic = GetParam();
  const double coeff = 0.7;
  rl::Ppo<double> with(config(true, coeff), kN, kObs, critic ? kCritic : 0, kAct);
  rl::Ppo<double> without(config(true, 0), kN, kObs, critic ? kCritic : 0, kAct);
  with.set_symmetry(maps(critic));
  without.set_symmetry(maps(critic));
  collect(with, critic, 13);
  collect(without, critic, 13);
  ASSERT_EQ(with.policy().params(), without.policy().params());
  rl::Minibatch<double> mb = with.storage().make_minibatch(2, 2);
  with.storage().gather(0, 2, mb);
  with.augment(mb);
  const rl::LossTerms l = with.loss_and_grad(mb);
  without.loss_and_grad(mb);
  const rl::VecX<double> g_mirror = with.policy().grads() - without.policy().grads();

  // L(theta) = coeff mean_{j, i} (mu_theta(M s_j)_i - t_ji)^2 with t = M mu_theta0(s_j) held fixed
  rl::Mlp<double>& actor = with.policy().actor();
  const rl::SignedPermutation& am = maps(critic).actions;
  std::vector<double> target(6 * kAct);
  const double* mu0 = actor.forward(mb.obs.data(), 6);
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < kAct; ++i) target[size_t(kAct * j + i)] = am.sign[size_t(i)] * mu0[kAct * j + am.perm[size_t(i)]];
  auto loss = [&] {
    const double* mu = actor.forward(mb.obs.col(6).data(), 6);
    double s = 0;
    for (int k = 0; k < 6 * kAct; ++k) s += (mu[k] - target[size_t(k)]) * (mu[k] - target[size_t(k)]);
    return coeff * s / (6 * kAct);
  };
  EXPECT_NEAR(coeff * l.mirror, loss(), 1e-12);
  EXPECT_GT(l.mirror, 1e-4);
  rl::VecX<double>& p = with.policy().params();
  const double h = 1e-6;
  double worst = 0, largest = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double p0 = p[i];
    p[i] = p0 + h;
    const double lp = loss();
    p[i] = p0 - h;
    const double lm = loss();
    p[i] = p0;
    const double fd = (lp - lm) / (2 * h);
    worst = std::max(worst, std::abs(fd - g_mirror[i]));
    largest = std::max(largest, std::abs(fd));
  }
  EXPECT_GT(largest, 1e-3);
  EXPECT_LT(worst, 1e-7 * std::max(1.0, largest)) << "largest gradient " << largest;
}

INSTANTIATE_TEST_SUITE_P(CriticObs, PpoSymmetry, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Separate" : "Shared"; });

TEST(PpoSymmetryInput, MissingOrWrongMapsAreErrors) {
  rl::Ppo<double> ppo(config(true, 0), kN, kObs, 0, kAct);
  collect(ppo, false, 17);
  rl::Rng rng(1);
  EXPECT_THROW(ppo.update(rng), std::logic_error);  // no maps
  rl::Symmetry s = maps(false);
  s.obs = {{1, 0}, {1, 1}};
  EXPECT_THROW(ppo.set_symmetry(s), std::invalid_argument);  // 2 entries for 3 observations
  s = maps(true);
  EXPECT_THROW(ppo.set_symmetry(s), std::invalid_argument);  // a critic map, but the critic shares obs
  s = maps(false);
  s.actions = {{0, 1}, {1, 2}};
  EXPECT_THROW(ppo.set_symmetry(s), std::invalid_argument);  // a sign of 2
  ppo.set_symmetry(maps(false));
  EXPECT_NO_THROW(ppo.update(rng));
  rl::PpoConfig c = config(false, 0.5);  // the mirror loss without the augmentation
  try {
    rl::validate(c);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("symmetry.use_mirror_loss"), std::string::npos) << e.what();
  }
}

}  // namespace
