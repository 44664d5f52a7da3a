#include "sim/reference/cvode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/dynamics.h"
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
using sim::reference::CvodeIntegrator;

// zero torque
void passive(double, std::span<const double>, std::span<const double>, std::span<double> tau) {
  for (double& x : tau) x = 0.0;
}

// the passive tumbling system (no gravity) keeps its energy to 1e-7 over 10 s
TEST(Cvode, ConservesEnergyWithoutGravity) {
  Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  m.gravity = {0, 0, 0};
  auto s = sim::test::random_state(m, 4, 2.0);
  double e0 = sim::energy(m, s.q, s.v).kinetic, worst = 0;
  CvodeIntegrator cv(m, s.q, s.v, passive);
  for (int k = 1; k <= 10; ++k) {
    auto x = cv.advance_to(1.0 * k);
    EXPECT_DOUBLE_EQ(x.t, 1.0 * k);
    auto e = sim::energy(m, x.q, x.v);
    worst = std::max(worst, std::fabs(e.kinetic + e.potential - e0) / e0);
  }
  EXPECT_LE(worst, 1e-7);
  RecordProperty("max_relative_energy_error", fmt_e(worst));
}

// with gravity (a falling, tumbling robot) the total energy is kept over 10 s relative to the energy
// exchanged between its kinetic and potential parts
TEST(Cvode, ConservesEnergyWithGravity) {
  Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  auto s = sim::test::random_state(m, 6, 2.0);
  auto e0 = sim::energy(m, s.q, s.v);
  double worst = 0;
  CvodeIntegrator cv(m, s.q, s.v, passive);
  for (int k = 1; k <= 10; ++k) {
    auto x = cv.advance_to(1.0 * k);
    auto e = sim::energy(m, x.q, x.v);
    double scale = std::fabs(e0.kinetic) + std::fabs(e0.potential) + std::fabs(e.kinetic) + std::fabs(e.potential);
    worst = std::max(worst, std::fabs(e.kinetic + e.potential - e0.kinetic - e0.potential) / scale);
  }
  EXPECT_LE(worst, 1e-7);
  RecordProperty("max_relative_energy_error", fmt_e(worst));
}

// a single free body with its centre of mass at the origin: the origin falls as p0 + v0 t + g t^2 / 2
// and the world angular momentum R I omega is constant
TEST(Cvode, FreeBodyAnalytic) {
  Model m = sim::test::empty_model(1);
  m.body_mass = {3.0};
  m.body_inertia = {{0.2, 0.01, 0.0, 0.01, 0.5, 0.02, 0.0, 0.02, 0.7}};
  std::vector<double> q{0.1, 0.2, 0.3, 1, 0, 0, 0}, v{1.0, -0.5, 2.0, 1.0, 2.0, -3.0};
  CvodeIntegrator cv(m, q, v, std::vector<double>(6, 0.0));
  auto momentum = [&](const std::vector<double>& qq, const std::vector<double>& vv) {
    auto X = sim::body_poses(m, qq);
    sim::Vec3<double> w{vv[3], vv[4], vv[5]};
    sim::Mat3<double> I;
    for (int i = 0; i < 9; ++i) I.m[i] = m.body_inertia[0][i];
    return X[0].R * (I * w);
  };
  auto L0 = momentum(q, v);
  for (double t : {0.5, 1.0, 2.0}) {
    auto x = cv.advance_to(t);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(x.q[i], q[i] + v[i] * t + 0.5 * m.gravity[i] * t * t, 1e-8) << "t = " << t;
    auto L = momentum(x.q, x.v);
    EXPECT_NEAR(L.x, L0.x, 1e-8);
    EXPECT_NEAR(L.y, L0.y, 1e-8);
    EXPECT_NEAR(L.z, L0.z, 1e-8);
    double n = 0;
    for (int i = 3; i < 7; ++i) n += x.q[i] * x.q[i];
    EXPECT_NEAR(n, 1.0, 1e-15);
  }
  EXPECT_GT(cv.num_steps(), 0);
  EXPECT_GE(cv.num_rhs(), cv.num_steps());
}

// a time-varying force through the callback: without gravity the system's world-frame linear momentum
// grows by the integral of the external force, 1 - cos t for F = (sin t, 0, 0)
TEST(Cvode, CallbackForceChangesMomentum) {
  Model m = sim::test::random_tree(5, 4);
  m.gravity = {0, 0, 0};
  auto s = sim::test::random_state(m, 2, 1.0);
  // a world-frame force F(t) = (sin t, 0, 0) on the base origin (tau[0:3] are world-frame forces)
  auto force = [](double t, std::span<const double>, std::span<const double>, std::span<double> tau) {
    for (double& x : tau) x = 0.0;
    tau[0] = std::sin(t);
  };
  // the world-frame linear momentum: the first three entries of M v (tau's coordinates)
  auto momentum = [&](const std::vector<double>& q, const std::vector<double>& v) {
    auto M = sim::mass_matrix(m, q);
    double p = 0;
    for (int c = 0; c < m.nv; ++c) p += M[c] * v[c];
    return p;
  };
  double p0 = momentum(s.q, s.v);
  auto out = sim::reference::simulate(m, s.q, s.v, force, std::vector<double>{1.0, 2.0});
  EXPECT_NEAR(momentum(out[0].q, out[0].v) - p0, 1.0 - std::cos(1.0), 1e-8);
  EXPECT_NEAR(momentum(out[1].q, out[1].v) - p0, 1.0 - std::cos(2.0), 1e-8);
}

// errors: bad inputs, CVODE failures named by their flag, exceptions from the callback
TEST(Cvode, Errors) {
  Model m = sim::test::random_tree(2, 3);
  auto s = sim::test::random_state(m, 1);
  std::vector<double> zero_quat = s.q;
  zero_quat[3] = zero_quat[4] = zero_quat[5] = zero_quat[6] = 0.0;
  EXPECT_THROW(CvodeIntegrator(m, zero_quat, s.v, passive), std::invalid_argument);
  EXPECT_THROW(CvodeIntegrator(m, s.q, std::vector<double>(2, 0.0), passive), std::invalid_argument);
  EXPECT_THROW(CvodeIntegrator(m, s.q, s.v, passive, {.rtol = -1.0}), std::invalid_argument);
  {
    CvodeIntegrator cv(m, s.q, s.v, passive, {.max_steps = 2});
    try {
      cv.advance_to(10.0);
      FAIL() << "no error from CVODE";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
    }
  }
  {
    CvodeIntegrator cv(m, s.q, s.v, passive);
    cv.advance_to(0.1);
    EXPECT_THROW(cv.advance_to(0.05), std::invalid_argument);
  }
  {
    auto bad = [](double t, std::span<const double>, std::span<const double>, std::span<double>) {
      if (t > 0.01) throw std::domain_error("torque table ends at 0.01 s");
    };
    CvodeIntegrator cv(m, s.q, s.v, bad);
    EXPECT_THROW(cv.advance_to(1.0), std::domain_error);
  }
}

}  // namespace
