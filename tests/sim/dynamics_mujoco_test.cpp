// Herd's rigid-body dynamics against MuJoCo 2.2.2 on ANYmal D (Herd's description, exported as MJCF):
// total mass, mass matrix (CRBA vs mj_fullM), forward dynamics (ABA vs mj_forward with qfrc_applied)
// 2 s trajectories (Herd's CVODE reference vs MuJoCo's RK4 at dt 1e-4) and Herd's semi-implicit
// Euler step vs MuJoCo's Euler integrator (the same discrete scheme). Contacts, limits,
// actuation and passive forces are off in MuJoCo: Herd's smooth dynamics have none of them.
// Both sides use MuJoCo's coordinates (sim/model.h), so q, v, tau and M compare index for index.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/mjcf.h"
#include "sim/dynamics.h"
#include "sim/integrate.h"
#include "sim/reference/cvode.h"
#include "tests/support/mujoco_util.h"

namespace {

using test_support::MjDataPtr;
using test_support::MjModelPtr;

struct Fixture {
  sim::Model model;
  MjModelPtr mj;
};

// Herd's ANYmal D and its MuJoCo twin with every non-smooth or extra force disabled
Fixture anymal(robot::MjcfIntegrator integrator = robot::MjcfIntegrator::Euler, double timestep = 0.005) {
  Fixture f{robot::load_anymal_d(), nullptr};
  robot::MjcfOptions o;
  o.contacts = false;
  o.joint_limits = false;
  o.integrator = integrator;
  o.timestep = timestep;
  f.mj = test_support::load_xml_string(robot::to_mjcf(f.model, o));
  f.mj->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_ACTUATION |
                            mjDSBL_PASSIVE | mjDSBL_FRICTIONLOSS;
  return f;
}

// a random state: position in a 2 m box, uniform random unit quaternion, joints inside their
// limits (or [-pi, pi] when unlimited), velocities uniform in [-1, 1]
struct Sampler {
  std::mt19937_64 rng;
  explicit Sampler(uint64_t seed) : rng(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

  std::vector<double> q(const sim::Model& m) {
    std::vector<double> q(m.nq);
    for (int k = 0; k < 3; ++k) q[k] = uniform(-1.0, 1.0);
    std::normal_distribution<double> n(0.0, 1.0);
    double s = 0.0;
    for (int k = 3; k < 7; ++k) s += (q[k] = n(rng)) * q[k];
    for (int k = 3; k < 7; ++k) q[k] /= std::sqrt(s);
    for (int j = 0; j < m.njnt; ++j)
      q[7 + j] = m.jnt_limited[j] ? uniform(m.jnt_lower[j], m.jnt_upper[j]) : uniform(-M_PI, M_PI);
    return q;
  }
  std::vector<double> v(const sim::Model& m, double scale = 1.0) {
    std::vector<double> v(m.nv);
    for (double& x : v) x = uniform(-scale, scale);
    return v;
  }
  // base force (N, world) and moment (N m, base frame), joint torques (N m)
  std::vector<double> tau(const sim::Model& m, double force, double moment, double joint) {
    std::vector<double> t(m.nv);
    for (int k = 0; k < 3; ++k) t[k] = uniform(-force, force);
    for (int k = 3; k < 6; ++k) t[k] = uniform(-moment, moment);
    for (int k = 6; k < m.nv; ++k) t[k] = uniform(-joint, joint);
    return t;
  }
};

double rel_error(const std::vector<double>& herd, const double* mujoco) {
  double d = 0.0, r = 0.0;
  for (size_t i = 0; i < herd.size(); ++i) {
    d += (herd[i] - mujoco[i]) * (herd[i] - mujoco[i]);
    r += mujoco[i] * mujoco[i];
  }
  return std::sqrt(d / r);
}

void set_state(const mjModel* mj, mjData* d, const std::vector<double>& q, const std::vector<double>& v,
               const std::vector<double>& tau) {
  mj_resetData(mj, d);
  for (int k = 0; k < mj->nq; ++k) d->qpos[k] = q[k];
  for (int k = 0; k < mj->nv; ++k) d->qvel[k] = v[k];
  for (int k = 0; k < mj->nv; ++k) d->qfrc_applied[k] = tau[k];
}

}  // namespace

// the same tree and mass in both
TEST(DynamicsMujoco, SameModel) {
  Fixture f = anymal();
  ASSERT_EQ(f.mj->nbody, f.model.nbody + 1);
  ASSERT_EQ(f.mj->nq, f.model.nq);
  ASSERT_EQ(f.mj->nv, f.model.nv);
  EXPECT_EQ(f.model.nv, 18);
  double total = 0.0;
  for (int i = 0; i < f.mj->nbody; ++i) total += f.mj->body_mass[i];
  EXPECT_NEAR(total, f.model.total_mass(), 1e-12 * total);
  EXPECT_NEAR(total, 57.028, 5e-4);  // the upstream figure (SPEC §1: 57.03 kg)
  EXPECT_EQ(f.mj->opt.gravity[2], -9.81);
}

// CRBA vs mj_fullM at 100 random configurations: ||M_herd - M_mj||_F / ||M_mj||_F <= 1e-9
TEST(DynamicsMujoco, MassMatrix) {
  Fixture f = anymal();
  MjDataPtr d(mj_makeData(f.mj.get()));
  Sampler s(1);
  int nv = f.model.nv;
  std::vector<double> full(nv * nv);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> q = s.q(f.model);
    set_state(f.mj.get(), d.get(), q, std::vector<double>(nv, 0.0), std::vector<double>(nv, 0.0));
    mj_forward(f.mj.get(), d.get());
    mj_fullM(f.mj.get(), full.data(), d->qM);
    std::vector<double> M = sim::mass_matrix(f.model, q);
    double e = rel_error(M, full.data());
    worst = std::max(worst, e);
    ASSERT_LE(e, 1e-9) << "configuration " << trial;
  }
  std::printf("[ measured ] mass matrix: max relative Frobenius error %.3g over 100 configurations\n", worst);
}

