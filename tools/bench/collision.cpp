// Contact-path cost per env-step for ANYmal D near the ground (stand pose with random noise):
//   herd_bench_collision --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Detect/<terrain>:        detect_contacts<double> (feet by the sphere fast path, bodies by FCL after the cull)
// DetectNoPrefilter/<terrain>: Detect without the separation tests before FCL (FclWorkspace::prefilter)
// DetectFloat/<terrain>:   the same stage in float (bodies still by FCL in double)
// FclOnly/<terrain>:       detect_contacts_fcl, every primitive through the FCL path, culled
// FclOnlyNoCull/<terrain>: every primitive through the FCL path, no cull
// SphereFastPath/1, /0:    one foot, the fast path alone (rough level 3), block for max_margin / margin
// SphereFcl:               one foot through the FCL path (its patch, FCL's point-triangle projection)
// terrains: 0 = rough level 3, 1 = stairs_up level 2, 2 = flat. Counters: contacts, body geoms
// handed to FCL (fcl_calls) and fcl::collide + fcl::distance calls (fcl_narrow) per step. The poses
// carry no velocity: the feet's margin is ContactParams::margin (the block is sized for max_margin,
// as in the step). Report medians of CPU time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/collision_fcl.h"
#include "sim/kinematics.h"
#include "terrain/generators.h"

namespace {

constexpr int kPoses = 256;

struct Scene {
  sim::Model m = robot::load_anymal_d();
  sim::ContactParams p;
  sim::ContactLayout layout{m, p};
  sim::Heightfield hf;
  std::vector<sim::Kinematics<double>> kd;
  std::vector<sim::Kinematics<float>> kf;

  explicit Scene(int terrain) {
    terrain::GeneratorParams gp;
    gp.half_size = 8.0;
    std::mt19937_64 trng(7);
    hf = terrain == 0   ? terrain::generate(gp, terrain::TerrainType::Rough, 3, trng)
         : terrain == 1 ? terrain::generate(gp, terrain::TerrainType::StairsUp, 2, trng)
                        : terrain::flat_field(gp);
    // the stand height: lowest foot centre one radius above flat ground
    std::vector<double> q(m.nq, 0.0);
    q[3] = 1.0;
    const std::vector<double> j = robot::anymal_d_default_joint_angles(m);
    for (int i = 0; i < m.njnt; ++i) q[7 + i] = j[i];
    sim::Kinematics<double> k0(m);
    sim::forward_kinematics(m, k0, q.data());
    double lo = 1e9;
    for (int g : layout.sphere_geoms) lo = std::min(lo, sim::geom_pose(m, k0, g).p.z);
    const double stand = -(lo - robot::anymal_d_foot_radius);
    // random poses: rough anywhere in +-3 m, stairs from the platform edge over the first steps
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int n = 0; n < kPoses; ++n) {
      std::vector<double> qn = q;
      qn[0] = terrain == 1 ? 2.0 + 0.8 * u(rng) : 3.0 * u(rng);
      qn[1] = terrain == 1 ? 0.5 * u(rng) : 3.0 * u(rng);
      qn[2] = stand + double(hf.height(qn[0], qn[1])) + 0.02 * u(rng);
      // small roll and pitch, any yaw
      const double yaw = M_PI * u(rng), roll = 0.1 * u(rng), pitch = 0.1 * u(rng);
      const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cr = std::cos(roll / 2), sr = std::sin(roll / 2);
      const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
      qn[3] = cr * cp * cy + sr * sp * sy;
      qn[4] = sr * cp * cy - cr * sp * sy;
      qn[5] = cr * sp * cy + sr * cp * sy;
      qn[6] = cr * cp * sy - sr * sp * cy;
      for (int i = 0; i < m.njnt; ++i) qn[7 + i] += 0.15 * u(rng);
      kd.emplace_back(m);
      sim::forward_kinematics(m, kd.back(), qn.data());
      std::vector<float> qf(qn.begin(), qn.end());
      kf.emplace_back(m);
      sim::forward_kinematics(m, kf.back(), qf.data());
    }
  }
};

Scene& scene(int terrain) {
  static Scene rough(0), stairs(1), flat(2);
  return terrain == 0 ? rough : terrain == 1 ? stairs : flat;
}

template <class S>
int active(const std::vector<sim::Contact<S>>& slots) {
  int n = 0;
  for (const auto& c : slots) n += bool(c.active);
  return n;
}

