#include "curriculum/strategy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

using namespace curriculum;

namespace {
// four tasks with R_0 = (1, 2, 3, 4) and R_1 = (2, 2, 1, 4.5): LP = (1, 0, -2, 0.5)
struct Fixture {
  TaskSpace space{experiment_a_config_half()};
  TaskStats reward{4, EstimatorConfig{EstimatorKind::Mean}};
  TaskStats gae{4, EstimatorConfig{EstimatorKind::Mean}};
  static TaskSpaceConfig experiment_a_config_half() {
    TaskSpaceConfig c;
    c.dims.push_back({"vx", DimKind::Continuous, {}, 0.0, 2.0, 4});
    return c;
  }
  Fixture() {
    const double r0[] = {1, 2, 3, 4}, r1[] = {2, 2, 1, 4.5}, g[] = {0.5, 1.0, 0.0, 2.0};
    for (int t = 0; t < 4; ++t) reward.add(t, r0[t]);
    reward.end_stage();
    for (int t = 0; t < 4; ++t) reward.add(t, r1[t]), gae.add(t, g[t]);
    reward.end_stage();
    gae.end_stage();
  }
};

std::vector<double> softmax(std::vector<double> s, double beta) {
  double z = 0.0;
  for (double& x : s) z += (x = std::exp(x / beta));
  for (double& x : s) x /= z;
  return s;
}

void expect_distribution(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << "task " << i;
  EXPECT_NEAR(std::accumulate(got.begin(), got.end(), 0.0), 1.0, 1e-12);
}

StrategyConfig cfg(StrategyKind kind, double beta, double floor) {
  StrategyConfig c;
  c.kind = kind;
  c.beta = beta;
  c.floor = floor;
  return c;
}
}  // namespace

// LP-ACRL: softmax(LP / beta), LP = (1, 0, -2, 0.5); with a floor mixed with uniform
TEST(Strategy, LpAcrlHandComputed) {
  Fixture f;
  std::vector<double> c;
  compute_distribution(cfg(StrategyKind::LpAcrl, 0.5, 0.0), f.space, f.reward, f.gae, 10, c);
  // e^{2}, e^{0}, e^{-4}, e^{1} over their sum
  const double z = std::exp(2.0) + 1.0 + std::exp(-4.0) + std::exp(1.0);
  expect_distribution(c, {std::exp(2.0) / z, 1.0 / z, std::exp(-4.0) / z, std::exp(1.0) / z});
  compute_distribution(cfg(StrategyKind::LpAcrl, 0.5, 0.2), f.space, f.reward, f.gae, 10, c);
  expect_distribution(c, {0.8 * std::exp(2.0) / z + 0.05, 0.8 / z + 0.05, 0.8 * std::exp(-4.0) / z + 0.05,
                          0.8 * std::exp(1.0) / z + 0.05});
}

// ALP: softmax(|LP| / beta)
TEST(Strategy, AlpHandComputed) {
  Fixture f;
  std::vector<double> c;
  compute_distribution(cfg(StrategyKind::Alp, 2.0, 0.1), f.space, f.reward, f.gae, 0, c);
  std::vector<double> want = softmax({1.0, 0.0, 2.0, 0.5}, 2.0);
  for (double& w : want) w = 0.9 * w + 0.025;
  expect_distribution(c, want);
}

// PLR: softmax(S / beta) with S the mean |GAE|; LRPC: softmax(-R / beta)
TEST(Strategy, PlrAndLrpcHandComputed) {
  Fixture f;
  std::vector<double> c;
  StrategyConfig plr = cfg(StrategyKind::Plr, 0.25, 0.0);
  plr.plr.prioritization = "softmax";  // the paper's form; the default rank is tested below
  compute_distribution(plr, f.space, f.reward, f.gae, 0, c);
  expect_distribution(c, softmax({0.5, 1.0, 0.0, 2.0}, 0.25));
  compute_distribution(cfg(StrategyKind::Lrpc, 1.0, 0.0), f.space, f.reward, f.gae, 0, c);
  expect_distribution(c, softmax({-2.0, -2.0, -1.0, -4.5}, 1.0));
  // LRPC puts the most mass on the lowest reward
  EXPECT_GT(c[2], c[0]);
  EXPECT_LT(c[3], c[1]);
}

