#include "robot/urdf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace {

// a full inertial element: mass at `xyz` with a diagonal inertia plus ixy
std::string inertial(double m, const std::string& xyz, double ixx, double iyy, double izz, double ixy = 0) {
  return "<inertial><origin xyz=\"" + xyz + "\" rpy=\"0 0 0\"/><mass value=\"" + std::to_string(m) +
         "\"/><inertia ixx=\"" + std::to_string(ixx) + "\" ixy=\"" + std::to_string(ixy) +
         "\" ixz=\"0\" iyy=\"" + std::to_string(iyy) + "\" iyz=\"0\" izz=\"" + std::to_string(izz) +
         "\"/></inertial>";
}

const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"5\"/>";

// base (2 kg) + a plate fixed at (1,0,0) turned 90 deg about z + a revolute arm behind the plate
std::string lumping_urdf() {
  return "<robot name=\"t\">"
         "<link name=\"base\">" + inertial(2, "0 0 0", 1, 2, 3) +
         "<collision><origin xyz=\"0.1 0 0\"/><geometry><box size=\"0.2 0.4 0.6\"/></geometry></collision></link>"
         "<joint name=\"fix\" type=\"fixed\"><parent link=\"base\"/><child link=\"plate\"/>"
         "<origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>"
         "<link name=\"plate\">" + inertial(1, "0.5 0 0", 0.1, 0.2, 0.3, 0.01) +
         "<collision><origin xyz=\"0 0.5 0\"/><geometry><sphere radius=\"0.05\"/></geometry></collision>"
         "<collision><origin xyz=\"0 0 0\" rpy=\"1.5707963267948966 0 0\"/><geometry>"
         "<cylinder radius=\"0.1\" length=\"0.4\"/></geometry></collision></link>"
         "<joint name=\"hinge\" type=\"revolute\"><parent link=\"plate\"/><child link=\"arm\"/>"
         "<origin xyz=\"0 0 0.2\"/><axis xyz=\"0 0 2\"/>" + kLimit + "</joint>"
         "<link name=\"arm\">" + inertial(1, "0 0 0", 0.01, 0.01, 0.01) + "</link>"
         "</robot>";
}

void expect_vec(const sim::Vec3d& a, double x, double y, double z, double tol = 1e-12) {
  EXPECT_NEAR(a[0], x, tol);
  EXPECT_NEAR(a[1], y, tol);
  EXPECT_NEAR(a[2], z, tol);
}

// the message of the UrdfError thrown by loading `xml` as "bad.urdf"
std::string error_of(const std::string& xml, const std::vector<std::string>& freeze = {}) {
  try {
    robot::load_urdf_string(xml, "bad.urdf", freeze);
  } catch (const robot::UrdfError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no UrdfError for:\n" << xml;
  return "";
}

// a one-link robot with extra text inside the link, and extra elements after it
std::string one_link(const std::string& inside, const std::string& after = "") {
  return "<robot name=\"t\"><link name=\"base\">" + inside + "</link>" + after + "</robot>";
}

}  // namespace

