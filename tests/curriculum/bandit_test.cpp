#include "curriculum/bandit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace curriculum;

namespace {
enum Ladder { kEasy, kMedium, kSlow, kGated, kUnlearnable };

TaskSpace ladder_space() {
  TaskSpaceConfig c;
  c.dims.push_back({"task", DimKind::Categorical, {"easy", "medium", "slow", "gated", "unlearnable"}, 0, 0, 0});
  return TaskSpace(c);
}

CurriculumConfig config(const std::string& strategy, std::uint64_t seed) {
  CurriculumConfig c;  // the README's defaults
  c.method = strategy;
  c.seed = seed;
  return c;
}

BanditRun run(const std::string& strategy, std::uint64_t seed, int iterations = 2000) {
  Curriculum cur(ladder_space(), config(strategy, seed));
  Bandit bandit(ladder_scenario());
  BanditRunConfig rc;
  rc.iterations = iterations;
  rc.seed = seed + 100;
  rc.record = true;
  return run_bandit(cur, bandit, rc);
}

// mean probability of `task` over iterations [a, b)
double mean_prob(const BanditRun& r, int task, int a, int b) {
  double s = 0.0;
  for (int k = a; k < b; ++k) s += r.history[k][task];
  return s / (b - a);
}
}  // namespace

// the bandit's competence is the documented logistic; gating and unlearnable tasks hold at 0
TEST(Bandit, CompetenceCurvesAndGating) {
  Bandit b(ladder_scenario());
  EXPECT_NEAR(b.competence(kEasy), 1.0 / (1.0 + std::exp(1500.0 / 300.0)), 1e-15);
  EXPECT_EQ(b.competence(kGated), 0.0);
  EXPECT_EQ(b.competence(kUnlearnable), 0.0);
  std::vector<double> ep(5, 0.0);
  ep[kEasy] = 1500;
  ep[kGated] = 10000;  // locked: no units
  ep[kUnlearnable] = 100000;
  b.train(ep);
  EXPECT_NEAR(b.competence(kEasy), 0.5, 1e-15);
  EXPECT_EQ(b.units(kGated), 0.0);
  EXPECT_EQ(b.competence(kUnlearnable), 0.0);
  EXPECT_FALSE(b.unlocked(kGated));
  std::fill(ep.begin(), ep.end(), 0.0);
  ep[kMedium] = 6000 + 3000;  // p = 1 / (1 + e^-3) = 0.953 >= 0.9
  b.train(ep);
  EXPECT_TRUE(b.mastered(kMedium));
  EXPECT_TRUE(b.unlocked(kGated));
  // rewards: r_min + (r_max - r_min) p + noise with sd 2
  Pcg32 rng(1u);
  double s = 0.0;
  for (int i = 0; i < 20000; ++i) s += b.reward(kEasy, rng);
  EXPECT_NEAR(s / 20000, 10.0, 0.1);
  BanditConfig bad = ladder_scenario();
  bad.tasks[1].prerequisite = 1;
  EXPECT_THROW(Bandit{bad}, std::invalid_argument);
}

// LP-ACRL first concentrates on the easy task, then moves its mass to the harder ones as the easy one
// plateaus, and never lets a mastered task fall below floor / N
TEST(Bandit, LpAcrlMovesMassFromEasyToHarder) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const BanditRun r = run("lp", seed);
    const int easy_done = r.master_iteration[kEasy];
    ASSERT_GT(easy_done, 0) << "seed " << seed;
    // while the easy task learns, it gets well above its uniform share of 0.2
    EXPECT_GT(mean_prob(r, kEasy, easy_done / 2, easy_done), 0.3) << "seed " << seed;
    // after its plateau the easy task gives way: the harder learnable tasks together get most of the mass
    const int later = std::min(easy_done + 300, 1999);
    const double harder = mean_prob(r, kMedium, easy_done + 50, later) + mean_prob(r, kSlow, easy_done + 50, later) +
                          mean_prob(r, kGated, easy_done + 50, later);
    EXPECT_GT(harder, 0.6) << "seed " << seed;
    EXPECT_LT(mean_prob(r, kEasy, easy_done + 50, later), 0.2) << "seed " << seed;
    // no starvation: every mastered task keeps at least floor / N = 0.02 at every iteration
    EXPECT_GE(r.min_mastered_prob, 0.1 / 5 - 1e-12) << "seed " << seed;
    // and every learnable task is mastered within the horizon
    EXPECT_GE(r.all_mastered_iteration, 0) << "seed " << seed;
  }
}

