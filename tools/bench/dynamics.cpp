// Per-call cost of the reference dynamics on ANYmal D (nq = 19, nv = 18), double and float:
//   herd_bench_dynamics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "sim/dynamics.h"
#include "sim/integrate.h"
#include "sim/kinematics.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  return m;
}

// a fixed random state (unit quaternion, joint angles within +-1 rad) in S
template <class S>
struct Inputs {
  std::vector<S> q, v, tau, out, M;
  explicit Inputs(const sim::Model& m) : q(m.nq), v(m.nv), tau(m.nv), out(m.nv), M(m.nv * m.nv) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double quat[4] = {u(rng), u(rng), u(rng), u(rng)}, n = 0;
    for (double x : quat) n += x * x;
    for (int i = 0; i < 3; ++i) q[i] = S(u(rng));
    for (int i = 0; i < 4; ++i) q[3 + i] = S(quat[i] / std::sqrt(n));
    for (int j = 0; j < m.njnt; ++j) q[7 + j] = S(u(rng));
    for (S& x : v) x = S(u(rng));
    for (S& x : tau) x = S(10.0 * u(rng));
  }
};

template <class S>
void BM_ForwardKinematics(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::Kinematics<S> k(m);
  Inputs<S> in(m);
  for (auto _ : state) {
    sim::forward_kinematics(m, k, in.q.data(), in.v.data());
    benchmark::DoNotOptimize(k.X_world.data());
    benchmark::ClobberMemory();
  }
}

template <class S>
void BM_Rnea(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::Workspace<S> ws(m);
  Inputs<S> in(m);
  for (auto _ : state) {
    sim::rnea(m, ws, in.q.data(), in.v.data(), in.tau.data(), in.out.data());
    benchmark::DoNotOptimize(in.out.data());
    benchmark::ClobberMemory();
  }
}

template <class S>
void BM_CrbaFactor(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::Workspace<S> ws(m);
  Inputs<S> in(m);
  for (auto _ : state) {
    sim::crba(m, ws, in.q.data(), in.M.data());
    sim::ltdl_factor(m, ws, in.M.data());
    benchmark::DoNotOptimize(in.M.data());
    benchmark::ClobberMemory();
  }
}

template <class S>
void BM_Aba(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::Workspace<S> ws(m);
  Inputs<S> in(m);
  for (auto _ : state) {
    sim::aba(m, ws, in.q.data(), in.v.data(), in.tau.data(), in.out.data());
    benchmark::DoNotOptimize(in.out.data());
    benchmark::ClobberMemory();
  }
}

// one semi-implicit Euler step (ABA + position update)
template <class S>
void BM_EulerStep(benchmark::State& state) {
  const sim::Model& m = anymal();
  sim::Workspace<S> ws(m);
  Inputs<S> in(m);
  for (auto _ : state) {
    sim::semi_implicit_euler(m, in.q.data(), in.v.data(), ws, in.tau.data(), S(1e-6));
    benchmark::DoNotOptimize(in.q.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK_TEMPLATE(BM_ForwardKinematics, double);
BENCHMARK_TEMPLATE(BM_ForwardKinematics, float);
BENCHMARK_TEMPLATE(BM_Rnea, double);
BENCHMARK_TEMPLATE(BM_Rnea, float);
BENCHMARK_TEMPLATE(BM_CrbaFactor, double);
BENCHMARK_TEMPLATE(BM_CrbaFactor, float);
BENCHMARK_TEMPLATE(BM_Aba, double);
BENCHMARK_TEMPLATE(BM_Aba, float);
BENCHMARK_TEMPLATE(BM_EulerStep, double);
BENCHMARK_TEMPLATE(BM_EulerStep, float);

BENCHMARK_MAIN();