// hand-computed mass, centre of mass and inertia of a base with a rotated, offset fixed child
TEST(Urdf, LumpsRotatedOffsetFixedChild) {
  sim::Model m = robot::load_urdf_string(lumping_urdf(), "t.urdf");
  ASSERT_EQ(m.nbody, 2);
  EXPECT_EQ(m.name, "t");
  EXPECT_EQ(m.source, "t.urdf");
  EXPECT_DOUBLE_EQ(m.body_mass[0], 3.0);
  // plate CoM in base: (1,0,0) + Rz(90)(0.5,0,0) = (1,0.5,0); total CoM = (1,0.5,0)/3
  expect_vec(m.body_com[0], 1.0 / 3, 1.0 / 6, 0);
  // base: diag(1,2,3) + 2 (|d|^2 E - d d^T), d = (-1/3,-1/6,0);
  // plate: Rz I Rz^T = [[0.2,-0.01,0],[-0.01,0.1,0],[0,0,0.3]] + 1 (|d|^2 E - d d^T), d = (2/3,1/3,0)
  const auto& I = m.body_inertia[0];
  EXPECT_NEAR(I[0], 1 + 2.0 / 36 + 0.2 + 1.0 / 9, 1e-12);
  EXPECT_NEAR(I[4], 2 + 2.0 / 9 + 0.1 + 4.0 / 9, 1e-12);
  EXPECT_NEAR(I[8], 3 + 10.0 / 36 + 0.3 + 5.0 / 9, 1e-12);
  EXPECT_NEAR(I[1], -1.0 / 9 - 0.01 - 2.0 / 9, 1e-12);
  EXPECT_NEAR(I[3], I[1], 1e-15);
  EXPECT_NEAR(I[2], 0, 1e-12);
  EXPECT_NEAR(I[5], 0, 1e-12);
  // the arm is its own body: its mass stays out of the base
  EXPECT_DOUBLE_EQ(m.body_mass[1], 1.0);
  expect_vec(m.body_com[1], 0, 0, 0);
  EXPECT_NEAR(m.total_mass(), 4.0, 1e-15);
}

// collision primitives move into the moving parent's frame; sizes become half-extents
TEST(Urdf, MovesGeomsIntoParentFrame) {
  sim::Model m = robot::load_urdf_string(lumping_urdf(), "t.urdf");
  ASSERT_EQ(m.ngeom, 3);
  EXPECT_EQ(m.geom_name[0], "base/0");
  EXPECT_EQ(m.geom_name[1], "plate/0");
  EXPECT_EQ(m.geom_name[2], "plate/1");
  EXPECT_EQ(m.geom_type[0], sim::GeomType::Box);
  expect_vec(m.geom_size[0], 0.1, 0.2, 0.3);
  expect_vec(m.geom_pos[0], 0.1, 0, 0);
  // sphere at plate (0,0.5,0) -> base (1,0,0) + Rz(90)(0,0.5,0) = (0.5,0,0)
  EXPECT_EQ(m.geom_type[1], sim::GeomType::Sphere);
  EXPECT_EQ(m.geom_body[1], 0);
  expect_vec(m.geom_pos[1], 0.5, 0, 0);
  expect_vec(m.geom_size[1], 0.05, 0, 0);
  const auto& r = m.geom_rot[1];  // Rz(90)
  EXPECT_NEAR(r[0], 0, 1e-15);
  EXPECT_NEAR(r[1], -1, 1e-15);
  EXPECT_NEAR(r[3], 1, 1e-15);
  EXPECT_NEAR(r[8], 1, 1e-15);
  // cylinder: Rz(90) Rx(90): its z axis (column 2) is Rz(90)(0,-1,0) = (1,0,0)
  EXPECT_EQ(m.geom_type[2], sim::GeomType::Cylinder);
  expect_vec(m.geom_size[2], 0.1, 0.2, 0);
  const auto& c = m.geom_rot[2];
  expect_vec({c[2], c[5], c[8]}, 1, 0, 0);
  expect_vec(m.geom_pos[2], 1, 0, 0);
}

// the joint frame composes the fixed chain; the axis is normalized; the limits are kept
TEST(Urdf, JointFrameBehindFixedLink) {
  sim::Model m = robot::load_urdf_string(lumping_urdf(), "t.urdf");
  ASSERT_EQ(m.njnt, 1);
  EXPECT_EQ(m.nq, 8);
  EXPECT_EQ(m.nv, 7);
  EXPECT_EQ(m.body_name[1], "arm");
  EXPECT_EQ(m.body_parent[1], 0);
  EXPECT_EQ(m.jnt_name[0], "hinge");
  EXPECT_EQ(m.jnt_type[0], sim::JointType::Revolute);
  expect_vec(m.body_pos[1], 1, 0, 0.2);
  EXPECT_NEAR(m.body_rot[1][1], -1, 1e-15);
  EXPECT_NEAR(m.body_rot[1][3], 1, 1e-15);
  expect_vec(m.jnt_axis[0], 0, 0, 1);
  EXPECT_TRUE(m.jnt_limited[0]);
  EXPECT_EQ(m.jnt_lower[0], -1);
  EXPECT_EQ(m.jnt_upper[0], 1);
  EXPECT_EQ(m.jnt_effort[0], 10);
  EXPECT_EQ(m.jnt_velocity[0], 5);
}

