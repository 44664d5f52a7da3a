// MuJoCo 2.2.2's speed on Herd's scene (SPEC 8: ~45k steps/s standing on flat, ~14k on rough, ~210k
// with contacts disabled; one thread, dt 0.005, no self-collision):
//   herd_bench_mujoco_scene --benchmark_min_time=2
// Each iteration steps every env once (envs independent mjData on one mjModel) after a 1 s settle;
// the workload is the stand pose plus U(-0.1, 0.1) rad target noise redrawn every 4 steps.
#include <benchmark/benchmark.h>

#include <random>

#include "robot/anymal_d.h"
#include "terrain/generators.h"
#include "terrain/layout.h"
#include "tools/support/mujoco_scene.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// args: terrain (0 flat hfield, 1 rough level 3 hfield, 2 flat with contacts disabled, 3 a plane),
// envs, threads
void BM_MujocoScene(benchmark::State& state) {
  const int kind = int(state.range(0)), envs = int(state.range(1)), threads = int(state.range(2));
  terrain::GeneratorParams g;
  g.half_size = 12.0;
  std::mt19937_64 rng(1);
  const sim::Heightfield f = kind == 1 ? terrain::generate(g, terrain::TerrainType::Rough, 3, rng)
                                       : terrain::flat_field(g);
  tools::MujocoSceneOptions so;
  so.window_half = 10.0;
  so.contacts = kind != 2;
  so.plane = kind == 3;
  tools::MujocoScene sc(anymal(), kind == 3 ? nullptr : &f, so);
  // rough: spawns spread over the window so the envs meet different bumps
  std::vector<terrain::Spawn> spawns;
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  for (int e = 0; e < envs; ++e) {
    terrain::Spawn s;
    if (kind == 1) s = {u(rng), u(rng), 0.0};
    s.z = f.height(s.x, s.y);
    spawns.push_back(s);
  }
  tools::MujocoBenchOptions o;
  o.envs = envs;
  o.threads = threads;
  o.steps = 500;
  double steps = 0, seconds = 0, contacts = 0;
  for (auto _ : state) {
    const tools::MujocoBenchResult r = tools::run_mujoco_bench(sc, spawns, o);
    state.SetIterationTime(r.seconds);
    steps += double(r.env_steps);
    seconds += r.seconds;
    contacts = r.contacts_per_env;
  }
  state.counters["steps/s"] = steps / seconds;
  state.counters["contacts/env"] = contacts;
}

}  // namespace

BENCHMARK(BM_MujocoScene)
    ->ArgNames({"terrain", "envs", "threads"})
    ->Args({0, 16, 1})
    ->Args({1, 16, 1})
    ->Args({2, 16, 1})
    ->Args({3, 16, 1})
    ->Args({0, 16, 2})
    ->Args({1, 16, 2})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
