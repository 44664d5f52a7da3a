// Tests of rl/ppo/adam: two steps computed by hand (PyTorch's formulas).
#include "rl/ppo/adam.h"

#include <gtest/gtest.h>

namespace {

TEST(Adam, TwoStepsByHand) {
  // step 1 (lr 0.1): m = 0.1 g, v = 0.001 g^2, step size lr / 0.1, denom sqrt(v / 0.001) + eps = |g| + eps
  //   -> p = p - 0.1 sign(g) (up to eps): [0.9, -1.9]
  // step 2 (lr 0.01, g = [0.1, 0.2]): m = [0.055, -0.07], v = [0.00025975, 0.001039],
  //   p -= 0.01 / 0.19 * m / (sqrt(v / 0.001999) + 1e-8)
  rl::Adam<double> adam(2);
  double p[2] = {1.0, -2.0};
  const double g1[2] = {0.5, -1.0}, g2[2] = {0.1, 0.2};
  adam.step(p, g1, 0.1);
  EXPECT_NEAR(p[0], 0.900000002, 1e-15);
  EXPECT_NEAR(p[1], -1.900000001, 1e-15);
  adam.step(p, g2, 0.01);
  EXPECT_NEAR(adam.m()[0], 0.055, 1e-15);
  EXPECT_NEAR(adam.v()[1], 0.001039, 1e-15);
  EXPECT_NEAR(p[0], 0.8919695924384652, 1e-14);
  EXPECT_NEAR(p[1], -1.8948897402990494, 1e-14);
  EXPECT_EQ(adam.step_count(), 2);

  // float follows the same formulas
  rl::Adam<float> af(2);
  float q[2] = {1.0f, -2.0f};
  const float f1[2] = {0.5f, -1.0f}, f2[2] = {0.1f, 0.2f};
  af.step(q, f1, 0.1);
  af.step(q, f2, 0.01);
  EXPECT_NEAR(q[0], 0.8919695924384652, 2e-6);
  EXPECT_NEAR(q[1], -1.8948897402990494, 2e-6);
}

TEST(Adam, ZeroGradientLeavesParams) {
  rl::Adam<float> adam(3);
  float p[3] = {1, 2, 3};
  const float g[3] = {0, 0, 0};
  adam.step(p, g, 1e-3);
  EXPECT_EQ(p[0], 1.0f);
  EXPECT_EQ(p[2], 3.0f);
}

TEST(Adam, SetStateRestoresAndChecksSizes) {
  // a: two steps; c: one step, then its state moves into a fresh b, which takes the second step
  const double g[2] = {0.3, -0.7};
  rl::Adam<double> a(2), b(2), c(2);
  double pa[2] = {1, 1}, pc[2] = {1, 1};
  a.step(pa, g, 0.01);
  a.step(pa, g, 0.01);
  c.step(pc, g, 0.01);
  b.set_state(c.step_count(), c.m(), c.v());
  b.step(pc, g, 0.01);
  EXPECT_EQ(pc[0], pa[0]);
  EXPECT_EQ(pc[1], pa[1]);
  EXPECT_THROW(b.set_state(1, rl::VecX<double>::Zero(3), rl::VecX<double>::Zero(3)), std::invalid_argument);
  EXPECT_THROW(b.set_state(-1, c.m(), c.v()), std::invalid_argument);
}

}  // namespace
