// Robustness of Herd's step on the paper's terrains (issue 3, Validation): random actions at level 3,
// robots on their backs, robots spawned half inside a stair. Everything through rl::RolloutEnvs
// (sim::step in float, the code path of `herd rollout` and training).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <random>
#include <string>
#include <thread>

#include "rl/runner/rollout.h"
#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/kinematics.h"
#include "terrain/layout.h"
#include "tests/support/geom_samples.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// one field per (type, level) built once for the whole executable; the fields reach 12 m + 4 m
// around the spawns (5 s of random actions moves a robot a few metres; one that leaves a field sees
// the border continued, sim/collision.h)
const terrain::TerrainSet& terrains() {
  static const terrain::TerrainSet set(
      [] {
        terrain::LayoutParams p;
        p.reach = 12.0;
        return p;
      }(),
      {{terrain::TerrainType::Flat, 0}, {terrain::TerrainType::StairsUp, 3}, {terrain::TerrainType::StairsDown, 3},
       {terrain::TerrainType::SlopeUp, 3}, {terrain::TerrainType::SlopeDown, 3}, {terrain::TerrainType::Rough, 3}},
      5);
  return set;
}

// an independent check of base contact: sample points of the base's geoms
// (test_support::geom_sample_points); true when one is below the terrain surface by more than tol
bool base_below_surface(const sim::Heightfield& hf, const sim::State<float>& s, double tol) {
  const sim::Model& m = anymal();
  sim::Kinematics<double> k(m);
  std::vector<double> q(s.q.begin(), s.q.end());
  sim::forward_kinematics(m, k, q.data());
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_body[g] != 0) continue;
    const sim::Pose<double> X = sim::geom_pose(m, k, g);
    const std::vector<sim::Vec3<double>> pts = test_support::geom_sample_points(m, g);
    for (const auto& p : pts) {
      const sim::Vec3<double> w = X.R * p + X.p;
      if (w.z < hf.height(w.x, w.y) - tol) return true;
    }
  }
  return false;
}

bool finite(const sim::State<float>& s) {
  for (float x : s.q)
    if (!std::isfinite(x)) return false;
  for (float x : s.v)
    if (!std::isfinite(x)) return false;
  return true;
}

// 4e4 env-steps per terrain by default: 40 envs x 1000 physics steps (250 policy steps of 0.02 s,
// 5 s) of uniform random actions in [-1, 1], in two independent halves on two threads (each its own
// RolloutEnvs and workspaces). The 1e5 per terrain (100 envs) takes 14-31 s per terrain on
// this shared 2-core machine, over the executable's one-minute budget: HERD_ROBUSTNESS_FULL=1 in the
// environment runs it (figures below the tests). Checked: zero NaN/Inf, and every
// env whose base is below the surface (an independent check of the geometry, every 10 policy
// steps) reported fallen; no foot deeper than 2 cm.
int envs_per_half() {
  const char* full = std::getenv("HERD_ROBUSTNESS_FULL");
  return full && std::string(full) == "1" ? 50 : 20;
}

struct RandomRun {
  int nan_count = 0, nonfinite = 0, below_not_fallen = 0, checked_falls = 0, fallen_ever = 0;
  double deepest_foot = 0.0;
};

RandomRun random_half(terrain::TerrainKey key, std::uint64_t seed) {
  const sim::Heightfield& hf = terrains().field(key);
  rl::RolloutEnvs envs(anymal(), rl::RolloutConfig{}, hf, envs_per_half());
  std::mt19937_64 rng(seed);
  envs.reset_all(terrains(), key, rng);
  std::vector<float> a(std::size_t(envs.size()) * anymal().njnt);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  RandomRun r;
  rl::StepStats st;
  for (int k = 0; k < 250; ++k) {
    for (float& x : a) x = u(rng);
    st = envs.policy_step(a.data());
    r.nan_count = std::max(r.nan_count, st.nan_count);
    r.deepest_foot = std::max(r.deepest_foot, st.max_foot_penetration);
    if (k % 10 == 9)
      for (int e = 0; e < envs.size(); ++e)
        if (base_below_surface(hf, envs.state(e), 0.002)) {
          ++r.checked_falls;
          r.below_not_fallen += !envs.fallen(e);
        }
  }
  for (int e = 0; e < envs.size(); ++e) r.nonfinite += !finite(envs.state(e));
  r.fallen_ever = st.fallen_ever;
  return r;
}

void random_actions(terrain::TerrainType type, bool check_depth) {
  const terrain::TerrainKey key = terrain::normalize({type, 3});
  terrains();  // built before the threads start
  RandomRun h[2];
  std::thread t([&] { h[1] = random_half(key, 12); });
  h[0] = random_half(key, 11);
  t.join();
  const int nan_count = h[0].nan_count + h[1].nan_count, nonfinite = h[0].nonfinite + h[1].nonfinite;
  const double deepest = std::max(h[0].deepest_foot, h[1].deepest_foot);
  const int checked = h[0].checked_falls + h[1].checked_falls, fallen = h[0].fallen_ever + h[1].fallen_ever;
  std::printf("%s level 3, %d env-steps: deepest foot %.4f m, fallen ever %d of %d, base-below checks %d\n",
              terrain::terrain_type_name(type), 2 * envs_per_half() * 1000, deepest, fallen, 2 * envs_per_half(), checked);
  ::testing::Test::RecordProperty("deepest_foot", std::to_string(deepest));
  ::testing::Test::RecordProperty("fallen_ever", fallen);
  EXPECT_EQ(nan_count, 0);
  EXPECT_EQ(nonfinite, 0);
  if (check_depth) {
    EXPECT_LT(deepest, 0.02);
  }
  EXPECT_EQ(h[0].below_not_fallen + h[1].below_not_fallen, 0) << "a base below the surface not reported fallen";
}