// uniform is 1/N whatever the statistics; a strategy without scores (c_0) is uniform too
TEST(Strategy, UniformAndNoScores) {
  Fixture f;
  std::vector<double> c;
  compute_distribution(cfg(StrategyKind::Uniform, 1.0, 0.0), f.space, f.reward, f.gae, 0, c);
  expect_distribution(c, {0.25, 0.25, 0.25, 0.25});
  TaskStats empty(4, EstimatorConfig{});
  compute_distribution(cfg(StrategyKind::LpAcrl, 0.1, 0.0), f.space, empty, empty, 0, c);
  expect_distribution(c, {0.25, 0.25, 0.25, 0.25});
}

// tasks without their own score get the mean of the known ones
TEST(Strategy, MissingScoresGetTheMean) {
  TaskStats r(3, EstimatorConfig{EstimatorKind::Mean});
  r.add(0, 1.0);
  r.add(1, 1.0);
  r.end_stage();
  r.add(0, 4.0);  // LP 3
  r.add(1, 2.0);  // LP 1
  r.add(2, 9.0);  // first estimate: no progress yet
  r.end_stage();
  std::vector<double> s;
  std::vector<unsigned char> known;
  strategy_scores(StrategyKind::LpAcrl, r, r, s, &known);
  EXPECT_EQ(known, (std::vector<unsigned char>{1, 1, 0}));
  EXPECT_DOUBLE_EQ(s[0], 3.0);
  EXPECT_DOUBLE_EQ(s[1], 1.0);
  EXPECT_DOUBLE_EQ(s[2], 2.0);
}

// softmax is shifted by the maximum: huge scores do not overflow
TEST(Strategy, SoftmaxIsStableForLargeScores) {
  std::vector<double> c;
  softmax_with_floor({1000.0, 999.0, -1e6}, 1.0, 0.0, c);
  const double z = 1.0 + std::exp(-1.0);
  EXPECT_NEAR(c[0], 1.0 / z, 1e-12);
  EXPECT_NEAR(c[1], std::exp(-1.0) / z, 1e-12);
  EXPECT_EQ(c[2], 0.0);
}

// SC: |v_x,max|(k) = 1 + 3 / (1 + exp(-0.002 (k - 1000)))
TEST(Strategy, ScScheduleValues) {
  const ScConfig sc;
  EXPECT_NEAR(sc_max(sc, 0), 1.0 + 3.0 / (1.0 + std::exp(2.0)), 1e-15);
  EXPECT_NEAR(sc_max(sc, 0), 1.3576080, 1e-6);
  EXPECT_DOUBLE_EQ(sc_max(sc, 1000), 2.5);
  EXPECT_NEAR(sc_max(sc, 3000), 3.9460414, 1e-6);
}

// SC over experiment A's 8 cells: the covered fraction of [0, v_max]
TEST(Strategy, ScDistributionOverCells) {
  TaskSpace s(experiment_a_config());
  TaskStats none(8, EstimatorConfig{});
  std::vector<double> c;
  compute_distribution(cfg(StrategyKind::Sc, 1.0, 0.0), s, none, none, 1000, c);
  // (built at run time: GCC 12.2 with -mavx512f miscompiles a constant {0.2 x5, 0 x3} into 0.2 x8)
  std::vector<double> want(8, 0.0);
  std::fill_n(want.begin(), 5, 0.2);
  expect_distribution(c, want);
  compute_distribution(cfg(StrategyKind::Sc, 1.0, 0.0), s, none, none, 0, c);
  const double v = sc_max(ScConfig{}, 0);
  want.assign(8, 0.0);
  want[0] = want[1] = 0.5 / v;
  want[2] = (v - 1.0) / v;
  expect_distribution(c, want);
  // experiment C: vx saturates at its hi 2.5; each vx cell spreads over the 120 other cells
  TaskSpace big(experiment_c_config());
  TaskStats none600(600, EstimatorConfig{});
  compute_distribution(cfg(StrategyKind::Sc, 1.0, 0.0), big, none600, none600, 3000, c);
  for (int t = 0; t < 600; ++t) EXPECT_NEAR(c[t], 1.0 / 600.0, 1e-15);
}

// the factory knows the six names; others are a clear error
TEST(Strategy, FactoryNames) {
  for (const char* n : {"lp", "alp", "plr", "lrpc", "sc", "uniform"}) EXPECT_STREQ(strategy_name(strategy_from_name(n)), n);
  try {
    strategy_from_name("lp-acrl");
    FAIL() << "unknown name accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'lp-acrl'"), std::string::npos) << m;
    EXPECT_NE(m.find("lp, alp, plr, lrpc, sc or uniform"), std::string::npos) << m;
  }
}