// ABA vs mj_forward (qfrc_applied = tau) at 100 random (q, v, tau): relative error <= 1e-8
TEST(DynamicsMujoco, ForwardDynamics) {
  Fixture f = anymal();
  MjDataPtr d(mj_makeData(f.mj.get()));
  Sampler s(2);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> q = s.q(f.model), v = s.v(f.model), tau = s.tau(f.model, 50.0, 10.0, 20.0);
    set_state(f.mj.get(), d.get(), q, v, tau);
    mj_forward(f.mj.get(), d.get());
    std::vector<double> qacc = sim::forward_dynamics(f.model, q, v, tau);
    double e = rel_error(qacc, d->qacc);
    worst = std::max(worst, e);
    ASSERT_LE(e, 1e-8) << "state " << trial;
  }
  std::printf("[ measured ] qacc: max relative error %.3g over 100 states\n", worst);
}

// inverse dynamics: Herd's RNEA at MuJoCo's qacc gives back the applied tau
TEST(DynamicsMujoco, InverseDynamicsOfMujocoQacc) {
  Fixture f = anymal();
  MjDataPtr d(mj_makeData(f.mj.get()));
  Sampler s(3);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q = s.q(f.model), v = s.v(f.model), tau = s.tau(f.model, 50.0, 10.0, 20.0);
    set_state(f.mj.get(), d.get(), q, v, tau);
    mj_forward(f.mj.get(), d.get());
    std::vector<double> qacc(d->qacc, d->qacc + f.model.nv);
    std::vector<double> back = sim::inverse_dynamics(f.model, q, v, qacc);
    double e = rel_error(back, tau.data());
    worst = std::max(worst, e);
    ASSERT_LE(e, 1e-8) << "state " << trial;
  }
  std::printf("[ measured ] RNEA(MuJoCo qacc) vs tau: max relative error %.3g over 20 states\n", worst);
}

namespace {

// max |a - b| over q (quaternion sign aligned: q and -q are one rotation) and v
double state_error(const std::vector<double>& q, const std::vector<double>& v, const mjData* d, int nq, int nv) {
  double dot = 0.0;
  for (int k = 3; k < 7; ++k) dot += q[k] * d->qpos[k];
  double sign = dot < 0.0 ? -1.0 : 1.0, e = 0.0;
  for (int k = 0; k < nq; ++k) e = std::max(e, std::abs((k >= 3 && k < 7 ? sign : 1.0) * q[k] - d->qpos[k]));
  for (int k = 0; k < nv; ++k) e = std::max(e, std::abs(v[k] - d->qvel[k]));
  return e;
}

}  // namespace

// 2 s from 4 random states under random constant tau: Herd's CVODE run (ABA right-hand side,
// rtol 1e-12) vs MuJoCo's RK4 at dt 1e-4; max state error <= 1e-6 at t = 0.5, 1, 1.5, 2 s
TEST(DynamicsMujoco, Trajectories) {
  const double dt = 1e-4;
  Fixture f = anymal(robot::MjcfIntegrator::RK4, dt);
  MjDataPtr d(mj_makeData(f.mj.get()));
  Sampler s(4);
  sim::reference::CvodeOptions opt;
  opt.rtol = 1e-12;
  opt.atol = 1e-12;
  double worst = 0.0;
  for (int run = 0; run < 4; ++run) {
    std::vector<double> q = s.q(f.model), v = s.v(f.model), tau = s.tau(f.model, 20.0, 2.0, 0.5);
    set_state(f.mj.get(), d.get(), q, v, tau);
    sim::reference::CvodeIntegrator herd(f.model, q, v, tau, opt);
    int step = 0;
    for (int k = 1; k <= 4; ++k) {
      double t = 0.5 * k;
      for (; step < static_cast<int>(std::lround(t / dt)); ++step) mj_step(f.mj.get(), d.get());
      sim::reference::CvodeSample x = herd.advance_to(t);
      double e = state_error(x.q, x.v, d.get(), f.model.nq, f.model.nv);
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-6) << "run " << run << " t " << t;
    }
  }
  std::printf("[ measured ] trajectories: max state error %.3g (4 runs, 2 s, MuJoCo RK4 dt 1e-4)\n", worst);
}

// Herd's semi-implicit Euler vs MuJoCo's Euler integrator (no damping: the same discrete map)
// for 1 s at dt 0.005 from 4 random states: they agree to rounding
TEST(DynamicsMujoco, SemiImplicitEulerMatchesMujocoEuler) {
  const double dt = 0.005;
  Fixture f = anymal(robot::MjcfIntegrator::Euler, dt);
  MjDataPtr d(mj_makeData(f.mj.get()));
  Sampler s(5);
  double worst = 0.0;
  for (int run = 0; run < 4; ++run) {
    std::vector<double> q = s.q(f.model), v = s.v(f.model), tau = s.tau(f.model, 20.0, 2.0, 0.5);
    set_state(f.mj.get(), d.get(), q, v, tau);
    for (int step = 0; step < 200; ++step) mj_step(f.mj.get(), d.get());
    sim::semi_implicit_euler(f.model, q, v, tau, dt, 200);
    double e = state_error(q, v, d.get(), f.model.nq, f.model.nv);
    worst = std::max(worst, e);
    EXPECT_LE(e, 1e-9) << "run " << run;
  }
  std::printf("[ measured ] semi-implicit Euler vs MuJoCo Euler: max state error %.3g (4 runs, 1 s, dt 0.005)\n",
              worst);
}
