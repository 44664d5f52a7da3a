#include <gtest/gtest.h>

#include <cmath>

#include "robot/urdf.h"

namespace {

// row-major Rz(y) Ry(p) Rx(r)
sim::Mat3d rot(double r, double p, double y) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y),
               sy = std::sin(y);
  return {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr, sy * cp, sy * sp * sr + cy * cr,
          sy * sp * cr - cy * sr, -sp, cp * sr, cp * cr};
}

// a model built in code: three bodies, a continuous and a prismatic joint, rotations at and near
// pitch = +-pi/2 (where roll and yaw couple), names that need XML escaping
sim::Model hand_model() {
  const double h = std::acos(-1.0) / 2;
  sim::Model m;
  m.name = "r&d";
  m.nbody = 3;
  m.njnt = 2;
  m.nq = 9;
  m.nv = 8;
  m.body_name = {"base", "wheel<1>", "slider"};
  m.body_parent = {-1, 0, 1};
  m.body_pos = {{0, 0, 0}, {0.1, -0.2, 0.3}, {1e-3, 0, -0.5}};
  m.body_rot = {rot(0, 0, 0), rot(0.3, h, -1.2), rot(-2.0, -h + 1e-9, 0.7)};
  m.body_mass = {10.0, 0.7, 1.0 / 3};
  m.body_com = {{0.01, 0.02, -0.03}, {0, 0, 0}, {0.1, 0.2, 0.3}};
  m.body_inertia = {sim::Mat3d{1, 0.1, -0.05, 0.1, 2, 0.02, -0.05, 0.02, 2.5}, sim::Mat3d{0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.015},
                    sim::Mat3d{0.2, 0, 0.01, 0, 0.3, 0, 0.01, 0, 0.4}};
  m.jnt_name = {"spin \"a\"", "slide"};
  m.jnt_type = {sim::JointType::Revolute, sim::JointType::Prismatic};
  m.jnt_axis = {{0, 0.6, 0.8}, {1, 0, 0}};
  m.jnt_limited = {false, true};
  m.jnt_lower = {0, -0.25};
  m.jnt_upper = {0, 0.75};
  m.jnt_effort = {12, 300};
  m.jnt_velocity = {20, 1.5};
  m.jnt_damping = {0.1, 0};
  m.ngeom = 3;
  m.geom_name = {"base/0", "tyre", "slider/0"};
  m.geom_type = {sim::GeomType::Box, sim::GeomType::Cylinder, sim::GeomType::Sphere};
  m.geom_body = {0, 1, 2};
  m.geom_pos = {{0, 0, 0.1}, {0, 0.05, 0}, {0.3, 0, 0}};
  m.geom_rot = {rot(0, 0, 0), rot(-h, 0, 0), rot(1.0, h, 0.5)};
  m.geom_size = {{0.4, 0.2, 0.1}, {0.25, 0.03, 0}, {0.05, 0, 0}};
  return m;
}

void expect_near(const double* a, const double* b, int n, double tol, const std::string& what) {
  for (int k = 0; k < n; ++k) EXPECT_NEAR(a[k], b[k], tol) << what << " [" << k << "]";
}

}  // namespace

// write_urdf then load_urdf_string gives the model back, every field
TEST(UrdfWrite, RoundTripsEveryField) {
  const sim::Model a = hand_model();
  const std::string text = robot::write_urdf(a, "a header\nsecond line");
  EXPECT_NE(text.find("<!--\na header\nsecond line\n-->"), std::string::npos);
  const sim::Model b = robot::load_urdf_string(text, "written.urdf");
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.nbody, a.nbody);
  EXPECT_EQ(b.nq, a.nq);
  EXPECT_EQ(b.nv, a.nv);
  EXPECT_EQ(b.body_name, a.body_name);
  EXPECT_EQ(b.body_parent, a.body_parent);
  for (int i = 0; i < a.nbody; ++i) {
    EXPECT_EQ(b.body_mass[i], a.body_mass[i]);
    expect_near(b.body_com[i].data(), a.body_com[i].data(), 3, 1e-16, "com");
    expect_near(b.body_inertia[i].data(), a.body_inertia[i].data(), 9, 1e-15, "inertia");
    expect_near(b.body_pos[i].data(), a.body_pos[i].data(), 3, 1e-16, "pos");
    expect_near(b.body_rot[i].data(), a.body_rot[i].data(), 9, 1e-14, "rot of " + a.body_name[i]);
  }
  EXPECT_EQ(b.jnt_name, a.jnt_name);
  EXPECT_EQ(b.jnt_type, a.jnt_type);
  EXPECT_EQ(b.jnt_limited, a.jnt_limited);
  EXPECT_EQ(b.jnt_lower, a.jnt_lower);
  EXPECT_EQ(b.jnt_upper, a.jnt_upper);
  EXPECT_EQ(b.jnt_effort, a.jnt_effort);
  EXPECT_EQ(b.jnt_velocity, a.jnt_velocity);
  EXPECT_EQ(b.jnt_damping, a.jnt_damping);
  for (int j = 0; j < a.njnt; ++j) expect_near(b.jnt_axis[j].data(), a.jnt_axis[j].data(), 3, 1e-16, "axis");
  EXPECT_EQ(b.geom_name, a.geom_name);
  EXPECT_EQ(b.geom_type, a.geom_type);
  EXPECT_EQ(b.geom_body, a.geom_body);
  for (int g = 0; g < a.ngeom; ++g) {
    expect_near(b.geom_pos[g].data(), a.geom_pos[g].data(), 3, 1e-16, "geom pos");
    expect_near(b.geom_rot[g].data(), a.geom_rot[g].data(), 9, 1e-14, "geom rot of " + a.geom_name[g]);
    expect_near(b.geom_size[g].data(), a.geom_size[g].data(), 3, 0, "geom size");
  }
}

// a header that would end the XML comment early is refused
TEST(UrdfWrite, RejectsDoubleDashInHeader) {
  EXPECT_THROW(robot::write_urdf(hand_model(), "use --write-urdf"), robot::UrdfError);
}
