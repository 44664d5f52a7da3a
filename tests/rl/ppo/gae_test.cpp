// Tests of rl/ppo/gae: a hand-computed case with a termination and a time-out.
#include "rl/ppo/gae.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

TEST(Gae, HandComputedWithTerminationAndTimeOut) {
  // T = 3, N = 2, gamma 0.9, lambda 0.8; time-major index t * N + n.
  // env 0: no episode end. env 1: terminated at t = 0, timed out at t = 2.
  const int T = 3, N = 2;
  const double gamma = 0.9, lam = 0.8;
  std::vector<double> r{1, 0.5, 2, -1, 3, 2};
  const std::vector<double> v{0.5, 1.0, 0.6, 0.2, 0.7, 0.4}, last{0.8, 0.3};
  const std::vector<double> done{0, 1, 0, 0, 0, 1}, time_out{0, 0, 0, 0, 0, 1};
  for (int t = 0; t < T; ++t) rl::bootstrap_time_outs(N, gamma, v.data() + t * N, time_out.data() + t * N, r.data() + t * N);
  // the time-out reward takes gamma V(s): 2 + 0.9 * 0.4
  EXPECT_NEAR(r[5], 2.36, 1e-15);
  EXPECT_EQ(r[1], 0.5);  // termination: no bootstrap
  std::vector<double> ret(6), adv(6);
  rl::compute_gae(T, N, gamma, lam, r.data(), done.data(), v.data(), last.data(), ret.data(), adv.data());
  // env 0: delta = [1.04, 2.03, 3.02]; A_2 = 3.02, A_1 = 2.03 + 0.72 * 3.02, A_0 = 1.04 + 0.72 A_1
  EXPECT_NEAR(ret[0], 4.567168, 1e-12);
  EXPECT_NEAR(ret[2], 4.8044, 1e-12);
  EXPECT_NEAR(ret[4], 3.72, 1e-12);
  // env 1: A_2 = 2.36 - 0.4 (cut), A_1 = -1 + 0.9 * 0.4 - 0.2 + 0.72 * 1.96, A_0 = 0.5 - 1.0 (cut)
  EXPECT_NEAR(ret[1], 0.5, 1e-12);
  EXPECT_NEAR(ret[3], 0.7712, 1e-12);
  EXPECT_NEAR(ret[5], 2.36, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(adv[size_t(i)], ret[size_t(i)] - v[size_t(i)], 1e-15);
  EXPECT_NEAR(adv[3], 0.5712, 1e-12);
}

TEST(Gae, LambdaOneIsTheDiscountedReturn) {
  const int T = 4, N = 1;
  const std::vector<float> r{1, 1, 1, 1}, d{0, 0, 0, 0}, v{0.3f, -0.2f, 0.5f, 0.1f}, last{2};
  std::vector<float> ret(4), adv(4);
  rl::compute_gae(T, N, 0.5f, 1.0f, r.data(), d.data(), v.data(), last.data(), ret.data(), adv.data());
  EXPECT_NEAR(ret[0], 1 + 0.5 + 0.25 + 0.125 + 0.0625 * 2, 1e-6);
}

TEST(Gae, NormalizeUsesTheUnbiasedStd) {
  std::vector<double> a{1, 2, 3, 4};
  rl::normalize_advantages(a.data(), 4);
  // mean 2.5, unbiased std sqrt(5/3)
  const double s = std::sqrt(5.0 / 3.0) + 1e-8;
  EXPECT_NEAR(a[0], -1.5 / s, 1e-12);
  EXPECT_NEAR(a[3], 1.5 / s, 1e-12);
  std::vector<double> one{1};
  EXPECT_THROW(rl::normalize_advantages(one.data(), 1), std::invalid_argument);
}

}  // namespace
