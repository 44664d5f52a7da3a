// tools/support/bench: the options, the shared workload, MuJoCo's env pool and runner, the statistics
// (correctness only: nothing here is timed)
#include "tools/support/bench.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "rl/runner/rollout.h"
#include "robot/anymal_d.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

tools::BenchCell cell(const char* engine, tools::BenchScene s, int envs, int threads, std::vector<double> walls,
                      long long env_steps) {
  tools::BenchCell c;
  c.engine = engine;
  c.scene = s;
  c.envs = envs;
  c.threads = threads;
  for (double w : walls) c.reps.push_back({w, 2.0 * w, env_steps});
  return c;
}

}  // namespace

TEST(Bench, SceneNamesRoundTripAndUnknownIsNamed) {
  for (tools::BenchScene s : tools::all_bench_scenes())
    EXPECT_EQ(tools::parse_bench_scene(tools::bench_scene_name(s)), s);
  try {
    tools::parse_bench_scene("moon");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("moon"), std::string::npos) << e.what();
  }
}

TEST(Bench, OptionsAreCheckedNamingTheFlag) {
  EXPECT_NO_THROW(tools::check_bench_options(tools::full_bench_options()));
  const tools::BenchOptions q = tools::quick_bench_options();
  EXPECT_NO_THROW(tools::check_bench_options(q));
  EXPECT_NE(std::find(q.envs.begin(), q.envs.end(), 4096), q.envs.end());  // --quick includes 4096 envs
  auto expect_bad = [](tools::BenchOptions o, const char* flag) {
    try {
      tools::check_bench_options(o);
      ADD_FAILURE() << flag << ": no throw";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(flag), std::string::npos) << e.what();
    }
  };
  tools::BenchOptions o;
  o.envs = {64, 0};
  expect_bad(o, "--envs");
  o = {};
  o.threads = {};
  expect_bad(o, "--threads");
  o = {};
  o.repeats = 0;
  expect_bad(o, "--repeats");
  o = {};
  o.cell_seconds = NAN;
  expect_bad(o, "--cell-seconds");
  o = {};
  o.cell_budget = -1.0;
  expect_bad(o, "--cell-budget");
  o = {};
  o.noise = INFINITY;
  expect_bad(o, "--noise");
  o = {};
  o.scenes = {};
  expect_bad(o, "--scenes");
}