// a frozen revolute joint lumps like a fixed one (at q = 0)
TEST(Urdf, FreezeLumpsRevoluteJoint) {
  sim::Model m = robot::load_urdf_string(lumping_urdf(), "t.urdf", {"hinge"});
  ASSERT_EQ(m.nbody, 1);
  EXPECT_EQ(m.njnt, 0);
  EXPECT_EQ(m.nq, 7);
  EXPECT_DOUBLE_EQ(m.body_mass[0], 4.0);
  // parts: base 2 kg at 0, plate 1 kg at (1,0.5,0), arm 1 kg at (1,0,0.2)
  expect_vec(m.body_com[0], 0.5, 0.125, 0.05);
  // independent check: second moment about the origin minus the total's parallel-axis term
  struct Part {
    double m, x, y, z;
    double I[9];
  } parts[3] = {{2, 0, 0, 0, {1, 0, 0, 0, 2, 0, 0, 0, 3}},
                {1, 1, 0.5, 0, {0.2, -0.01, 0, -0.01, 0.1, 0, 0, 0, 0.3}},
                {1, 1, 0, 0.2, {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01}}};
  double J[9] = {0};
  for (const auto& p : parts) {
    double c[3] = {p.x, p.y, p.z};
    double n2 = p.x * p.x + p.y * p.y + p.z * p.z;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) J[3 * i + k] += p.I[3 * i + k] + p.m * ((i == k) * n2 - c[i] * c[k]);
  }
  double g[3] = {0.5, 0.125, 0.05}, g2 = 0.25 + 0.015625 + 0.0025;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(m.body_inertia[0][3 * i + k], J[3 * i + k] - 4 * ((i == k) * g2 - g[i] * g[k]), 1e-12)
          << i << "," << k;
}

// depth first, children in the order their joints appear in the file (not by name, not by link order)
TEST(Urdf, BodyOrderDepthFirstInFileOrder) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  auto joint = [](const std::string& n, const std::string& p, const std::string& c) {
    return "<joint name=\"" + n + "\" type=\"revolute\"><parent link=\"" + p + "\"/><child link=\"" + c +
           "\"/><axis xyz=\"1 0 0\"/>" + kLimit + "</joint>";
  };
  std::string xml = "<robot name=\"t\"><link name=\"A2\">" + in + "</link><link name=\"A\">" + in +
                    "</link><link name=\"base\">" + in + "</link><link name=\"B\">" + in + "</link>" +
                    joint("a2_j", "A", "A2") + joint("z_j", "base", "B") + joint("a_j", "base", "A") + "</robot>";
  sim::Model m = robot::load_urdf_string(xml, "order.urdf");
  ASSERT_EQ(m.nbody, 4);
  EXPECT_EQ(m.body_name, (std::vector<std::string>{"base", "B", "A", "A2"}));
  EXPECT_EQ(m.body_parent, (std::vector<int>{-1, 0, 0, 2}));
  EXPECT_EQ(m.jnt_name, (std::vector<std::string>{"z_j", "a_j", "a2_j"}));
  for (int b = 1; b < m.nbody; ++b) EXPECT_LT(m.body_parent[b], b);
  EXPECT_EQ(m.body_id("A2"), 3);
  EXPECT_EQ(m.joint_id("a_j"), 1);
}