// LRPC fixates on the tasks with the lowest reward: the unlearnable one and, since LRPC starves the
// medium task just short of mastery, the gated task that never unlocks; learned tasks drop to the floor
TEST(Bandit, LrpcFixatesOnUnlearnable) {
  const BanditRun r = run("lrpc", 4, 2000);
  EXPECT_GT(mean_prob(r, kUnlearnable, 1000, 2000), 0.35);
  EXPECT_GT(mean_prob(r, kUnlearnable, 1000, 2000) + mean_prob(r, kGated, 1000, 2000), 0.85);
  EXPECT_LT(mean_prob(r, kEasy, 1000, 2000), 0.03);
  EXPECT_GT(r.unlearnable_share, 0.35);
  EXPECT_LT(r.all_mastered_iteration, 0);  // never masters everything
  const BanditRun lp = run("lp", 4, 2000);
  EXPECT_LT(lp.unlearnable_share, r.unlearnable_share / 2);
}

// Uniform stays uniform whatever the rewards, and its episode counts follow it
TEST(Bandit, UniformStaysUniform) {
  const BanditRun r = run("uniform", 5, 500);
  for (const std::vector<double>& c : r.history)
    for (double p : c) ASSERT_DOUBLE_EQ(p, 0.2);
  long total = 0;
  for (long e : r.episodes) total += e;
  for (long e : r.episodes) EXPECT_NEAR(static_cast<double>(e) / total, 0.2, 0.01);
}

// LP-ACRL masters half of the learnable tasks sooner than Uniform (mean over three seeds)
TEST(Bandit, LpAcrlBeatsUniformToHalf) {
  double lp = 0.0, uniform = 0.0;
  const BanditConfig b = ladder_scenario();
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    lp += iteration_to_master_fraction(run("lp", seed), b, 0.5);
    uniform += iteration_to_master_fraction(run("uniform", seed), b, 0.5);
  }
  EXPECT_LT(lp, 0.93 * uniform) << "lp " << lp / 3 << " uniform " << uniform / 3;
}

// with no task able to learn, LP-ACRL has nothing to prefer: it stays close to uniform
TEST(Bandit, LpAcrlWithoutProgressStaysNearUniform) {
  BanditConfig b;
  for (int i = 0; i < 5; ++i) b.tasks.push_back({"flat", 0.0, 1.0, false, -1});
  Curriculum cur(ladder_space(), config("lp", 9));
  Bandit bandit(b);
  BanditRunConfig rc;
  rc.iterations = 1000;
  rc.record = true;
  const BanditRun r = run_bandit(cur, bandit, rc);
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(static_cast<double>(r.episodes[t]) / (1000 * 100), 0.2, 0.02);
}

// transfer: a grid cell gains `transfer` x the units of its vx / wz / level neighbours on its terrain
TEST(Bandit, GridTransferToNeighbours) {
  TaskSpace s(experiment_c_config());
  const BanditConfig c = grid_scenario(s, 0.2);
  const int t = s.task_id({1, 2, 3, 1});
  const std::vector<int>& nb = c.tasks[t].neighbours;
  EXPECT_EQ(nb.size(), 6u);
  for (const std::vector<int>& m : {std::vector<int>{0, 2, 3, 1}, {2, 2, 3, 1}, {1, 1, 3, 1}, {1, 3, 3, 1},
                                    {1, 2, 3, 0}, {1, 2, 3, 2}})
    EXPECT_NE(std::find(nb.begin(), nb.end(), s.task_id(m)), nb.end());
  EXPECT_EQ(c.tasks[s.task_id({0, 0, 0, 0})].neighbours.size(), 3u);  // a corner
  EXPECT_EQ(c.tasks[s.task_id({3, 0, 0, 0})].prerequisite, s.task_id({2, 0, 0, 0}));
  Bandit b(c);
  std::vector<double> units(600, 0.0);
  units[s.task_id({0, 2, 3, 1})] = 10.0;
  units[s.task_id({1, 1, 3, 1})] = 5.0;
  units[s.task_id({1, 2, 4, 1})] = 100.0;  // another terrain: no transfer
  b.train(units);
  EXPECT_NEAR(b.units(t), 0.2 * 15.0, 1e-12);
  BanditConfig bad = c;
  bad.tasks[0].neighbours.push_back(0);
  EXPECT_THROW(Bandit{bad}, std::invalid_argument);
}
