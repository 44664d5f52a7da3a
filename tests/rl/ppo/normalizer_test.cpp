// Tests of rl/ppo/normalizer: running statistics equal the statistics of all samples seen.
#include "rl/ppo/normalizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

TEST(EmpiricalNormalizer, StartsAsIdentityUpToEps) {
  rl::EmpiricalNormalizer<double> n(2, 1e-2);
  EXPECT_EQ(n.count(), 0);
  const double x[2] = {3.0, -1.0};
  double y[2];
  n.normalize(x, 1, y);
  EXPECT_NEAR(y[0], 3.0 / 1.01, 1e-15);
  EXPECT_NEAR(y[1], -1.0 / 1.01, 1e-15);
}

TEST(EmpiricalNormalizer, MatchesTheBatchMeanAndVariance) {
  // three batches of different sizes; the result must be the population statistics of all 60
  const int d = 3;
  rl::Rng rng(4);
  std::vector<double> all;
  rl::EmpiricalNormalizer<double> n(d, 1e-2);
  for (int b : {7, 40, 13}) {
    std::vector<double> x(size_t(d * b));
    for (int j = 0; j < b; ++j)
      for (int i = 0; i < d; ++i) x[size_t(j * d + i)] = (i + 1) * rng.normal() + 5.0 * i;
    n.update(x.data(), b);
    all.insert(all.end(), x.begin(), x.end());
  }
  const int total = int(all.size()) / d;
  EXPECT_EQ(n.count(), total);
  for (int i = 0; i < d; ++i) {
    double m = 0, v = 0;
    for (int j = 0; j < total; ++j) m += all[size_t(j * d + i)];
    m /= total;
    for (int j = 0; j < total; ++j) v += std::pow(all[size_t(j * d + i)] - m, 2);
    v /= total;
    EXPECT_NEAR(n.mean()[i], m, 1e-12);
    EXPECT_NEAR(n.var()[i], v, 1e-12);
    EXPECT_NEAR(n.std()[i], std::sqrt(v), 1e-12);
  }
  const double x[3] = {1.0, 2.0, 3.0};
  double y[3];
  n.normalize(x, 1, y);
  for (int i = 0; i < d; ++i) EXPECT_NEAR(y[i], (x[i] - n.mean()[i]) / (n.std()[i] + 1e-2), 1e-15);
}

TEST(EmpiricalNormalizer, StopsLearningAtTheLimit) {
  rl::EmpiricalNormalizer<float> n(1, 1e-2, 10);
  std::vector<float> a(12, 1.0f), b(5, 100.0f);
  n.update(a.data(), 12);  // count 12 >= 10 afterwards
  const float m = n.mean()[0];
  n.update(b.data(), 5);
  EXPECT_EQ(n.count(), 12);
  EXPECT_EQ(n.mean()[0], m);
  EXPECT_NEAR(m, 1.0f, 1e-6f);
}

TEST(EmpiricalNormalizer, SetStateChecks) {
  rl::EmpiricalNormalizer<float> n(2);
  rl::VecX<float> m(2), v(2);
  m << 1, 2;
  v << 4, 9;
  n.set_state(5, m, v);
  EXPECT_EQ(n.std()[1], 3.0f);
  v[0] = -1;
  EXPECT_THROW(n.set_state(5, m, v), std::invalid_argument);
  EXPECT_THROW(n.set_state(5, rl::VecX<float>::Zero(3), rl::VecX<float>::Ones(3)), std::invalid_argument);
  EXPECT_THROW(rl::EmpiricalNormalizer<float>(0), std::invalid_argument);
}

}  // namespace
