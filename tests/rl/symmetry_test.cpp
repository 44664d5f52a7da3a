// The locomotion task's mirror maps: ANYmal D's joint pairs and signs, checked against forward
// kinematics (mirrored joint angles put the feet at mirrored points) and the base-frame quantities.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "rl/locomotion.h"
#include "rl/ppo/rng.h"
#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/kinematics.h"
#include "terrain/height_scan.h"

namespace {

const sim::Model& model() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

TEST(LocomotionSymmetry, AnymalJointPairsAndSigns) {
  const sim::Model& m = model();
  const auto jm = rl::joint_mirror(m);
  ASSERT_EQ(jm.size(), 12u);
  for (int j = 0; j < 12; ++j) {
    const std::string& a = m.jnt_name[j];
    const std::string& b = m.jnt_name[jm[j].first];
    EXPECT_EQ(a.substr(1), b.substr(1)) << a << " pairs with " << b;
    EXPECT_NE(a[0], b[0]) << a;
    // abduction turns the other way on the other side; flexion and the knee do not
    EXPECT_EQ(jm[j].second, a.find("HAA") != std::string::npos ? -1.0f : 1.0f) << a;
  }
}

TEST(LocomotionSymmetry, MirroredJointAnglesMirrorTheFeet) {
  const sim::Model& m = model();
  const auto jm = rl::joint_mirror(m);
  const std::array<int, 4> feet = robot::anymal_d_foot_geoms(m);
  const std::vector<double> q0 = robot::anymal_d_default_joint_angles(m);
  sim::Kinematics<double> k(m), km(m);
  rl::Rng rng(3);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(size_t(m.nq), 0.0), qm(size_t(m.nq), 0.0);
    q[2] = qm[2] = 0.6;
    q[3] = qm[3] = 1.0;
    for (int j = 0; j < 12; ++j) q[size_t(7 + j)] = q0[size_t(j)] + rng.uniform(-0.6, 0.6);
    for (int j = 0; j < 12; ++j) qm[size_t(7 + jm[j].first)] = jm[j].second * q[size_t(7 + j)];
    sim::forward_kinematics(m, k, q.data());
    sim::forward_kinematics(m, km, qm.data());
    // foot f's mirror is the foot of the mirror leg (LF <-> RF: 0 <-> 1, LH <-> RH: 2 <-> 3)
    for (int f = 0; f < 4; ++f) {
      const sim::Vec3<double> p = sim::geom_pose(m, k, feet[size_t(f)]).p;
      const sim::Vec3<double> pm = sim::geom_pose(m, km, feet[size_t(f ^ 1)]).p;
      worst = std::max({worst, std::abs(pm.x - p.x), std::abs(pm.y + p.y), std::abs(pm.z - p.z)});
    }
  }
  // the lumped description is left-right symmetric to its printed digits
  EXPECT_LT(worst, 1e-6);
}

TEST(LocomotionSymmetry, BaseQuantitiesMirrorAsTheMap) {
  // a mirrored state: quaternion (w, -x, y, -z), world vectors (x, -y, z): the base-frame velocity and
  // gravity mirror as the observation map says (y flips)
  rl::LocomotionConfig c;
  const rl::Symmetry s = rl::locomotion_symmetry(c, model());
  rl::Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    double qt[4] = {rng.normal(), rng.normal(), rng.normal(), rng.normal()};
    const double n = std::sqrt(qt[0] * qt[0] + qt[1] * qt[1] + qt[2] * qt[2] + qt[3] * qt[3]);
    for (double& x : qt) x /= n;
    const double qm[4] = {qt[0], -qt[1], qt[2], -qt[3]};
    const std::array<double, 3> v = {rng.normal(), rng.normal(), rng.normal()}, vm = {v[0], -v[1], v[2]};
    const auto b = rl::rotate_to_base(qt, v), bm = rl::rotate_to_base(qm, vm);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(bm[size_t(i)], s.obs.sign[size_t(i)] * b[size_t(s.obs.perm[size_t(i)])], 1e-12);      // velocity
      EXPECT_NEAR(bm[size_t(i)], s.obs.sign[size_t(6 + i)] * b[size_t(s.obs.perm[size_t(6 + i)] - 6)], 1e-12);  // gravity
    }
  }
  // angular velocity is axial, the command (v_x, v_y, w_z) mirrors to (v_x, -v_y, -w_z)
  const std::vector<float> w = {s.obs.sign[3], s.obs.sign[4], s.obs.sign[5]};
  EXPECT_EQ(w, (std::vector<float>{-1, 1, -1}));
  const std::vector<float> cmd = {s.obs.sign[9], s.obs.sign[10], s.obs.sign[11]};
  EXPECT_EQ(cmd, (std::vector<float>{1, -1, -1}));
  // joint blocks use the joint mirror, the action map too
  const auto jm = rl::joint_mirror(model());
  for (int j = 0; j < 12; ++j)
    for (int block : {12, 24, 36}) {
      EXPECT_EQ(s.obs.perm[size_t(block + j)], block + jm[size_t(j)].first);
      EXPECT_EQ(s.obs.sign[size_t(block + j)], jm[size_t(j)].second);
    }
  EXPECT_EQ(s.actions.size(), 12);
  EXPECT_TRUE(s.critic_obs.perm.empty());
}

TEST(LocomotionSymmetry, HeightScanPointsMirrorAcrossTheHeading) {
  rl::LocomotionConfig c;
  c.height_scan = true;
  const rl::Symmetry s = rl::locomotion_symmetry(c, model());
  ASSERT_EQ(s.obs.size(), 323);
  const terrain::HeightScan scan;
  for (int p = 0; p < 275; ++p) {
    const int q = s.obs.perm[size_t(48 + p)] - 48;
    EXPECT_DOUBLE_EQ(scan.point_x(q), scan.point_x(p));
    EXPECT_NEAR(scan.point_y(q), -scan.point_y(p), 1e-12);
    EXPECT_EQ(s.obs.sign[size_t(48 + p)], 1.0f);
  }
}

TEST(Symmetry, MapsThatAreNotMirrorsAreErrors) {
  auto message = [](const rl::SignedPermutation& m, int n) {
    try {
      m.validate(n, "test map");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({{1, 0, 2}, {1, 1, -1}}, 3), "");
  EXPECT_NE(message({{1, 0}, {1, 1}}, 3).find("2 indices and 2 signs for 3 entries"), std::string::npos);
  EXPECT_NE(message({{1, 2, 0}, {1, 1, 1}}, 3).find("own inverse"), std::string::npos);
  EXPECT_NE(message({{1, 1, 2}, {1, 1, 1}}, 3).find("image of two entries"), std::string::npos);
  EXPECT_NE(message({{0, 1, 3}, {1, 1, 1}}, 3).find("outside 0..2"), std::string::npos);
  EXPECT_NE(message({{0, 1, 2}, {1, 0.5f, 1}}, 3).find("sign of entry 1 is 0.5,"), std::string::npos);
  EXPECT_NE(message({{1, 0, 2}, {1, -1, 1}}, 3).find("different signs"), std::string::npos);
  EXPECT_NE(message({{1, 0, 2}, {1, -1, 1}}, 3).find("test map"), std::string::npos);
}

}  // namespace