// config validation names the key and the value
TEST(Strategy, ValidationNamesKey) {
  TaskSpace s(experiment_b_config());
  auto message = [&](StrategyConfig c) {
    try {
      validate(c, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(cfg(StrategyKind::LpAcrl, 0.0, 0.1)).find("beta = 0"), std::string::npos);
  EXPECT_NE(message(cfg(StrategyKind::LpAcrl, NAN, 0.1)).find("beta = nan"), std::string::npos);
  EXPECT_NE(message(cfg(StrategyKind::LpAcrl, 1.0, 1.0)).find("floor = 1"), std::string::npos);
  EXPECT_NE(message(cfg(StrategyKind::Sc, 1.0, 0.0)).find("sc.dim = 'vx'"), std::string::npos);  // no vx in B
  EXPECT_EQ(message(cfg(StrategyKind::LpAcrl, 1.0, 0.0)), "");
}

// PLR's rank prioritization (Jiang et al. 2021): c ∝ (1 / rank)^(1 / beta), scale-free, ties shared
TEST(Strategy, RankPrioritization) {
  std::vector<double> c;
  rank_with_floor({0.3, 0.01, 0.1}, 1.0, 0.0, c);
  const double z = 1.0 + 1.0 / 2 + 1.0 / 3;
  EXPECT_NEAR(c[0], 1.0 / z, 1e-15);
  EXPECT_NEAR(c[2], 0.5 / z, 1e-15);
  EXPECT_NEAR(c[1], (1.0 / 3) / z, 1e-15);
  // the same order at another scale gives the same distribution: PLR's |GAE| shrinks over training
  std::vector<double> big;
  rank_with_floor({300.0, 10.0, 100.0}, 1.0, 0.0, big);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c[i], big[i]);
  // beta 0.5 squares h; the floor mixes uniform mass in
  rank_with_floor({0.3, 0.01, 0.1}, 0.5, 0.3, c);
  const double z2 = 1.0 + 0.25 + 1.0 / 9;
  EXPECT_NEAR(c[0], 0.7 / z2 + 0.1, 1e-15);
  EXPECT_NEAR(c[1], 0.7 / 9 / z2 + 0.1, 1e-15);
  // ties share the mean h of their ranks; all tied is uniform
  rank_with_floor({0.2, 0.2, 0.1}, 1.0, 0.0, c);
  EXPECT_EQ(c[0], c[1]);
  EXPECT_NEAR(c[0], 0.75 / z, 1e-15);
  rank_with_floor({0.5, 0.5, 0.5, 0.5}, 1.0, 0.1, c);
  for (double x : c) EXPECT_NEAR(x, 0.25, 1e-15);
}

// PLR's distribution is the ranked one by default, the softmax one on request; bad keys are named
TEST(Strategy, PlrPrioritizationConfig) {
  TaskSpaceConfig tc;
  DimensionConfig d;
  d.name = "vx";
  d.kind = DimKind::Continuous;
  d.lo = 0.0, d.hi = 1.5, d.cells = 3;
  tc.dims.push_back(d);
  const TaskSpace space(tc);
  TaskStats reward(3, {}), gae(3, {});
  gae.add(0, 0.3), gae.add(1, 0.01), gae.add(2, 0.1);
  reward.add(0, 1.0), reward.add(1, 1.0), reward.add(2, 1.0);
  gae.end_stage(), reward.end_stage();
  StrategyConfig s;
  s.kind = StrategyKind::Plr;
  s.floor = 0.0;
  std::vector<double> c, want;
  compute_distribution(s, space, reward, gae, 0.0, c);
  rank_with_floor({0.3, 0.01, 0.1}, 1.0, 0.0, want);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c[i], want[i]);
  s.plr.prioritization = "softmax";
  compute_distribution(s, space, reward, gae, 0.0, c);
  softmax_with_floor({0.3, 0.01, 0.1}, 1.0, 0.0, want);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c[i], want[i]);
  s.plr.prioritization = "ranked";
  try {
    validate(s, space);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("curriculum.plr.prioritization = 'ranked'"), std::string::npos) << e.what();
  }
  s.plr.prioritization = "rank";
  s.plr.beta = 0.0;
  EXPECT_THROW(validate(s, space), std::invalid_argument);
}
