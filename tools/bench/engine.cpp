// Throughput of sim::Engine (the batched lane engine, sim/engine.h): ANYmal D at the stand pose plus
// noise, zero actions (joint targets = the default pose, DC motor), spread over a 20 m x 20 m field:
//   herd_bench_engine --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// BM_Engine/<scene>/<envs>/<threads>: one step() (decimation 4 physics steps with detection, solve,
//   outputs, no scan) per iteration; scene 0 flat, 1 rough level 3, 2 stairs up level 2. Counters:
//   phys_steps/s (envs x 4 per second of wall time), contacts/env (active slots at the last physics
//   step), fcl/env_step (body geoms handed to FCL per env physics step), bytes_per_env. CPU time is the
//   process's (both threads).
// BM_EngineScan/<scene>: as BM_Engine/<scene>/4096/1 with the task's 25 x 11 height scan (a full
//   policy step of the task's physics).
// BM_ContactsOff/<envs>/<threads>: contacts = false (no detection, no solve).
// BM_SphereContacts/<scene>/<k>: as BM_Engine/<scene>/4096/1 with ContactParams::sphere_contacts = k
//   (1: the closest point per foot only; 2: also a concave corner's second face; 4, the default: up
//   to three further faces).
// BM_Profile/<scene>: 4096 envs, 1 thread, EngineConfig::profile: each stage's share (%) of the step
//   (actuation, kinematics, contacts, mass, bias, solve, integrate, outputs) and the wall ns per env
//   physics step; the process CPU time of the row gives the absolute cost (shares x CPU / steps).
// BM_ScalarFloat/<scene>: one env in the scalar float path (sim::step<float> with detection), for the
//   lane speed-up.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "robot/anymal_d.h"
#include "sim/engine.h"
#include "sim/lane.h"
#include "sim/step.h"
#include "terrain/generators.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// the three scenes' fields (20 m x 20 m at 0.1 m)
const sim::Heightfield& scene_field(int scene) {
  static const std::vector<sim::Heightfield> f = [] {
    terrain::GeneratorParams g;
    g.half_size = 10.0;
    std::mt19937_64 rng(3);
    std::vector<sim::Heightfield> v;
    v.push_back(terrain::generate(g, terrain::TerrainType::Flat, 0, rng));
    v.push_back(terrain::generate(g, terrain::TerrainType::Rough, 3, rng));
    v.push_back(terrain::generate(g, terrain::TerrainType::StairsUp, 2, rng));
    return v;
  }();
  return f[scene];
}

const char* scene_name(int scene) {
  static const char* n[3] = {"flat", "rough3", "stairs2"};
  return n[scene];
}

// the stand-pose-plus-noise workload: env e at a spot of a 64 x 64 grid over [-8, 8]^2 with a random
// yaw, the joints at the default pose plus up to 0.05 rad, base at the spawn height above the ground
struct Workload {
  Workload(int envs, int threads, int scene, bool contacts = true, bool profile = false, bool scan = false,
           int sphere_contacts = sim::ContactParams{}.sphere_contacts)
      : n(envs) {
    const sim::Model& m = anymal();
    sim::EngineConfig c;
    c.sim.contact.sphere_contacts = sphere_contacts;
    c.threads = threads;
    c.contacts = contacts;
    c.profile = profile;
    if (scan)
      for (int l = 0; l < 11; ++l)
        for (int k = 0; k < 25; ++k) c.scan_points.push_back({-1.2 + 0.1 * k, -0.5 + 0.1 * l});
    eng = std::make_unique<sim::Engine>(m, c, envs, 0.1);
    const sim::Heightfield& hf = scene_field(scene);
    const std::vector<double> qd = robot::anymal_d_default_joint_angles(m);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<float> q(m.nq), v(m.nv, 0.0f);
    for (int e = 0; e < envs; ++e) {
      const double x = -8.0 + 0.25 * (e % 64) + 0.05 * u(rng), y = -8.0 + 0.25 * ((e / 64) % 64) + 0.05 * u(rng);
      const double yaw = 3.14159 * u(rng);
      q[0] = float(x), q[1] = float(y), q[2] = float(hf.height(x, y) + robot::anymal_d_spawn_height);
      q[3] = float(std::cos(0.5 * yaw)), q[4] = 0.0f, q[5] = 0.0f, q[6] = float(std::sin(0.5 * yaw));
      for (int j = 0; j < m.njnt; ++j) q[7 + j] = float(qd[j] + 0.05 * u(rng));
      eng->set_field(e, &hf);
      eng->reset(e, q.data(), v.data());
    }
    for (int e = 0; e < envs; ++e)
      for (int j = 0; j < m.njnt; ++j) targets.push_back(float(qd[j]));
  }
  void step() { eng->step(targets.data()); }
  double contacts_per_env() const {
    double c = 0.0;
    for (int e = 0; e < n; ++e) c += eng->contacts(e);
    return c / n;
  }
  int n;
  std::unique_ptr<sim::Engine> eng;
  std::vector<float> targets;
};

void report(benchmark::State& state, Workload& w, int decimation) {
  state.counters["phys_steps/s"] =
      benchmark::Counter(double(state.iterations()) * w.n * decimation, benchmark::Counter::kIsRate);
  state.counters["contacts/env"] = w.contacts_per_env();
  state.counters["bytes_per_env"] = double(w.eng->bytes_per_env());
  state.counters["lanes"] = sim::kLaneWidth;
}

