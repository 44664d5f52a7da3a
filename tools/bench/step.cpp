// Cost of one physics step of ANYmal D standing (DC motor at the default pose), double and float:
//   herd_bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// BM_Step/flat, BM_Step/rough: the whole step (sim::step) with terrain detection on a flat field
// and on a rough one (terrain::random_uniform_field, 0.10 m: level 3 of SPEC §3), robot settled 2 s.
// BM_StepGivenContacts: every stage but detection (actuation, kinematics, CRBA + LTDL, RNEA, the
// contact solve with all 4 + 8 slots, integration), the feet on z = 0 found by an inline
// sphere-plane test each step (a few ns). The solve does the same work whatever the slots hold.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "robot/anymal_d.h"
#include "sim/step.h"
#include "terrain/generators.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// foot spheres against the plane z = 0 (the sphere slots); body slots left empty
template <class S>
void feet_on_flat_ground(const sim::Model& m, const sim::ContactLayout& lay, double margin,
                         sim::StepWorkspace<S>& ws) {
  for (size_t k = 0; k < lay.sphere_geoms.size(); ++k) {
    const int g = lay.sphere_geoms[k];
    const sim::Pose<S>& X = ws.dyn.kin.X_world[m.geom_body[g]];
    const sim::Vec3<S> c =
        sim::transform_point(X, sim::Vec3<S>{S(m.geom_pos[g][0]), S(m.geom_pos[g][1]), S(m.geom_pos[g][2])});
    const S dist = c.z - S(m.geom_size[g][0]);
    // a plane has no second face: the sphere's other slots stay inactive
    ws.contacts[lay.sphere_slot(int(k))] = {{c.x, c.y, S(0)}, {S(0), S(0), S(1)}, -dist, m.geom_body[g], g, dist < S(margin)};
    for (int j = 1; j < lay.sphere_contacts; ++j)
      ws.contacts[lay.sphere_slot(int(k), j)] = {{c.x, c.y, S(0)}, {S(0), S(0), S(1)}, S(0), m.geom_body[g], g, false};
  }
}

template <class S>
void BM_StepGivenContacts(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::SimParams sp;
  sim::ContactLayout lay(m, sp.contact);
  sim::Params<S> p;
  sim::State<S> s(m, lay);
  sim::StepWorkspace<S> ws(m, lay);
  const std::vector<double> qd = robot::anymal_d_default_joint_angles(m);
  std::vector<S> target(qd.begin(), qd.end());
  s.q[2] = S(0.57);
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = target[j];
  auto one = [&] {
    sim::stage_kinematics(m, sp, p, s, ws);
    feet_on_flat_ground(m, lay, sp.contact.margin, ws);
    sim::step_given_contacts(m, sp, p, s, ws, sim::Drive::JointTarget, target.data());
  };
  for (int k = 0; k < 400; ++k) one();  // settle: 2 s
  for (auto _ : state) {
    one();
    benchmark::DoNotOptimize(s.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

// state.range(0): 0 flat, 1 rough (max height 0.10 m)
template <class S>
void BM_Step(benchmark::State& state) {
  const sim::Model& m = anymal();
  terrain::GeneratorParams gp;
  gp.half_size = 8.0;
  std::mt19937_64 rng(7);
  const sim::Heightfield hf =
      state.range(0) == 0 ? terrain::flat_field(gp) : terrain::random_uniform_field(gp, 0.10, rng);
  sim::SimParams sp;
  sim::ContactLayout lay(m, sp.contact);
  sim::CollisionWorkspace cws(m, lay, sp.contact, hf.res());
  sim::Params<S> p;
  sim::State<S> s(m, lay);
  sim::StepWorkspace<S> ws(m, lay);
  const std::vector<double> qd = robot::anymal_d_default_joint_angles(m);
  std::vector<S> target(qd.begin(), qd.end());
  s.q[2] = S(0.57 + hf.height(0.0, 0.0));
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = target[j];
  for (int k = 0; k < 400; ++k)
    sim::step(m, sp, lay, hf, p, s, ws, cws, sim::Drive::JointTarget, target.data());  // settle: 2 s
  for (auto _ : state) {
    sim::step(m, sp, lay, hf, p, s, ws, cws, sim::Drive::JointTarget, target.data());
    benchmark::DoNotOptimize(s.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Step, double)->Arg(0)->Arg(1)->ArgName("rough");
BENCHMARK_TEMPLATE(BM_Step, float)->Arg(0)->Arg(1)->ArgName("rough");
BENCHMARK_TEMPLATE(BM_StepGivenContacts, double);
BENCHMARK_TEMPLATE(BM_StepGivenContacts, float);

BENCHMARK_MAIN();
