#include "sim/dynamics.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "tests/sim/test_models.h"

namespace {

using sim::Model;

double max_abs(const std::vector<double>& a) {
  double r = 0;
  for (double x : a) r = std::max(r, std::fabs(x));
  return r;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double r = 0;
  for (size_t i = 0; i < a.size(); ++i) r = std::max(r, std::fabs(a[i] - b[i]));
  return r;
}

// models of the suite: random trees of several sizes, an ANYmal-shaped tree, ANYmal D
std::vector<Model> suite() {
  std::vector<Model> ms;
  for (unsigned s = 1; s <= 6; ++s) ms.push_back(sim::test::random_tree(s, 1 + 3 * s));
  ms.push_back(sim::test::anymal_shaped(7));
  ms.push_back(robot::load_urdf(robot::anymal_d_urdf_path()));
  return ms;
}

// ABA equals the CRBA mass matrix solved by the LTDL factor against tau - bias
TEST(Dynamics, AbaMatchesCrbaFactorSolve) {
  for (const Model& m : suite()) {
    for (unsigned k = 0; k < 3; ++k) {
      auto s = sim::test::random_state(m, 100 + k, 2.0, 5.0);
      auto qacc = sim::forward_dynamics(m, s.q, s.v, s.tau);
      auto bias = sim::bias_forces(m, s.q, s.v);
      sim::Workspace<double> ws(m);
      std::vector<double> M(m.nv * m.nv), b(m.nv);
      sim::crba(m, ws, s.q.data(), M.data());
      sim::ltdl_factor(m, ws, M.data());
      for (int i = 0; i < m.nv; ++i) b[i] = s.tau[i] - bias[i];
      sim::ltdl_solve(m, ws, M.data(), b.data());
      EXPECT_LE(max_diff(qacc, b), 1e-10 * std::max(1.0, max_abs(qacc))) << "nbody " << m.nbody;
    }
  }
}

// RNEA inverts ABA: RNEA(q, v, ABA(q, v, tau)) == tau
TEST(Dynamics, RneaInvertsAba) {
  for (const Model& m : suite()) {
    auto s = sim::test::random_state(m, 7, 2.0, 5.0);
    auto qacc = sim::forward_dynamics(m, s.q, s.v, s.tau);
    auto tau = sim::inverse_dynamics(m, s.q, s.v, qacc);
    EXPECT_LE(max_diff(tau, s.tau), 1e-10 * std::max(1.0, max_abs(s.tau))) << "nbody " << m.nbody;
  }
}

// M is symmetric positive definite and its columns are RNEA's response to unit accelerations
TEST(Dynamics, MassMatrixColumnsFromRnea) {
  for (const Model& m : suite()) {
    auto s = sim::test::random_state(m, 11);
    auto M = sim::mass_matrix(m, s.q);
    std::vector<double> zero(m.nv, 0.0);
    auto g = sim::inverse_dynamics(m, s.q, zero, zero);
    for (int i = 0; i < m.nv; ++i) {
      std::vector<double> e(m.nv, 0.0);
      e[i] = 1.0;
      auto col = sim::inverse_dynamics(m, s.q, zero, e);
      for (int r = 0; r < m.nv; ++r) {
        EXPECT_NEAR(M[r * m.nv + i], col[r] - g[r], 1e-10 * std::max(1.0, std::fabs(col[r])));
        EXPECT_NEAR(M[r * m.nv + i], M[i * m.nv + r], 1e-12);
      }
    }
    // Cholesky succeeds: all pivots positive
    std::vector<double> L = M;
    for (int j = 0; j < m.nv; ++j) {
      double d = L[j * m.nv + j];
      for (int k = 0; k < j; ++k) d -= L[j * m.nv + k] * L[j * m.nv + k];
      ASSERT_GT(d, 0.0) << "pivot " << j;
      d = std::sqrt(d);
      L[j * m.nv + j] = d;
      for (int i = j + 1; i < m.nv; ++i) {
        double x = L[i * m.nv + j];
        for (int k = 0; k < j; ++k) x -= L[i * m.nv + k] * L[j * m.nv + k];
        L[i * m.nv + j] = x / d;
      }
    }
  }
}

// the kinetic energy is 1/2 v^T M v
TEST(Dynamics, KineticEnergyIsQuadraticFormOfM) {
  for (const Model& m : suite()) {
    auto s = sim::test::random_state(m, 5, 3.0);
    auto M = sim::mass_matrix(m, s.q);
    double ke = 0;
    for (int r = 0; r < m.nv; ++r)
      for (int c = 0; c < m.nv; ++c) ke += 0.5 * s.v[r] * M[r * m.nv + c] * s.v[c];
    EXPECT_NEAR(sim::energy(m, s.q, s.v).kinetic, ke, 1e-12 * ke);
  }
}

// MuJoCo as the reference: M (mj_fullM), qfrc_bias, qacc (mj_forward), energies
TEST(Dynamics, MatchesMujoco) {
  for (const Model& m : suite()) {
    char err[1000] = "";
    std::unique_ptr<mjModel, void (*)(mjModel*)> mm(sim::test::load_mujoco(m, err, sizeof(err)), mj_deleteModel);
    ASSERT_TRUE(mm) << err;
    mm->opt.enableflags |= mjENBL_ENERGY;
    ASSERT_EQ(mm->nq, m.nq);
    ASSERT_EQ(mm->nv, m.nv);
    std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(mm.get()), mj_deleteData);
    for (unsigned k = 0; k < 3; ++k) {
      auto s = sim::test::random_state(m, 40 + k, 2.0, 5.0);
      // MuJoCo's qpos orders the bodies depth-first; joint ids follow body ids there too
      for (int i = 0; i < m.nq; ++i) d->qpos[i] = s.q[i];
      for (int i = 0; i < m.nv; ++i) d->qvel[i] = s.v[i], d->qfrc_applied[i] = s.tau[i];
      mj_forward(mm.get(), d.get());
      std::vector<double> Mj(m.nv * m.nv);
      mj_fullM(mm.get(), Mj.data(), d->qM);
      auto M = sim::mass_matrix(m, s.q);
      EXPECT_LE(max_diff(M, Mj), 1e-9 * max_abs(Mj)) << "nbody " << m.nbody;
      auto bias = sim::bias_forces(m, s.q, s.v);
      std::vector<double> bj(d->qfrc_bias, d->qfrc_bias + m.nv);
      EXPECT_LE(max_diff(bias, bj), 1e-9 * std::max(1.0, max_abs(bj))) << "nbody " << m.nbody;
      auto qacc = sim::forward_dynamics(m, s.q, s.v, s.tau);
      std::vector<double> aj(d->qacc, d->qacc + m.nv);
      EXPECT_LE(max_diff(qacc, aj), 1e-8 * std::max(1.0, max_abs(aj))) << "nbody " << m.nbody;
      auto e = sim::energy(m, s.q, s.v);
      EXPECT_NEAR(e.potential, d->energy[0], 1e-9 * std::max(1.0, std::fabs(d->energy[0])));
      EXPECT_NEAR(e.kinetic, d->energy[1], 1e-9 * std::max(1.0, d->energy[1]));
    }
  }
}

