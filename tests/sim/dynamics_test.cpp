#include "sim/dynamics.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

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

// models of the suite: random trees of several sizes and the ANYmal-shaped tree
std::vector<Model> suite() {
  std::vector<Model> ms;
  for (unsigned s = 1; s <= 6; ++s) ms.push_back(sim::test::random_tree(s, 1 + 3 * s));
  ms.push_back(sim::test::anymal_shaped(7));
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
