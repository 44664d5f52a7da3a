#include "sim/integrate.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "sim/reference/cvode.h"
#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "tests/sim/test_models.h"

namespace {

using sim::Model;

// a value for RecordProperty in scientific notation
std::string fmt_e(double x) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3e", x);
  return b;
}

using MjModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;
using MjDataPtr = std::unique_ptr<mjData, void (*)(mjData*)>;

MjModelPtr load(const Model& m) {
  char err[1000] = "";
  MjModelPtr mm(sim::test::load_mujoco(m, err, sizeof(err)), mj_deleteModel);
  EXPECT_TRUE(mm) << err;
  return mm;
}

// integrate_position is MuJoCo's mj_integratePos (free joint: world position, body-frame rotation)
TEST(Integrate, PositionMatchesMujoco) {
  Model m = sim::test::random_tree(4, 6);
  MjModelPtr mm = load(m);
  ASSERT_TRUE(mm);
  auto s = sim::test::random_state(m, 3, 5.0);
  std::vector<double> qj = s.q;
  mj_integratePos(mm.get(), qj.data(), s.v.data(), 0.01);
  auto q = s.q;
  sim::integrate_position(m, q.data(), s.v.data(), 0.01);
  for (int i = 0; i < m.nq; ++i) EXPECT_NEAR(q[i], qj[i], 1e-14) << "q[" << i << "]";
}

// one semi-implicit Euler step is MuJoCo's Euler step (no damping, no contacts)
TEST(Integrate, EulerStepMatchesMujoco) {
  Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  MjModelPtr mm = load(m);
  ASSERT_TRUE(mm);
  mm->opt.integrator = mjINT_EULER;
  mm->opt.timestep = 0.002;
  MjDataPtr d(mj_makeData(mm.get()), mj_deleteData);
  auto s = sim::test::random_state(m, 8, 2.0, 3.0);
  for (int i = 0; i < m.nq; ++i) d->qpos[i] = s.q[i];
  for (int i = 0; i < m.nv; ++i) d->qvel[i] = s.v[i], d->qfrc_applied[i] = s.tau[i];
  for (int k = 0; k < 10; ++k) mj_step(mm.get(), d.get());
  auto q = s.q, v = s.v;
  sim::semi_implicit_euler(m, q, v, s.tau, 0.002, 10);
  for (int i = 0; i < m.nq; ++i) EXPECT_NEAR(q[i], d->qpos[i], 1e-10) << "q[" << i << "]";
  for (int i = 0; i < m.nv; ++i) EXPECT_NEAR(v[i], d->qvel[i], 1e-8) << "v[" << i << "]";
}

// semi-implicit Euler converges to the CVODE trajectory at first order: the error halves with dt
TEST(Integrate, EulerConvergesAtFirstOrder) {
  Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  auto s = sim::test::random_state(m, 21, 1.0, 2.0);
  const double T = 0.2;
  std::vector<double> times{T};
  auto ref = sim::reference::simulate(
      m, s.q, s.v,
      [&](double, std::span<const double>, std::span<const double>, std::span<double> tau) {
        for (int i = 0; i < m.nv; ++i) tau[i] = s.tau[i];
      },
      times);
  std::vector<double> err;
  for (int n : {250, 500, 1000, 2000}) {
    auto q = s.q, v = s.v;
    sim::semi_implicit_euler(m, q, v, s.tau, T / n, n);
    double e = 0;
    for (int i = 0; i < m.nq; ++i) e = std::max(e, std::fabs(q[i] - ref[0].q[i]));
    for (int i = 0; i < m.nv; ++i) e = std::max(e, std::fabs(v[i] - ref[0].v[i]) * T);
    err.push_back(e);
    RecordProperty("error_steps_" + std::to_string(n), fmt_e(e));
  }
  for (size_t k = 1; k < err.size(); ++k) {
    double ratio = err[k - 1] / err[k];
    EXPECT_GE(ratio, 1.8) << "dt halving " << k << " errors " << err[k - 1] << " " << err[k];
    EXPECT_LE(ratio, 2.2) << "dt halving " << k << " errors " << err[k - 1] << " " << err[k];
  }
}

// the float step agrees with the double step to float precision and keeps a unit quaternion
TEST(Integrate, FloatAgreesWithDouble) {
  Model m = sim::test::anymal_shaped(4);
  auto s = sim::test::random_state(m, 2, 1.0, 2.0);
  std::vector<float> qf(s.q.begin(), s.q.end()), vf(s.v.begin(), s.v.end()), tf(s.tau.begin(), s.tau.end());
  sim::Workspace<float> wf(m);
  for (int k = 0; k < 20; ++k) sim::semi_implicit_euler(m, qf.data(), vf.data(), wf, tf.data(), 0.001f);
  auto q = s.q, v = s.v;
  sim::semi_implicit_euler(m, q, v, s.tau, 0.001, 20);
  for (int i = 0; i < m.nq; ++i) EXPECT_NEAR(qf[i], q[i], 1e-4 * std::max(1.0, std::fabs(q[i])));
  for (int i = 0; i < m.nv; ++i) EXPECT_NEAR(vf[i], v[i], 1e-3 * std::max(1.0, std::fabs(v[i])));
  double n = 0;
  for (int i = 3; i < 7; ++i) n += double(qf[i]) * qf[i];
  EXPECT_NEAR(n, 1.0, 1e-6);
}

TEST(Integrate, RejectsBadInput) {
  Model m = sim::test::random_tree(1, 3);
  auto s = sim::test::random_state(m, 1);
  EXPECT_THROW(sim::semi_implicit_euler(m, s.q, s.v, s.tau, -0.1, 1), std::invalid_argument);
  EXPECT_THROW(sim::semi_implicit_euler(m, s.q, s.v, s.tau, NAN, 1), std::invalid_argument);
  std::vector<double> short_tau(2, 0.0);
  EXPECT_THROW(sim::semi_implicit_euler(m, s.q, s.v, short_tau, 0.1, 1), std::invalid_argument);
}

}  // namespace