void detect(benchmark::State& state, bool prefilter) {
  Scene& s = scene(int(state.range(0)));
  sim::CollisionWorkspace ws(s.m, s.layout, s.p, s.hf.res());
  ws.fcl->prefilter = prefilter;
  std::vector<sim::Contact<double>> slots(s.layout.nslot);
  long i = 0, contacts = 0, calls = 0;
  const long narrow0 = ws.fcl->narrow_calls;
  for (auto _ : state) {
    sim::detect_contacts(s.m, s.layout, s.p, ws, s.kd[i % kPoses], s.hf, slots.data());
    benchmark::DoNotOptimize(slots.data());
    contacts += active(slots);
    calls += ws.fcl_calls;
    ++i;
  }
  state.counters["contacts"] = benchmark::Counter(double(contacts) / double(i));
  state.counters["fcl_calls"] = benchmark::Counter(double(calls) / double(i));
  state.counters["fcl_narrow"] = benchmark::Counter(double(ws.fcl->narrow_calls - narrow0) / double(i));
}
void BM_Detect(benchmark::State& state) { detect(state, true); }
void BM_DetectNoPrefilter(benchmark::State& state) { detect(state, false); }

void BM_DetectFloat(benchmark::State& state) {
  Scene& s = scene(int(state.range(0)));
  sim::CollisionWorkspace ws(s.m, s.layout, s.p, s.hf.res());
  std::vector<sim::Contact<float>> slots(s.layout.nslot);
  long i = 0, contacts = 0;
  for (auto _ : state) {
    sim::detect_contacts(s.m, s.layout, s.p, ws, s.kf[i % kPoses], s.hf, slots.data());
    benchmark::DoNotOptimize(slots.data());
    contacts += active(slots);
    ++i;
  }
  state.counters["contacts"] = benchmark::Counter(double(contacts) / double(i));
}

void fcl_only(benchmark::State& state, bool cull) {
  Scene& s = scene(int(state.range(0)));
  sim::CollisionWorkspace ws(s.m, s.layout, s.p, s.hf.res());
  std::vector<sim::Contact<double>> slots(s.layout.nslot);
  long i = 0, contacts = 0;
  for (auto _ : state) {
    sim::detect_contacts_fcl(s.m, s.layout, s.p, ws, s.kd[i % kPoses], s.hf, slots.data(), cull);
    benchmark::DoNotOptimize(slots.data());
    contacts += active(slots);
    ++i;
  }
  state.counters["contacts"] = benchmark::Counter(double(contacts) / double(i));
}
void BM_FclOnly(benchmark::State& state) { fcl_only(state, true); }
void BM_FclOnlyNoCull(benchmark::State& state) { fcl_only(state, false); }

void BM_SphereFastPath(benchmark::State& state) {
  Scene& s = scene(0);
  const int g = s.layout.sphere_geoms[0];
  // Arg 1: the block for max_margin (3 x 3 cells, the step's); Arg 0: for margin alone (2 x 2)
  const double mg = state.range(0) ? s.p.max_margin : s.p.margin;
  const int cells = sim::sphere_block_cells(robot::anymal_d_foot_radius, mg, s.hf.res());
  sim::Contact<double> c;
  long i = 0;
  for (auto _ : state) {
    const sim::Pose<double> X = sim::geom_pose(s.m, s.kd[i % kPoses], g);
    sim::sphere_heightfield_contact(s.hf, cells, X.p, robot::anymal_d_foot_radius, s.p.margin, c);
    benchmark::DoNotOptimize(c);
    ++i;
  }
}

void BM_SphereFcl(benchmark::State& state) {
  Scene& s = scene(0);
  const int g = s.layout.sphere_geoms[0];
  sim::CollisionWorkspace ws(s.m, s.layout, s.p, s.hf.res());
  sim::Contact<double> c;
  long i = 0;
  for (auto _ : state) {
    const sim::Pose<double> X = sim::geom_pose(s.m, s.kd[i % kPoses], g);
    benchmark::DoNotOptimize(sim::fcl_geom_contacts(s.m, s.p, *ws.fcl, g, X, s.hf, true, &c, 1));
    benchmark::DoNotOptimize(c);
    ++i;
  }
}

BENCHMARK(BM_Detect)->Arg(2)->Arg(0)->Arg(1);
BENCHMARK(BM_DetectNoPrefilter)->Arg(2)->Arg(0)->Arg(1);
BENCHMARK(BM_DetectFloat)->Arg(2)->Arg(0)->Arg(1);
BENCHMARK(BM_FclOnly)->Arg(2)->Arg(0)->Arg(1);
BENCHMARK(BM_FclOnlyNoCull)->Arg(2)->Arg(0)->Arg(1);
BENCHMARK(BM_SphereFastPath)->Arg(1)->Arg(0);
BENCHMARK(BM_SphereFcl);

}  // namespace

BENCHMARK_MAIN();
