// Throughput of the lane step: ANYmal D standing on flat ground (DC motor at the default pose), W envs
// per block (sim::Lane), blocks split across threads by sim::ThreadPool's fixed partition:
//   herd_bench_engine --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// BM_Blocks/<envs>/<threads>: physics steps of <envs> envs (every stage but terrain detection: the feet
// against z = 0 by an inline sphere-plane test in lanes; 4 sphere slots + 8 empty body slots, which
// the solver treats as it does in the full step); counter env_steps/s.
// BM_Stage/<k>: one block, one stage (0 actuation+kinematics, 1 contacts, 2 mass, 3 bias, 4 solve,
// 5 integrate) with the others run outside the timed region (where the time goes).
// BM_ScalarFloat: one env in the scalar float path, for the lane speed-up.
// Counter bytes_per_env: State + StepWorkspace heap bytes of a block / W.
#include <benchmark/benchmark.h>

#include <vector>

#include "robot/anymal_d.h"
#include "sim/aosoa.h"
#include "sim/lane.h"
#include "sim/step.h"
#include "sim/thread_pool.h"

namespace {

using sim::Lane;

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// foot spheres against z = 0 (sphere slots; body slots left empty)
template <class S>
void feet_on_flat_ground(const sim::Model& m, const sim::ContactLayout& lay, double margin,
                         sim::StepWorkspace<S>& ws) {
  for (size_t k = 0; k < lay.sphere_geoms.size(); ++k) {
    const int g = lay.sphere_geoms[k];
    const sim::Pose<S>& X = ws.dyn.kin.X_world[m.geom_body[g]];
    const sim::Vec3<S> c =
        sim::transform_point(X, sim::Vec3<S>{S(m.geom_pos[g][0]), S(m.geom_pos[g][1]), S(m.geom_pos[g][2])});
    const S dist = c.z - S(m.geom_size[g][0]);
    ws.contacts[k] = {{c.x, c.y, S(0)}, {S(0), S(0), S(1)}, S(0) - dist, m.geom_body[g], g, dist < S(margin)};
  }
}

template <class T>
size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

// heap bytes of a block's State and StepWorkspace
size_t block_bytes(const sim::State<Lane>& s, const sim::StepWorkspace<Lane>& w) {
  const sim::Workspace<Lane>& d = w.dyn;
  const sim::Kinematics<Lane>& k = d.kin;
  return bytes(s.q) + bytes(s.v) + bytes(s.impulse) + bytes(k.tree.X_tree) + bytes(k.tree.axis) +
         bytes(k.tree.type) + bytes(k.tree.inertia) + bytes(k.X_parent) + bytes(k.X_world) + bytes(k.v) +
         bytes(d.dof_parent) + bytes(d.a) + bytes(d.c) + bytes(d.f) + bytes(d.pA) + bytes(d.U) + bytes(d.Ic) +
         bytes(d.IA) + bytes(d.D) + bytes(d.u) + bytes(d.qacc) + bytes(w.tau) + bytes(w.contacts) + bytes(w.M) +
         bytes(w.bias) + bytes(w.vstar) + bytes(w.t1) + bytes(w.t2) + bytes(w.J) + bytes(w.MinvJt) + bytes(w.A) +
         bytes(w.b) + bytes(w.target) + bytes(w.lambda) + bytes(w.slot_force) + bytes(w.body_force) +
         bytes(w.normal_force) + sizeof(sim::State<Lane>) + sizeof(sim::StepWorkspace<Lane>);
}

// n envs in blocks standing at the default pose, with per-part workspaces
struct Batch {
  Batch(int envs, int threads)
      : sp(), lay(anymal(), sp.contact), pool(threads), nblock(sim::block_count(envs)) {
    const sim::Model& m = anymal();
    const std::vector<double> qd = robot::anymal_d_default_joint_angles(m);
    for (int j = 0; j < m.njnt; ++j) target.push_back(Lane(qd[j]));
    for (int b = 0; b < nblock; ++b) {
      states.emplace_back(m, lay);
      params.emplace_back();
      states.back().q[2] = Lane(0.57);
      for (int j = 0; j < m.njnt; ++j) states.back().q[7 + j] = target[j];
    }
    for (int p = 0; p < threads; ++p) ws.emplace_back(m, lay);
  }
  void step_block(int part, int b) {
    const sim::Model& m = anymal();
    sim::StepWorkspace<Lane>& w = ws[part];
    sim::stage_kinematics(m, sp, params[b], states[b], w);
    feet_on_flat_ground(m, lay, sp.contact.margin, w);
    sim::step_given_contacts(m, sp, params[b], states[b], w, sim::Drive::JointTarget, target.data());
  }
  void step() {
    auto fn = [this](int part, int b0, int b1) {
      for (int b = b0; b < b1; ++b) step_block(part, b);
    };
    pool.run(nblock, fn);
  }
  sim::SimParams sp;
  sim::ContactLayout lay;
  sim::ThreadPool pool;
  int nblock;
  std::vector<Lane> target;
  std::vector<sim::State<Lane>> states;
  std::vector<sim::Params<Lane>> params;
  std::vector<sim::StepWorkspace<Lane>> ws;
};

void BM_Blocks(benchmark::State& state) {
  const int envs = int(state.range(0)), threads = int(state.range(1));
  Batch batch(envs, threads);
  for (int k = 0; k < 100; ++k) batch.step();  // settle (0.5 s) and warm up
  for (auto _ : state) {
    batch.step();
    benchmark::ClobberMemory();
  }
  state.counters["env_steps/s"] =
      benchmark::Counter(double(state.iterations()) * batch.nblock * sim::kLaneWidth, benchmark::Counter::kIsRate);
  state.counters["bytes_per_env"] = double(block_bytes(batch.states[0], batch.ws[0])) / sim::kLaneWidth;
  state.counters["lanes"] = sim::kLaneWidth;
}
BENCHMARK(BM_Blocks)->Args({1024, 1})->Args({1024, 2})->Args({4096, 1})->Args({4096, 2})->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_Stage(benchmark::State& state) {
  const int stage = int(state.range(0));
  const sim::Model& m = anymal();
  Batch batch(sim::kLaneWidth, 1);
  for (int k = 0; k < 100; ++k) batch.step();
  sim::State<Lane>& s = batch.states[0];
  sim::Params<Lane>& p = batch.params[0];
  sim::StepWorkspace<Lane>& w = batch.ws[0];
  const sim::SimParams& sp = batch.sp;
  for (auto _ : state) {
    state.PauseTiming();
    sim::State<Lane> saved = s;
    state.ResumeTiming();
    if (stage == 0) {
      sim::stage_actuation(m, sp, p, s, w, sim::Drive::JointTarget, batch.target.data());
      sim::stage_kinematics(m, sp, p, s, w);
    } else if (stage == 1) {
      feet_on_flat_ground(m, batch.lay, sp.contact.margin, w);
    } else if (stage == 2) {
      sim::stage_mass(m, s, w);
    } else if (stage == 3) {
      sim::stage_bias(m, sp, s, w);
    } else if (stage == 4) {
      sim::solve_contacts(m, sp.solver, Lane(sp.dt), p, s, w);
    } else {
      sim::stage_integrate(m, sp, s);
    }
    benchmark::ClobberMemory();
    state.PauseTiming();
    s = saved;  // every iteration times the stage on the same settled state
    state.ResumeTiming();
  }
  state.counters["env_stage/s"] =
      benchmark::Counter(double(state.iterations()) * sim::kLaneWidth, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Stage)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

void BM_ScalarFloat(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::SimParams sp;
  sim::ContactLayout lay(m, sp.contact);
  sim::Params<float> p;
  sim::State<float> s(m, lay);
  sim::StepWorkspace<float> ws(m, lay);
  const std::vector<double> qd = robot::anymal_d_default_joint_angles(m);
  std::vector<float> target(qd.begin(), qd.end());
  s.q[2] = 0.57f;
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = target[j];
  auto one = [&] {
    sim::stage_kinematics(m, sp, p, s, ws);
    feet_on_flat_ground(m, lay, sp.contact.margin, ws);
    sim::step_given_contacts(m, sp, p, s, ws, sim::Drive::JointTarget, target.data());
  };
  for (int k = 0; k < 100; ++k) one();
  for (auto _ : state) {
    one();
    benchmark::ClobberMemory();
  }
  state.counters["env_steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ScalarFloat)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