void BM_Engine(benchmark::State& state) {
  const int scene = int(state.range(0)), envs = int(state.range(1)), threads = int(state.range(2));
  Workload w(envs, threads, scene);
  for (int k = 0; k < 10; ++k) w.step();  // settle (0.2 s) and warm up
  w.eng->clear_profile();
  for (auto _ : state) w.step();
  report(state, w, w.eng->config().decimation);
  const sim::EngineProfile p = w.eng->profile();
  state.counters["fcl/env_step"] = double(p.fcl_calls) / (double(p.block_steps) * sim::kLaneWidth);
  state.SetLabel(scene_name(scene));
}
BENCHMARK(BM_Engine)
    ->ArgsProduct({{0, 1, 2}, {1024, 4096}, {1, 2}})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void BM_EngineScan(benchmark::State& state) {
  const int scene = int(state.range(0));
  Workload w(4096, 1, scene, true, false, true);
  for (int k = 0; k < 10; ++k) w.step();
  for (auto _ : state) w.step();
  report(state, w, w.eng->config().decimation);
  state.counters["env_policy_steps/s"] = benchmark::Counter(double(state.iterations()) * w.n, benchmark::Counter::kIsRate);
  state.SetLabel(scene_name(scene));
}
BENCHMARK(BM_EngineScan)->DenseRange(0, 2)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

void BM_SphereContacts(benchmark::State& state) {
  const int scene = int(state.range(0));
  Workload w(4096, 1, scene, true, false, false, int(state.range(1)));
  for (int k = 0; k < 10; ++k) w.step();  // settle (0.2 s) and warm up
  for (auto _ : state) w.step();
  report(state, w, w.eng->config().decimation);
  state.SetLabel(scene_name(scene));
}
BENCHMARK(BM_SphereContacts)
    ->ArgsProduct({{0, 1, 2}, {1, 2, 4}})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

void BM_ContactsOff(benchmark::State& state) {
  const int envs = int(state.range(0)), threads = int(state.range(1));
  Workload w(envs, threads, 0, false);
  for (int k = 0; k < 5; ++k) w.step();
  for (auto _ : state) w.step();
  report(state, w, w.eng->config().decimation);
}
BENCHMARK(BM_ContactsOff)->Args({4096, 1})->Args({4096, 2})->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// ns per env physics step of each stage (4096 envs, 1 thread)
void BM_Profile(benchmark::State& state) {
  const int scene = int(state.range(0));
  Workload w(4096, 1, scene, true, true);
  for (int k = 0; k < 10; ++k) w.step();
  w.eng->clear_profile();
  for (auto _ : state) w.step();
  const sim::EngineProfile p = w.eng->profile();
  const double env_steps = double(p.block_steps) * sim::kLaneWidth;
  const double total = p.actuation + p.kinematics + p.contacts + p.mass + p.bias + p.solve + p.integrate + p.outputs;
  // shares of the step (%) and the wall ns per env physics step
  auto pct = [&](double s) { return 100.0 * s / total; };
  state.counters["actuation%"] = pct(p.actuation);
  state.counters["kinematics%"] = pct(p.kinematics);
  state.counters["contacts%"] = pct(p.contacts);
  state.counters["mass%"] = pct(p.mass);
  state.counters["bias%"] = pct(p.bias);
  state.counters["solve%"] = pct(p.solve);
  state.counters["integrate%"] = pct(p.integrate);
  state.counters["outputs%"] = pct(p.outputs);
  state.counters["wall_ns/env_step"] = 1e9 * total / env_steps;
  state.counters["fcl/env_step"] = double(p.fcl_calls) / env_steps;
  state.SetLabel(scene_name(scene));
}
BENCHMARK(BM_Profile)->DenseRange(0, 2)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);

// one env in the scalar float path with detection
void BM_ScalarFloat(benchmark::State& state) {
  const int scene = int(state.range(0));
  const sim::Model& m = anymal();
  sim::SimParams sp;
  sim::ContactLayout lay(m, sp.contact);
  sim::Params<float> p;
  sim::State<float> s(m, lay);
  sim::StepWorkspace<float> ws(m, lay);
  sim::CollisionWorkspace cws(m, lay, sp.contact, 0.1);
  const sim::Heightfield& hf = scene_field(scene);
  const std::vector<double> qd = robot::anymal_d_default_joint_angles(m);
  std::vector<float> target(qd.begin(), qd.end());
  const double x = 1.3, y = 0.4;
  s.q[0] = float(x), s.q[1] = float(y), s.q[2] = float(hf.height(x, y) + robot::anymal_d_spawn_height);
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = target[j];
  for (int k = 0; k < 100; ++k)
    sim::step(m, sp, lay, hf, p, s, ws, cws, sim::Drive::JointTarget, target.data());
  for (auto _ : state) {
    sim::step(m, sp, lay, hf, p, s, ws, cws, sim::Drive::JointTarget, target.data());
    benchmark::ClobberMemory();
  }
  state.counters["phys_steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(scene_name(scene));
}
BENCHMARK(BM_ScalarFloat)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