// NaN/Inf, falls and the 2 cm foot depth on every terrain
TEST(Robustness, RandomActionsFlat) { random_actions(terrain::TerrainType::Flat, true); }
TEST(Robustness, RandomActionsSlopeUp) { random_actions(terrain::TerrainType::SlopeUp, true); }
TEST(Robustness, RandomActionsStairsUp) { random_actions(terrain::TerrainType::StairsUp, true); }
TEST(Robustness, RandomActionsStairsDown) { random_actions(terrain::TerrainType::StairsDown, true); }
TEST(Robustness, RandomActionsSlopeDown) { random_actions(terrain::TerrainType::SlopeDown, true); }
TEST(Robustness, RandomActionsRough) { random_actions(terrain::TerrainType::Rough, true); }

// The 2 cm foot depth holds on every terrain since PGS's sliding diagonal (sim/contact_solver.cpp):
// at 1e5 env-steps (HERD_ROBUSTNESS_FULL=1) deepest foot flat 0.84 cm, slope_up 0.60, stairs_up 0.68,
// stairs_down 0.68, slope_down 0.87, rough 0.84 (before: flat 1.75, stairs_down 2.49, slope_down 2.14,
// rough 1.96). The deep
// events had been solves ending in a normal/friction cycle with lambda_n = 0 on a penetrating foot.

// dropped upside down (rolled by pi) on flat and rough ground: no crash, finite, every one fallen
TEST(Robustness, OnItsBack) {
  for (auto type : {terrain::TerrainType::Flat, terrain::TerrainType::Rough}) {
    const terrain::TerrainKey key = terrain::normalize({type, 3});
    const sim::Heightfield& hf = terrains().field(key);
    rl::RolloutEnvs envs(anymal(), rl::RolloutConfig{}, hf, 10);
    std::mt19937_64 rng(2);
    const double back[4] = {0.0, 1.0, 0.0, 0.0};
    for (int e = 0; e < envs.size(); ++e) {
      const terrain::Spawn s = terrains().spawn(key, rng);
      envs.reset(e, s.x, s.y, s.z + 0.4, back);
    }
    std::vector<float> a(std::size_t(envs.size()) * anymal().njnt);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    rl::StepStats st;
    for (int k = 0; k < 100; ++k) {
      for (float& x : a) x = u(rng);
      st = envs.policy_step(a.data());
      ASSERT_EQ(st.nan_count, 0) << terrain::terrain_type_name(type) << " policy step " << k;
    }
    EXPECT_EQ(st.fallen, envs.size()) << terrain::terrain_type_name(type);
    for (int e = 0; e < envs.size(); ++e) {
      EXPECT_TRUE(finite(envs.state(e)));
      EXPECT_LT(std::abs(envs.base_height(e)), 0.4) << "lies on the ground, env " << e;
    }
  }
}

// 50 robots spawned half inside the first step of level 3 stairs (0.2 m): the base over the
// platform edge and low, so the front legs start inside the step; they must be pushed out without
// exploding (finite, base speed below 10 m/s, within 3 m, feet out of the step after 2 s). The
// push-out is the solver's Baumgarte term: erp 0.2 x 0.15 m / 5 ms = 6 m/s (measured max 6.4 m/s)
TEST(Robustness, HalfInsideAStair) {
  const terrain::TerrainKey key{terrain::TerrainType::StairsUp, 3};
  const sim::Heightfield& hf = terrains().field(key);
  rl::RolloutEnvs envs(anymal(), rl::RolloutConfig{}, hf, 50);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> dx(1.3, 1.7), dy(-1.0, 1.0), dz(0.45, 0.6);
  for (int e = 0; e < envs.size(); ++e) envs.reset(e, dx(rng), dy(rng), dz(rng));
  const std::vector<float> zero(std::size_t(envs.size()) * anymal().njnt, 0.0f);
  double vmax = 0.0;
  rl::StepStats st;
  for (int k = 0; k < 100; ++k) {
    st = envs.policy_step(zero.data());
    ASSERT_EQ(st.nan_count, 0) << "policy step " << k;
    for (int e = 0; e < envs.size(); ++e) {
      const auto& v = envs.state(e).v;
      vmax = std::max(vmax, double(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])));
    }
  }
  std::printf("half inside a stair: max base speed %.3f m/s, last foot depth %.4f m, fallen %d\n", vmax,
              st.max_foot_penetration, st.fallen);
  EXPECT_LT(vmax, 10.0);
  EXPECT_LT(st.max_foot_penetration, 0.02);
  for (int e = 0; e < envs.size(); ++e) {
    EXPECT_TRUE(finite(envs.state(e)));
    EXPECT_NEAR(envs.state(e).q[0], 1.5, 3.0) << "env " << e << " flew off";
  }
}

}  // namespace