// continuous -> revolute without limits; prismatic keeps its limits
TEST(Urdf, ContinuousAndPrismaticJoints) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  std::string xml = "<robot name=\"t\"><link name=\"base\">" + in + "</link><link name=\"wheel\">" + in +
                    "</link><link name=\"slider\">" + in +
                    "</link><joint name=\"spin\" type=\"continuous\"><parent link=\"base\"/><child link=\"wheel\"/>"
                    "<axis xyz=\"0 1 0\"/><limit effort=\"3\" velocity=\"4\"/><dynamics damping=\"0.5\"/></joint>"
                    "<joint name=\"slide\" type=\"prismatic\"><parent link=\"base\"/><child link=\"slider\"/>"
                    "<axis xyz=\"0 0 -1\"/><limit lower=\"-0.1\" upper=\"0.3\" effort=\"100\" velocity=\"1\"/></joint>"
                    "</robot>";
  sim::Model m = robot::load_urdf_string(xml, "t.urdf");
  ASSERT_EQ(m.njnt, 2);
  EXPECT_EQ(m.jnt_type[0], sim::JointType::Revolute);
  EXPECT_FALSE(m.jnt_limited[0]);
  EXPECT_EQ(m.jnt_effort[0], 3);
  EXPECT_EQ(m.jnt_velocity[0], 4);
  EXPECT_EQ(m.jnt_damping[0], 0.5);
  expect_vec(m.jnt_axis[0], 0, 1, 0);
  EXPECT_EQ(m.jnt_type[1], sim::JointType::Prismatic);
  EXPECT_TRUE(m.jnt_limited[1]);
  EXPECT_EQ(m.jnt_lower[1], -0.1);
  EXPECT_EQ(m.jnt_upper[1], 0.3);
  EXPECT_EQ(m.jnt_damping[1], 0.0);
  expect_vec(m.jnt_axis[1], 0, 0, -1);
}

// a massless dummy link lumped into a body is fine; a <collision name> names the geom
TEST(Urdf, MasslessDummyAndNamedCollision) {
  std::string xml = one_link(inertial(1, "0 0 0", 0.1, 0.1, 0.1),
                             "<link name=\"dummy\"><collision name=\"toe\"><geometry><sphere radius=\"0.02\"/>"
                             "</geometry></collision></link><joint name=\"f\" type=\"fixed\"><parent link=\"base\"/>"
                             "<child link=\"dummy\"/><origin xyz=\"0 0 -0.5\"/></joint>");
  sim::Model m = robot::load_urdf_string(xml, "t.urdf");
  EXPECT_EQ(m.nbody, 1);
  EXPECT_DOUBLE_EQ(m.body_mass[0], 1.0);
  ASSERT_EQ(m.ngeom, 1);
  EXPECT_EQ(m.geom_name[0], "toe");
  expect_vec(m.geom_pos[0], 0, 0, -0.5);
}

// every bad input: an error naming the file, the element and the value
TEST(UrdfErrors, MissingFile) {
  try {
    robot::load_urdf("/nonexistent/robot.urdf");
    FAIL() << "no error";
  } catch (const robot::UrdfError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
  }
}

