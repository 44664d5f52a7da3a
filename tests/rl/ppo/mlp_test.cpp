// Tests of rl/ppo/mlp: forward by hand, backward against central finite differences (double).
#include "rl/ppo/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using rl::Mlp;

template <class S>
struct Net {
  std::vector<S> params, grads;
  Mlp<S> mlp;
  Net(const std::vector<int>& sizes, int max_batch)
      : params(size_t(Mlp<S>::param_count(sizes))), grads(params.size()),
        mlp(sizes, params.data(), grads.data(), max_batch) {}
};

TEST(Mlp, ParamCountAndLayout) {
  EXPECT_EQ(Mlp<float>::param_count({323, 512, 256, 128, 12}),
            512 * 324 + 256 * 513 + 128 * 257 + 12 * 129);
  EXPECT_EQ(Mlp<float>::param_count({3, 1}), 4);
}

TEST(Mlp, ForwardByHand) {
  // y = W2 elu(W1 x + b1) + b2 with one negative pre-activation
  Net<double> n({2, 2, 1}, 1);
  // W1 column-major: W1 = [[1, 2], [-3, 0.5]], b1 = [0.1, -0.2]; W2 = [[2, -1]], b2 = [0.3]
  const std::vector<double> p{1, -3, 2, 0.5, 0.1, -0.2, 2, -1, 0.3};
  std::copy(p.begin(), p.end(), n.params.begin());
  const double x[2] = {0.5, -0.25};
  const double z1 = 1 * 0.5 + 2 * -0.25 + 0.1;    // 0.1  -> 0.1
  const double z2 = -3 * 0.5 + 0.5 * -0.25 - 0.2;  // -1.825 -> exp(-1.825) - 1
  const double expected = 2 * z1 - (std::exp(z2) - 1) + 0.3;
  EXPECT_NEAR(n.mlp.forward(x, 1)[0], expected, 1e-15);
}

TEST(Mlp, InitIsPytorchDefault) {
  Net<float> n({100, 50, 4}, 1);
  rl::Rng rng(3);
  n.mlp.init_default(rng);
  // layer 1: W (50 x 100) and b in U(-0.1, 0.1); layer 2: U(-1/sqrt(50), 1/sqrt(50))
  const float b1 = 0.1f, b2 = float(1 / std::sqrt(50.0));
  float max1 = 0, max2 = 0;
  for (int i = 0; i < 50 * 101; ++i) max1 = std::max(max1, std::abs(n.params[size_t(i)]));
  for (size_t i = 50 * 101; i < n.params.size(); ++i) max2 = std::max(max2, std::abs(n.params[i]));
  EXPECT_LE(max1, b1);
  EXPECT_GT(max1, 0.99f * b1);
  EXPECT_LE(max2, b2);
  EXPECT_GT(max2, 0.9f * b2);
}

TEST(Mlp, BatchColumnsAreIndependent) {
  Net<float> n({4, 8, 8, 3}, 5);
  rl::Rng rng(1);
  n.mlp.init_default(rng);
  std::vector<float> x(4 * 5);
  for (float& v : x) v = float(rng.normal());
  const float* y = n.mlp.forward(x.data(), 5);
  std::vector<float> all(y, y + 15);
  for (int j = 0; j < 5; ++j) {
    const float* yj = n.mlp.forward(x.data() + 4 * j, 1);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(yj[i], all[size_t(3 * j + i)], 1e-6f);
  }
}

TEST(Mlp, BackwardMatchesFiniteDifferences) {
  // L = sum_ij c_ij y_ij, so dL/dy = c; checked for every parameter, in double
  const std::vector<int> sizes{5, 7, 6, 3};
  const int b = 4;
  Net<double> n(sizes, b);
  rl::Rng rng(7);
  n.mlp.init_default(rng);
  std::vector<double> x(5 * b), c(3 * b);
  for (double& v : x) v = 2 * rng.normal();
  for (double& v : c) v = rng.normal();
  auto loss = [&] {
    const double* y = n.mlp.forward(x.data(), b);
    double l = 0;
    for (int k = 0; k < 3 * b; ++k) l += c[size_t(k)] * y[k];
    return l;
  };
  loss();
  std::fill(n.grads.begin(), n.grads.end(), 0.0);
  n.mlp.backward(x.data(), c.data(), b);
  const double h = 1e-6;
  double worst = 0;
  for (size_t i = 0; i < n.params.size(); ++i) {
    const double p0 = n.params[i];
    n.params[i] = p0 + h;
    const double lp = loss();
    n.params[i] = p0 - h;
    const double lm = loss();
    n.params[i] = p0;
    const double fd = (lp - lm) / (2 * h);
    worst = std::max(worst, std::abs(fd - n.grads[i]) / std::max(1.0, std::abs(fd)));
  }
  EXPECT_LT(worst, 1e-7);
}

TEST(Mlp, BackwardAccumulates) {
  Net<double> n({3, 4, 2}, 2);
  rl::Rng rng(2);
  n.mlp.init_default(rng);
  const double x[6] = {0.1, -0.2, 0.3, 1.0, 0.5, -0.7}, d[4] = {1, -1, 0.5, 2};
  n.mlp.forward(x, 2);
  n.mlp.backward(x, d, 2);
  const std::vector<double> once = n.grads;
  n.mlp.backward(x, d, 2);
  for (size_t i = 0; i < once.size(); ++i) EXPECT_NEAR(n.grads[i], 2 * once[i], 1e-12);
}

TEST(Mlp, FloatAgreesWithDouble) {
  const std::vector<int> sizes{6, 16, 16, 2};
  Net<double> d(sizes, 3);
  Net<float> f(sizes, 3);
  rl::Rng rng(5);
  d.mlp.init_default(rng);
  for (size_t i = 0; i < d.params.size(); ++i) f.params[i] = float(d.params[i]);
  std::vector<double> xd(18);
  std::vector<float> xf(18);
  for (size_t i = 0; i < 18; ++i) xf[i] = float(xd[i] = rng.normal());
  const double* yd = d.mlp.forward(xd.data(), 3);
  const float* yf = f.mlp.forward(xf.data(), 3);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(yf[i], yd[i], 1e-5);
}

TEST(Mlp, RejectsBadSizes) {
  std::vector<float> p(100), g(100);
  EXPECT_THROW(Mlp<float>({3}, p.data(), g.data(), 1), std::invalid_argument);
  EXPECT_THROW(Mlp<float>({3, 0, 1}, p.data(), g.data(), 1), std::invalid_argument);
  Mlp<float> m({3, 2}, p.data(), g.data(), 2);
  float x[9] = {};
  EXPECT_THROW(m.forward(x, 3), std::invalid_argument);
  EXPECT_THROW(m.set_parts(rl::Parts{nullptr, 0}), std::invalid_argument);
}

}  // namespace