TEST(Bench, MedianOfOddAndEvenCounts) {
  EXPECT_EQ(tools::median({}), 0.0);
  EXPECT_EQ(tools::median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(tools::median({4.0, 1.0, 3.0, 2.0}), 2.5);
}

TEST(Bench, CellMediansAndRatioPerCore) {
  using tools::BenchScene;
  // herd: 1000 env steps in 0.1, 0.2, 0.4 s -> median 5000 steps/s; mujoco: 100 in 0.1, 0.2 -> 750
  const std::vector<tools::BenchCell> cells = {cell("herd", BenchScene::Rough, 64, 2, {0.1, 0.2, 0.4}, 1000),
                                               cell("mujoco", BenchScene::Rough, 64, 2, {0.1, 0.2}, 100),
                                               cell("herd", BenchScene::Flat, 64, 2, {0.1}, 1000)};
  EXPECT_DOUBLE_EQ(cells[0].steps_per_s(), 5000.0);
  EXPECT_DOUBLE_EQ(cells[0].steps_per_cpu_s(), 2500.0);
  EXPECT_DOUBLE_EQ(cells[0].steps_per_s_min(), 2500.0);
  EXPECT_DOUBLE_EQ(cells[0].steps_per_s_max(), 10000.0);
  EXPECT_DOUBLE_EQ(cells[1].steps_per_s(), 750.0);
  const std::vector<tools::BenchRatio> r = tools::bench_ratios(cells);
  ASSERT_EQ(r.size(), 1u);  // flat has no MuJoCo cell
  EXPECT_EQ(r[0].scene, BenchScene::Rough);
  EXPECT_DOUBLE_EQ(r[0].herd_over_mujoco_per_core, (5000.0 / 2) / (750.0 / 2));
  EXPECT_DOUBLE_EQ(r[0].herd_over_mujoco_cpu, 2500.0 / 375.0);
}

TEST(Bench, WorkloadIsSharedDeterministicAndOnTheGround) {
  tools::BenchOptions o;
  o.prototypes = 8;
  const tools::BenchWorkload a = tools::make_bench_workload(anymal(), tools::BenchScene::Rough, o, 20);
  const tools::BenchWorkload b = tools::make_bench_workload(anymal(), tools::BenchScene::Rough, o, 20);
  ASSERT_EQ(a.spawns.size(), 8u);
  ASSERT_EQ(a.targets_f.size(), std::size_t(o.patterns) * 20 * anymal().njnt);
  EXPECT_EQ(a.targets_f, b.targets_f);
  for (std::size_t i = 0; i < a.targets_f.size(); ++i) {
    EXPECT_EQ(a.targets_d[i], double(a.targets_f[i]));  // both engines read the same values
    EXPECT_LE(std::abs(a.targets_d[i] - a.default_angles[i % a.njnt]), o.noise + 1e-6);
  }
  // round r reads pattern r % patterns
  EXPECT_EQ(a.targets_float(o.patterns + 1), a.targets_float(1));
  EXPECT_NE(a.targets_float(0), a.targets_float(1));
  for (const terrain::Spawn& s : a.spawns) {
    EXPECT_LE(std::abs(s.x), 8.0);  // rough: the training's 16 m square
    EXPECT_LE(std::abs(s.y), 8.0);
    EXPECT_EQ(s.z, rl::footprint_ground(a.field, s.x, s.y));
  }
  // fewer envs than prototypes: one prototype per env
  EXPECT_EQ(tools::make_bench_workload(anymal(), tools::BenchScene::Flat, o, 3).spawns.size(), 3u);
  EXPECT_FALSE(tools::make_bench_workload(anymal(), tools::BenchScene::NoContacts, o, 3).contacts);
}

TEST(Bench, MujocoEnvsStartAsTheirPrototypesAndStandOnFlat) {
  tools::BenchOptions o;
  o.prototypes = 2;
  const tools::BenchWorkload w = tools::make_bench_workload(anymal(), tools::BenchScene::Flat, o, 5);
  const tools::MujocoScene scene = tools::make_bench_mujoco_scene(anymal(), w);
  const tools::MjModelPtr model = tools::make_bench_mj_model(scene);
  EXPECT_EQ(model->njmax, 100);
  const auto protos = tools::settle_mujoco_prototypes(scene, model.get(), w, 200);
  ASSERT_EQ(protos.size(), 2u);
  const tools::MujocoPool pool(model.get(), 5);
  tools::MujocoBenchEnvs envs(scene, model.get(), w, protos, pool, 5);
  for (int e = 0; e < 5; ++e)
    for (int i = 0; i < model->nq; ++i) EXPECT_EQ(envs.data(e)->qpos[i], protos[e % 2]->qpos[i]) << e << " " << i;
  const tools::BenchTiming t = envs.run(8, 2);
  EXPECT_EQ(t.env_steps, 40);
  EXPECT_GT(t.wall_s, 0.0);
  // standing on its four feet (MuJoCo's hfield gives each foot one or two contacts)
  EXPECT_GE(envs.contacts_per_env(), 4.0);
  EXPECT_LE(envs.contacts_per_env(), 8.0);
  EXPECT_NEAR(envs.base_z_mean(), 0.53, 0.05);
  EXPECT_EQ(envs.warnings(), 0);
  // a pool holds no more envs than it has
  EXPECT_THROW(tools::MujocoBenchEnvs(scene, model.get(), w, protos, pool, 6), std::invalid_argument);
}

TEST(Bench, PoolRejectsAModelOfOtherSizes) {
  tools::BenchOptions o;
  o.prototypes = 1;
  const tools::BenchWorkload w = tools::make_bench_workload(anymal(), tools::BenchScene::Flat, o, 1);
  const tools::MujocoScene scene = tools::make_bench_mujoco_scene(anymal(), w);
  const tools::MjModelPtr model = tools::make_bench_mj_model(scene);
  const tools::MujocoPool pool(model.get(), 1);
  EXPECT_NO_THROW(pool.check(model.get()));
  // the scene's own model (MuJoCo's default njmax, nstack) has another mjData layout
  EXPECT_THROW(pool.check(scene.model()), std::logic_error);
  // every scene's bench model shares the pool's layout
  for (tools::BenchScene s : tools::all_bench_scenes()) {
    const tools::BenchWorkload ws = tools::make_bench_workload(anymal(), s, o, 1);
    const tools::MujocoScene sc = tools::make_bench_mujoco_scene(anymal(), ws);
    EXPECT_NO_THROW(pool.check(tools::make_bench_mj_model(sc).get())) << tools::bench_scene_name(s);
  }
}