TEST(UrdfErrors, MalformedXmlIsReportedQuietly) {
  testing::internal::CaptureStderr();
  std::string e = error_of("<robot name=\"t\">\n<link name=\"base\">\n</robot>");
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "") << "urdfdom wrote to stderr";
  EXPECT_NE(e.find("bad.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed"), std::string::npos) << e;
  EXPECT_NE(e.find("</robot>"), std::string::npos) << e;
  EXPECT_NE(e.find("<link> of line 2"), std::string::npos) << e;
  // urdfdom's own message names the element
  e = error_of(one_link("", "<link name=\"b\"/><joint name=\"j\" type=\"revolute\"><parent link=\"base\"/>"
                            "<child link=\"b\"/></joint>"));
  EXPECT_NE(e.find("bad.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("[j]"), std::string::npos) << e;
}

TEST(UrdfErrors, LinkWithTwoParents) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  std::string e = error_of(one_link(in, "<link name=\"a\">" + in + "</link><link name=\"b\">" + in +
                                            "</link>\n<joint name=\"j1\" type=\"fixed\"><parent link=\"base\"/>"
                                            "<child link=\"b\"/></joint>\n<joint name=\"j2\" type=\"fixed\">"
                                            "<parent link=\"a\"/><child link=\"b\"/></joint>"));
  EXPECT_NE(e.find("bad.urdf:3: joint 'j2'"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'b' has two parents"), std::string::npos) << e;
  EXPECT_NE(e.find("'j1'"), std::string::npos) << e;
}

TEST(UrdfErrors, KinematicLoop) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  std::string e = error_of(one_link(in, "<link name=\"a\">" + in + "</link><link name=\"b\">" + in +
                                            "</link><joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/>"
                                            "<child link=\"b\"/></joint><joint name=\"ba\" type=\"fixed\">"
                                            "<parent link=\"b\"/><child link=\"a\"/></joint>"));
  EXPECT_NE(e.find("bad.urdf:1: joint '"), std::string::npos) << e;
  EXPECT_NE(e.find("kinematic loop"), std::string::npos) << e;
  EXPECT_NE(e.find("a <- b <- a"), std::string::npos) << e;
  e = error_of(one_link(in, "<joint name=\"self\" type=\"fixed\"><parent link=\"base\"/><child link=\"base\"/></joint>"));
  EXPECT_NE(e.find("joint 'self'"), std::string::npos) << e;
  EXPECT_NE(e.find("its own parent"), std::string::npos) << e;
}

TEST(UrdfErrors, UnsupportedJointTypes) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  for (std::string type : {"floating", "planar"}) {
    std::string e = error_of(one_link(in, "<link name=\"b\">" + in + "</link>\n<joint name=\"j\" type=\"" + type +
                                              "\"><parent link=\"base\"/><child link=\"b\"/>" + kLimit + "</joint>"));
    EXPECT_NE(e.find("bad.urdf:2: joint 'j'"), std::string::npos) << e;
    EXPECT_NE(e.find("'" + type + "'"), std::string::npos) << e;
  }
}

TEST(UrdfErrors, MeshCollision) {
  std::string e = error_of(one_link(inertial(1, "0 0 0", 0.1, 0.1, 0.1) +
                                    "\n<collision><geometry><box size=\"1 1 1\"/></geometry></collision>"
                                    "\n<collision><geometry><mesh filename=\"foot.stl\"/></geometry></collision>"));
  EXPECT_NE(e.find("bad.urdf:3: link 'base' <collision> 1"), std::string::npos) << e;
  EXPECT_NE(e.find("mesh"), std::string::npos) << e;
}

