#include "sim/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/integrate.h"
#include "tests/sim/test_models.h"

namespace {

using sim::Mat3d;
using sim::Model;
using sim::Pose;

Mat3d rot_z(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }
Mat3d rot_x(double a) { return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}; }
Mat3d mul(const Mat3d& a, const Mat3d& b) {
  Mat3d r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return r;
}
sim::Vec3d apply(const Mat3d& a, const sim::Vec3d& v) {
  return {a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
          a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}
sim::Vec3d add(const sim::Vec3d& a, const sim::Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

// a base, a revolute link about z and a prismatic link along its own z, rotated 90 deg about x
Model two_link() {
  Model m = sim::test::empty_model(3);
  m.body_parent = {-1, 0, 1};
  m.body_pos = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.2, 0}};
  m.body_rot = {rot_z(0), rot_z(0), rot_x(M_PI / 2)};
  m.jnt_type = {sim::JointType::Revolute, sim::JointType::Prismatic};
  m.jnt_axis = {{0, 0, 1}, {0, 0, 1}};
  return m;
}

// FK of the 2-link chain equals the hand-composed poses
TEST(Kinematics, TwoLinkChainByHand) {
  Model m = two_link();
  const double yaw = M_PI / 2, q1 = 0.4, q2 = 0.1;
  std::vector<double> q{0.5, -0.2, 1.0, std::cos(yaw / 2), 0, 0, std::sin(yaw / 2), q1, q2};
  auto X = sim::body_poses(m, q);
  Mat3d R0 = rot_z(yaw), R1 = mul(R0, rot_z(q1)), R2 = mul(R1, rot_x(M_PI / 2));
  sim::Vec3d p0{0.5, -0.2, 1.0};
  sim::Vec3d p1 = add(p0, apply(R0, {0.3, 0, 0}));
  sim::Vec3d p2 = add(add(p1, apply(R1, {0, 0.2, 0})), apply(R2, {0, 0, q2}));
  EXPECT_NEAR(p1[0], 0.5, 1e-15);  // the yaw turns the 0.3 m offset onto +y
  EXPECT_NEAR(p1[1], 0.1, 1e-15);
  const Mat3d* R[3] = {&R0, &R1, &R2};
  const sim::Vec3d* p[3] = {&p0, &p1, &p2};
  for (int b = 0; b < 3; ++b) {
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(X[b].R.m[i], (*R[b])[i], 1e-15) << "body " << b;
    EXPECT_NEAR(X[b].p.x, (*p[b])[0], 1e-15) << "body " << b;
    EXPECT_NEAR(X[b].p.y, (*p[b])[1], 1e-15) << "body " << b;
    EXPECT_NEAR(X[b].p.z, (*p[b])[2], 1e-15) << "body " << b;
  }
}

// an unnormalized base quaternion is normalized before use
TEST(Kinematics, NormalizesQuaternion) {
  Model m = two_link();
  std::vector<double> q{0, 0, 0, 2.0, 0, 0, 0, 0, 0};
  auto X = sim::body_poses(m, q);
  EXPECT_NEAR(X[0].R.m[0], 1.0, 1e-15);
  EXPECT_NEAR(X[0].R.m[4], 1.0, 1e-15);
}

// body velocities equal central differences of the poses along q (+) eps v
TEST(Kinematics, VelocitiesMatchFiniteDifferences) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    Model m = sim::test::random_tree(seed, 8);
    auto s = sim::test::random_state(m, seed, 2.0);
    sim::Kinematics<double> k(m);
    sim::forward_kinematics(m, k, s.q.data(), s.v.data());
    const double eps = 1e-6;
    auto qp = s.q, qm = s.q;
    sim::integrate_position(m, qp.data(), s.v.data(), eps);
    sim::integrate_position(m, qm.data(), s.v.data(), -eps);
    auto Xp = sim::body_poses(m, qp), Xm = sim::body_poses(m, qm);
    for (int b = 0; b < m.nbody; ++b) {
      const Pose<double>& X = k.X_world[b];
      // world linear velocity of the origin = R v.lin; world angular velocity = R v.ang
      sim::Vec3<double> lin = X.R * k.v[b].lin, ang = X.R * k.v[b].ang;
      EXPECT_NEAR(lin.x, (Xp[b].p.x - Xm[b].p.x) / (2 * eps), 1e-7);
      EXPECT_NEAR(lin.y, (Xp[b].p.y - Xm[b].p.y) / (2 * eps), 1e-7);
      EXPECT_NEAR(lin.z, (Xp[b].p.z - Xm[b].p.z) / (2 * eps), 1e-7);
      // [omega]x = Rdot R^T
      sim::Mat3<double> rdot = (1.0 / (2 * eps)) * (Xp[b].R - Xm[b].R);
      sim::Mat3<double> w = rdot * sim::transpose(X.R);
      EXPECT_NEAR(ang.x, w(2, 1), 1e-7) << "body " << b;
      EXPECT_NEAR(ang.y, w(0, 2), 1e-7) << "body " << b;
      EXPECT_NEAR(ang.z, w(1, 0), 1e-7) << "body " << b;
    }
  }
}

// float FK agrees with double to float precision
TEST(Kinematics, FloatAgreesWithDouble) {
  Model m = sim::test::anymal_shaped(3);
  auto s = sim::test::random_state(m, 9);
  std::vector<float> qf(s.q.begin(), s.q.end());
  sim::Kinematics<float> kf(m);
  sim::forward_kinematics(m, kf, qf.data());
  auto X = sim::body_poses(m, s.q);
  for (int b = 0; b < m.nbody; ++b) {
    EXPECT_NEAR(kf.X_world[b].p.x, X[b].p.x, 2e-6);
    EXPECT_NEAR(kf.X_world[b].p.z, X[b].p.z, 2e-6);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(kf.X_world[b].R.m[i], X[b].R.m[i], 2e-6);
  }
}

// wrong sizes and NaN are errors naming the argument
TEST(Kinematics, RejectsBadInput) {
  Model m = two_link();
  EXPECT_THROW(sim::body_poses(m, std::vector<double>(5, 0.0)), std::invalid_argument);
  std::vector<double> q{0, 0, 0, 1, 0, 0, 0, NAN, 0};
  try {
    sim::body_poses(m, q);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q[7]"), std::string::npos) << e.what();
  }
}

}  // namespace