// bad input is rejected with the offending argument named
TEST(Dynamics, RejectsBadInput) {
  Model m = sim::test::random_tree(3, 4);
  auto s = sim::test::random_state(m, 1);
  std::vector<double> short_v(m.nv - 1, 0.0);
  EXPECT_THROW(sim::forward_dynamics(m, s.q, short_v, s.tau), std::invalid_argument);
  auto bad = s.tau;
  bad[2] = std::nan("");
  try {
    sim::forward_dynamics(m, s.q, s.v, bad);
    FAIL() << "NaN tau accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau[2]"), std::string::npos) << e.what();
  }
  auto q0 = s.q;
  q0[3] = q0[4] = q0[5] = q0[6] = 0.0;
  EXPECT_THROW(sim::mass_matrix(m, q0), std::invalid_argument);
}

}  // namespace

namespace {

// a planar double pendulum on the base (rotations about y; links hang along -z)
Model double_pendulum(double m1, double m2, double l1, double lc1, double lc2, double I1, double I2) {
  Model m = sim::test::empty_model(3);
  m.body_parent = {-1, 0, 1};
  m.body_pos = {{0, 0, 0}, {0, 0, 0}, {0, 0, -l1}};
  m.body_mass = {5.0, m1, m2};
  m.body_com = {{0, 0, 0}, {0, 0, -lc1}, {0, 0, -lc2}};
  m.body_inertia = {{{1, 0, 0, 0, 1, 0, 0, 0, 1}}, {{0.3, 0, 0, 0, I1, 0, 0, 0, 0.2}}, {{0.1, 0, 0, 0, I2, 0, 0, 0, 0.4}}};
  m.jnt_axis = {{0, 1, 0}, {0, 1, 0}};
  m.gravity = {0, 0, -9.81};
  return m;
}

// with the base held still (zero base velocity and acceleration) RNEA gives the textbook double
// pendulum: M(q) qdd + C(q, qd) qd + g(q) with
//   M11 = m1 lc1^2 + I1 + m2 (l1^2 + lc2^2 + 2 l1 lc2 c2) + I2, M12 = m2 (lc2^2 + l1 lc2 c2) + I2,
//   M22 = m2 lc2^2 + I2, h = m2 l1 lc2 s2: C qd = (-h (2 qd1 qd2 + qd2^2), h qd1^2),
//   g = ((m1 lc1 + m2 l1) g s1 + m2 lc2 g s12, m2 lc2 g s12)
TEST(Dynamics, DoublePendulumAnalytic) {
  const double m1 = 1.3, m2 = 0.7, l1 = 0.9, lc1 = 0.4, lc2 = 0.35, I1 = 0.05, I2 = 0.03, g = 9.81;
  Model m = double_pendulum(m1, m2, l1, lc1, lc2, I1, I2);
  const double t1 = 0.7, t2 = -1.1, w1 = 1.5, w2 = -0.8, a1 = 0.3, a2 = 2.0;
  std::vector<double> q{0.2, 0.1, 0.4, 1, 0, 0, 0, t1, t2};
  std::vector<double> v{0, 0, 0, 0, 0, 0, w1, w2};
  std::vector<double> qacc{0, 0, 0, 0, 0, 0, a1, a2};
  auto tau = sim::inverse_dynamics(m, q, v, qacc);
  double c2 = std::cos(t2), s2 = std::sin(t2), s1 = std::sin(t1), s12 = std::sin(t1 + t2);
  double M11 = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I2;
  double M12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2, M22 = m2 * lc2 * lc2 + I2;
  double h = m2 * l1 * lc2 * s2;
  double g1 = (m1 * lc1 + m2 * l1) * g * s1 + m2 * lc2 * g * s12, g2 = m2 * lc2 * g * s12;
  EXPECT_NEAR(tau[6], M11 * a1 + M12 * a2 - h * (2 * w1 * w2 + w2 * w2) + g1, 1e-12);
  EXPECT_NEAR(tau[7], M12 * a1 + M22 * a2 + h * w1 * w1 + g2, 1e-12);
  auto M = sim::mass_matrix(m, q);
  EXPECT_NEAR(M[6 * 8 + 6], M11, 1e-13);
  EXPECT_NEAR(M[6 * 8 + 7], M12, 1e-13);
  EXPECT_NEAR(M[7 * 8 + 7], M22, 1e-13);
}

// a free body with its centre of mass at the origin: the origin accelerates at g + F / m in the world
// frame whatever the rotation (this is where the omega x v term of the free joint enters), and the
// body-frame angular acceleration is Euler's I^-1 (n - omega x I omega)
TEST(Dynamics, FreeBodyAnalytic) {
  Model m = sim::test::empty_model(1);
  m.body_mass = {2.5};
  m.body_inertia = {{0.2, 0, 0, 0, 0.5, 0, 0, 0, 0.7}};
  std::vector<double> q{0.1, 0.2, 0.3, std::cos(0.4), std::sin(0.4) * 0.6, 0.0, std::sin(0.4) * 0.8};
  std::vector<double> v{1.0, -2.0, 0.5, 3.0, -1.0, 2.0};
  std::vector<double> tau{1.0, 2.0, -3.0, 0.1, -0.2, 0.3};
  auto qacc = sim::forward_dynamics(m, q, v, tau);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(qacc[i], m.gravity[i] + tau[i] / 2.5, 1e-13) << i;
  double I[3] = {0.2, 0.5, 0.7}, w[3] = {v[3], v[4], v[5]};
  double Iw[3] = {I[0] * w[0], I[1] * w[1], I[2] * w[2]};
  double wxIw[3] = {w[1] * Iw[2] - w[2] * Iw[1], w[2] * Iw[0] - w[0] * Iw[2], w[0] * Iw[1] - w[1] * Iw[0]};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(qacc[3 + i], (tau[3 + i] - wxIw[i]) / I[i], 1e-12) << i;
}

// the float instantiation agrees with double to float precision
TEST(Dynamics, FloatAgreesWithDouble) {
  Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  auto s = sim::test::random_state(m, 12, 2.0, 5.0);
  std::vector<float> q(s.q.begin(), s.q.end()), v(s.v.begin(), s.v.end()), tau(s.tau.begin(), s.tau.end());
  sim::Workspace<float> wf(m);
  std::vector<float> qacc(m.nv), tau_back(m.nv), M(m.nv * m.nv);
  sim::aba(m, wf, q.data(), v.data(), tau.data(), qacc.data());
  sim::rnea(m, wf, q.data(), v.data(), qacc.data(), tau_back.data());
  sim::crba(m, wf, q.data(), M.data());
  auto qacc_d = sim::forward_dynamics(m, s.q, s.v, s.tau);
  auto M_d = sim::mass_matrix(m, s.q);
  double scale = max_abs(qacc_d);
  for (int i = 0; i < m.nv; ++i) {
    EXPECT_NEAR(qacc[i], qacc_d[i], 1e-4 * scale) << i;
    EXPECT_NEAR(tau_back[i], s.tau[i], 1e-4 * max_abs(s.tau)) << i;
  }
  for (int i = 0; i < m.nv * m.nv; ++i) EXPECT_NEAR(M[i], M_d[i], 1e-5 * max_abs(M_d)) << i;
}

}  // namespace