TEST(UrdfErrors, BadPrimitiveSize) {
  std::string e = error_of(one_link(inertial(1, "0 0 0", 0.1, 0.1, 0.1) +
                                    "<collision><geometry><sphere radius=\"-0.5\"/></geometry></collision>"));
  EXPECT_NE(e.find("link 'base' <collision> 0"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.5"), std::string::npos) << e;
}

TEST(UrdfErrors, NegativeLinkMass) {
  std::string e = error_of(one_link(inertial(3, "0 0 0", 0.1, 0.1, 0.1),
                                    "<link name=\"neg\">\n" + inertial(-1.5, "0 0 0", 0.1, 0.1, 0.1) +
                                        "</link><joint name=\"f\" type=\"fixed\"><parent link=\"base\"/>"
                                        "<child link=\"neg\"/></joint>"));
  EXPECT_NE(e.find("bad.urdf:1: link 'neg'"), std::string::npos) << e;
  EXPECT_NE(e.find("negative mass -1.5"), std::string::npos) << e;
}

TEST(UrdfErrors, NonPositiveTotalMass) {
  std::string e = error_of(one_link(inertial(0, "0 0 0", 0, 0, 0)));
  EXPECT_NE(e.find("bad.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("total mass 0 kg"), std::string::npos) << e;
}

TEST(UrdfErrors, InertiaNotPositiveDefinite) {
  // a point mass as a moving body
  std::string e = error_of(one_link(inertial(2, "0 0 0", 0, 0, 0)));
  EXPECT_NE(e.find("bad.urdf:1: link 'base'"), std::string::npos) << e;
  EXPECT_NE(e.find("not positive definite"), std::string::npos) << e;
  // a link inertia with a negative eigenvalue, even if lumping could hide it
  e = error_of(one_link(inertial(2, "0 0 0", 1, 1, 1),
                        "<link name=\"odd\">" + inertial(1, "0 0 0", 0.1, 0.1, -0.1) +
                            "</link><joint name=\"f\" type=\"fixed\"><parent link=\"base\"/><child link=\"odd\"/>"
                            "</joint>"));
  EXPECT_NE(e.find("link 'odd'"), std::string::npos) << e;
  EXPECT_NE(e.find("not positive semi-definite"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.1"), std::string::npos) << e;
  // principal moments that no mass distribution has (A + B < C)
  e = error_of(one_link(inertial(2, "0 0 0", 0.1, 0.1, 1)));
  EXPECT_NE(e.find("link 'base'"), std::string::npos) << e;
  EXPECT_NE(e.find("triangle inequality"), std::string::npos) << e;
  // a moving body with no mass behind a joint
  e = error_of(one_link(inertial(2, "0 0 0", 1, 1, 1),
                        "<link name=\"ghost\"/><joint name=\"j\" type=\"revolute\"><parent link=\"base\"/>"
                        "<child link=\"ghost\"/>" + kLimit + "</joint>"));
  EXPECT_NE(e.find("link 'ghost'"), std::string::npos) << e;
  EXPECT_NE(e.find("lumped mass 0 kg"), std::string::npos) << e;
}

TEST(UrdfErrors, ZeroJointAxis) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  std::string e = error_of(one_link(in, "<link name=\"b\">" + in + "</link>\n\n<joint name=\"j\" type=\"revolute\">"
                                            "<parent link=\"base\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/>" +
                                            kLimit + "</joint>"));
  EXPECT_NE(e.find("bad.urdf:3: joint 'j'"), std::string::npos) << e;
  EXPECT_NE(e.find("zero joint axis xyz=\"0 0 0\""), std::string::npos) << e;
}

TEST(UrdfErrors, FrozenJointMissing) {
  std::string e = error_of(lumping_urdf(), {"hinge", "elbow"});
  EXPECT_NE(e.find("bad.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("frozen joint 'elbow'"), std::string::npos) << e;
}

TEST(UrdfErrors, NanAndInfInNumbers) {
  std::string e = error_of(one_link("\n<inertial><origin xyz=\"0 nan 0\"/><mass value=\"1\"/>"
                                    "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"));
  EXPECT_NE(e.find("bad.urdf:2: <origin> of link 'base'"), std::string::npos) << e;
  EXPECT_NE(e.find("xyz=\"0 nan 0\""), std::string::npos) << e;
  e = error_of(one_link("<inertial><mass value=\"inf\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\""
                        " izz=\"1\"/></inertial>"));
  EXPECT_NE(e.find("<mass> of link 'base'"), std::string::npos) << e;
  EXPECT_NE(e.find("value=\"inf\""), std::string::npos) << e;
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  e = error_of(one_link(in, "<link name=\"b\">" + in + "</link><joint name=\"j\" type=\"revolute\">"
                                "<parent link=\"base\"/><child link=\"b\"/>"
                                "<limit lower=\"-1\" upper=\"1e999\" effort=\"1\" velocity=\"1\"/></joint>"));
  EXPECT_NE(e.find("<limit> of joint 'j'"), std::string::npos) << e;
  EXPECT_NE(e.find("upper=\"1e999\""), std::string::npos) << e;
}

// urdfdom reads mass value="abc" as 0 kg: the scan names the attribute and the word
TEST(UrdfErrors, AWordThatIsNotANumber) {
  const std::string e = error_of(one_link("\n<inertial><mass value=\"abc\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
                                          "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"));
  EXPECT_NE(e.find("bad.urdf:2: <mass> of link 'base': value=\"abc\": 'abc' is not a number"), std::string::npos) << e;
}

// a byte that is not UTF-8 (fuzz_urdf's find: tinyxml took name="t\xd6" as two characters, and the
// file write_urdf made of it, declared UTF-8, did not load); UTF-8 names load and write back
TEST(UrdfErrors, BytesThatAreNotUtf8AreRefused) {
  const std::string inertia = "<inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                              "iyz=\"0\" izz=\"1\"/></inertial>";
  auto urdf_named = [&](const std::string& name) {
    return "<robot name=\"" + name + "\"><link name=\"base\">" + inertia + "</link></robot>";
  };
  const std::string e = error_of(urdf_named("t\xd6"));
  EXPECT_NE(e.find("bad.urdf:1: byte 0xd6 at offset 14 is not UTF-8"), std::string::npos) << e;
  for (const char* bad : {"\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82"})
    EXPECT_NE(error_of(urdf_named(bad)).find("is not UTF-8"), std::string::npos) << bad;
  const sim::Model m = robot::load_urdf_string(urdf_named("t\xc3\xb6\xe2\x82\xac\xf0\x9f\x90\x95"), "t.urdf");
  EXPECT_EQ(m.name, "t\xc3\xb6\xe2\x82\xac\xf0\x9f\x90\x95");
  EXPECT_EQ(robot::load_urdf_string(robot::write_urdf(m), "written.urdf").name, m.name);
}

// 50,000 nested elements overflow tinyxml's recursion: refused by the linear scan first
TEST(UrdfErrors, DeepNestingIsRefusedBeforeParsing) {
  std::string deep;
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  const std::string e = error_of(one_link("", deep));
  EXPECT_NE(e.find("bad.urdf:1: <a> nested 101 levels deep, more than 100"), std::string::npos) << e;
  // and so is the same without its closing tags
  const std::string open = error_of(one_link("", deep.substr(0, 3 * 50000)));
  EXPECT_NE(open.find("nested 101 levels deep"), std::string::npos) << open;
}

TEST(UrdfErrors, MimicJoint) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  std::string e = error_of(one_link(in, "<link name=\"b\">" + in + "</link><link name=\"c\">" + in +
                                            "</link><joint name=\"j\" type=\"revolute\"><parent link=\"base\"/>"
                                            "<child link=\"b\"/>" + kLimit + "</joint><joint name=\"k\" "
                                            "type=\"revolute\"><parent link=\"base\"/><child link=\"c\"/>" +
                                            kLimit + "<mimic joint=\"j\" multiplier=\"2\"/></joint>"));
  EXPECT_NE(e.find("joint 'k'"), std::string::npos) << e;
  EXPECT_NE(e.find("<mimic> of joint 'j'"), std::string::npos) << e;
}

TEST(UrdfErrors, LimitsOutOfOrder) {
  std::string in = inertial(1, "0 0 0", 0.1, 0.1, 0.1);
  std::string e = error_of(one_link(in, "<link name=\"b\">" + in + "</link><joint name=\"j\" type=\"revolute\">"
                                            "<parent link=\"base\"/><child link=\"b\"/>"
                                            "<limit lower=\"2\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"));
  EXPECT_NE(e.find("joint 'j'"), std::string::npos) << e;
  EXPECT_NE(e.find("lower=2 is above upper=1"), std::string::npos) << e;
}

// load_urdf reads the file and names it as the source
TEST(Urdf, LoadsFromFile) {
  std::string path = std::string(HERD_BINARY_DIR) + "/urdf_test_lumping.urdf";
  std::ofstream(path) << lumping_urdf();
  sim::Model m = robot::load_urdf(path);
  EXPECT_EQ(m.source, path);
  EXPECT_EQ(m.nbody, 2);
  std::remove(path.c_str());
}
