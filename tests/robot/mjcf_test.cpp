#include "robot/mjcf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "robot/anymal_d.h"
#include "tests/support/mujoco_util.h"

namespace {

using test_support::load_xml_string;

// rotation about a unit axis (Rodrigues), row-major
sim::Mat3d axis_angle(sim::Vec3d a, double t) {
  double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& c : a) c /= n;
  double c = std::cos(t), s = std::sin(t), k = 1.0 - c;
  return {c + a[0] * a[0] * k,        a[0] * a[1] * k - a[2] * s, a[0] * a[2] * k + a[1] * s,
          a[1] * a[0] * k + a[2] * s, c + a[1] * a[1] * k,        a[1] * a[2] * k - a[0] * s,
          a[2] * a[0] * k - a[1] * s, a[2] * a[1] * k + a[0] * s, c + a[2] * a[2] * k};
}

sim::Mat3d identity() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

void add_body(sim::Model& m, const std::string& name, int parent, sim::Vec3d pos, sim::Mat3d rot, double mass,
              sim::Vec3d com, sim::Mat3d inertia) {
  m.body_name.push_back(name);
  m.body_parent.push_back(parent);
  m.body_pos.push_back(pos);
  m.body_rot.push_back(rot);
  m.body_mass.push_back(mass);
  m.body_com.push_back(com);
  m.body_inertia.push_back(inertia);
  m.nbody++;
}

void add_joint(sim::Model& m, const std::string& name, sim::JointType type, sim::Vec3d axis, bool limited,
               double lo, double hi) {
  m.jnt_name.push_back(name);
  m.jnt_type.push_back(type);
  m.jnt_axis.push_back(axis);
  m.jnt_limited.push_back(limited);
  m.jnt_lower.push_back(lo);
  m.jnt_upper.push_back(hi);
  m.jnt_effort.push_back(80.0);
  m.jnt_velocity.push_back(7.5);
  m.jnt_damping.push_back(0.3);  // must not reach MuJoCo: Herd's dynamics apply no damping
  m.njnt++;
}

void add_geom(sim::Model& m, const std::string& name, sim::GeomType type, int body, sim::Vec3d pos, sim::Mat3d rot,
              sim::Vec3d size) {
  m.geom_name.push_back(name);
  m.geom_type.push_back(type);
  m.geom_body.push_back(body);
  m.geom_pos.push_back(pos);
  m.geom_rot.push_back(rot);
  m.geom_size.push_back(size);
  m.ngeom++;
}

// a small branching robot with every joint and geom kind, rotated frames and full inertias;
// ids in depth-first order: base 0, hip 1, thigh 2, foot 3 (leaf), then slider 4 on the base
sim::Model test_robot() {
  sim::Model m;
  m.name = "test_robot";
  m.gravity = {0.1, -0.2, -9.81};
  add_body(m, "base", -1, {0, 0, 0}, identity(), 10.0 / 3.0, {0.01, -0.02, 0.03},
           {0.3, 0.01, -0.02, 0.01, 0.4, 0.03, -0.02, 0.03, 0.5});
  add_body(m, "hip", 0, {0.3, 0.1, 0.0}, axis_angle({0, 0, 1}, 0.3), 1.1, {0.0, 0.05, 0.0},
           {0.002, 0.0001, 0, 0.0001, 0.003, 0, 0, 0, 0.0025});
  add_body(m, "thigh", 1, {0.1, 0.0, -0.05}, axis_angle({1, 2, 3}, 1.1), 0.1 + 0.2, {0.0, 0.0, -0.1},
           {0.01, 0, 0.001, 0, 0.012, -0.0005, 0.001, -0.0005, 0.004});
  add_body(m, "foot", 2, {0.0, 0.0, -0.25}, identity(), 0.2, {0.0, 0.0, -0.01},
           {0.0001, 0, 0, 0, 0.00012, 0, 0, 0, 0.00008});
  add_body(m, "slider", 0, {-0.2, 0.0, 0.1}, axis_angle({0, 1, 0}, -2.5), 0.7, {0, 0, 0},
           {0.001, 0, 0, 0, 0.001, 0, 0, 0, 0.001});
  add_joint(m, "hip_j", sim::JointType::Revolute, {1, 0, 0}, true, -0.7, 0.5);
  add_joint(m, "thigh_j", sim::JointType::Revolute, {0, 0.6, 0.8}, false, 0.0, 0.0);
  add_joint(m, "foot_j", sim::JointType::Revolute, {0, 1, 0}, true, -1.0, 1.0);
  add_joint(m, "slider_j", sim::JointType::Prismatic, {0, 0, 1}, true, -0.1, 0.2);
  m.nq = 7 + m.njnt;
  m.nv = 6 + m.njnt;
  add_geom(m, "base/0", sim::GeomType::Box, 0, {0.0, 0.0, 0.05}, axis_angle({0, 0, 1}, 0.2), {0.3, 0.15, 0.1});
  add_geom(m, "base/1", sim::GeomType::Cylinder, 0, {0.2, 0.0, 0.0}, axis_angle({1, 0, 0}, M_PI / 2),
           {0.05, 0.08, 0});
  add_geom(m, "thigh/0", sim::GeomType::Cylinder, 2, {0.0, 0.0, -0.1}, identity(), {0.03, 0.1, 0});
  add_geom(m, "foot/0", sim::GeomType::Sphere, 3, {0.0, 0.0, -0.02}, identity(), {0.031455, 0, 0});
  return m;
}

double max_abs_diff(const double* a, const double* b, int n) {
  double d = 0.0;
  for (int i = 0; i < n; ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

sim::Mat3d mat_of_quat(const mjtNum* q) {
  mjtNum r[9];
  mju_quat2Mat(r, q);
  sim::Mat3d out;
  for (int k = 0; k < 9; ++k) out[k] = r[k];
  return out;
}

}  // namespace

// the export loads and MuJoCo sees the same tree: world + bodies, one free joint, then the joints
TEST(Mjcf, LoadsWithTheSameStructure) {
  sim::Model m = test_robot();
  auto mj = load_xml_string(robot::to_mjcf(m));
  ASSERT_EQ(mj->nbody, m.nbody + 1);  // MuJoCo's body 0 is the world
  EXPECT_EQ(mj->nq, m.nq);
  EXPECT_EQ(mj->nv, m.nv);
  EXPECT_EQ(mj->njnt, m.njnt + 1);
  EXPECT_EQ(mj->ngeom, m.ngeom);
  EXPECT_EQ(mj->jnt_type[0], mjJNT_FREE);
  for (int i = 0; i < m.nbody; ++i) {
    EXPECT_EQ(mj_name2id(mj.get(), mjOBJ_BODY, m.body_name[i].c_str()), i + 1) << m.body_name[i];
    EXPECT_EQ(mj->body_parentid[i + 1], m.body_parent[i] + 1) << m.body_name[i];
  }
  for (int j = 0; j < m.njnt; ++j) {
    int id = mj_name2id(mj.get(), mjOBJ_JOINT, m.jnt_name[j].c_str());
    ASSERT_EQ(id, j + 1) << m.jnt_name[j];
    EXPECT_EQ(mj->jnt_bodyid[id], j + 2);
    EXPECT_EQ(mj->jnt_qposadr[id], 7 + j);
    EXPECT_EQ(mj->jnt_dofadr[id], 6 + j);
  }
}

// masses, CoMs and inertia tensors survive the export (MuJoCo diagonalizes: rebuild the tensor)
TEST(Mjcf, KeepsMassesAndInertias) {
  sim::Model m = test_robot();
  auto mj = load_xml_string(robot::to_mjcf(m));
  for (int i = 0; i < m.nbody; ++i) {
    SCOPED_TRACE(m.body_name[i]);
    EXPECT_EQ(mj->body_mass[i + 1], m.body_mass[i]);  // bit for bit: no bound, no rescaling
    EXPECT_EQ(max_abs_diff(mj->body_ipos + 3 * (i + 1), m.body_com[i].data(), 3), 0.0);
    auto I = test_support::mujoco_body_inertia(mj.get(), i + 1);
    double scale = std::max({m.body_inertia[i][0], m.body_inertia[i][4], m.body_inertia[i][8]});
    EXPECT_LE(max_abs_diff(I.data(), m.body_inertia[i].data(), 9), 1e-14 * scale);
  }
}

// body frames, joint axes and ranges, and nothing MuJoCo would add to the dynamics
TEST(Mjcf, KeepsFramesAndJoints) {
  sim::Model m = test_robot();
  auto mj = load_xml_string(robot::to_mjcf(m));
  for (int i = 0; i < m.nbody; ++i) {
    SCOPED_TRACE(m.body_name[i]);
    EXPECT_EQ(max_abs_diff(mj->body_pos + 3 * (i + 1), m.body_pos[i].data(), 3), 0.0);
    sim::Mat3d r = mat_of_quat(mj->body_quat + 4 * (i + 1));
    EXPECT_LE(max_abs_diff(r.data(), m.body_rot[i].data(), 9), 1e-15);
  }
  for (int j = 0; j < m.njnt; ++j) {
    SCOPED_TRACE(m.jnt_name[j]);
    int id = j + 1;
    EXPECT_EQ(mj->jnt_type[id], m.jnt_type[j] == sim::JointType::Prismatic ? mjJNT_SLIDE : mjJNT_HINGE);
    EXPECT_LE(max_abs_diff(mj->jnt_axis + 3 * id, m.jnt_axis[j].data(), 3), 1e-16);
    EXPECT_EQ(max_abs_diff(mj->jnt_pos + 3 * id, std::array<double, 3>{0, 0, 0}.data(), 3), 0.0);
    EXPECT_EQ(mj->jnt_limited[id] != 0, m.jnt_limited[j]);
    if (m.jnt_limited[j]) {
      EXPECT_EQ(mj->jnt_range[2 * id], m.jnt_lower[j]);
      EXPECT_EQ(mj->jnt_range[2 * id + 1], m.jnt_upper[j]);
    }
    EXPECT_EQ(mj->jnt_stiffness[id], 0.0);
  }
  for (int d = 0; d < mj->nv; ++d) {
    EXPECT_EQ(mj->dof_armature[d], 0.0) << "dof " << d;
    EXPECT_EQ(mj->dof_damping[d], 0.0) << "dof " << d;
    EXPECT_EQ(mj->dof_frictionloss[d], 0.0) << "dof " << d;
  }
  EXPECT_EQ(mj->nu, 0);
  EXPECT_EQ(max_abs_diff(mj->opt.gravity, m.gravity.data(), 3), 0.0);
}

// collision primitives: type, size, pose in the body frame, body, and no self-collision by default
TEST(Mjcf, KeepsGeoms) {
  sim::Model m = test_robot();
  auto mj = load_xml_string(robot::to_mjcf(m));
  for (int g = 0; g < m.ngeom; ++g) {
    SCOPED_TRACE(m.geom_name[g]);
    int id = mj_name2id(mj.get(), mjOBJ_GEOM, m.geom_name[g].c_str());
    ASSERT_GE(id, 0);
    EXPECT_EQ(mj->geom_bodyid[id], m.geom_body[g] + 1);
    int type = m.geom_type[g] == sim::GeomType::Sphere ? mjGEOM_SPHERE
               : m.geom_type[g] == sim::GeomType::Box  ? mjGEOM_BOX
                                                       : mjGEOM_CYLINDER;
    EXPECT_EQ(mj->geom_type[id], type);
    int n = type == mjGEOM_SPHERE ? 1 : type == mjGEOM_BOX ? 3 : 2;
    EXPECT_EQ(max_abs_diff(mj->geom_size + 3 * id, m.geom_size[g].data(), n), 0.0);
    EXPECT_EQ(max_abs_diff(mj->geom_pos + 3 * id, m.geom_pos[g].data(), 3), 0.0);
    sim::Mat3d r = mat_of_quat(mj->geom_quat + 4 * id);
    EXPECT_LE(max_abs_diff(r.data(), m.geom_rot[g].data(), 9), 1e-15);
    EXPECT_EQ(mj->geom_contype[id], 1);
    EXPECT_EQ(mj->geom_conaffinity[id], 0);
  }
}

// the default options and each switch reach mjOption
TEST(Mjcf, Options) {
  sim::Model m = test_robot();
  auto def = load_xml_string(robot::to_mjcf(m));
  EXPECT_EQ(def->opt.timestep, 0.005);
  EXPECT_EQ(def->opt.integrator, mjINT_EULER);
  EXPECT_EQ(def->opt.disableflags, 0);

  robot::MjcfOptions o;
  o.timestep = 1e-4;
  o.integrator = robot::MjcfIntegrator::RK4;
  o.contacts = false;
  o.joint_limits = false;
  o.self_collision = true;
  o.floor = true;
  auto mj = load_xml_string(robot::to_mjcf(m, o));
  EXPECT_EQ(mj->opt.timestep, 1e-4);
  EXPECT_EQ(mj->opt.integrator, mjINT_RK4);
  EXPECT_EQ(mj->opt.disableflags, mjDSBL_CONTACT | mjDSBL_LIMIT);
  EXPECT_EQ(mj->ngeom, m.ngeom + 1);
  int floor = mj_name2id(mj.get(), mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  EXPECT_EQ(mj->geom_type[floor], mjGEOM_PLANE);
  EXPECT_EQ(mj->geom_bodyid[floor], 0);
  EXPECT_EQ(mj->geom_conaffinity[mj_name2id(mj.get(), mjOBJ_GEOM, "foot/0")], 1);
  // limits off keeps the ranges in the file (only the constraint is disabled)
  EXPECT_EQ(mj->jnt_limited[1], 1);

  EXPECT_EQ(robot::parse_mjcf_integrator("Euler"), robot::MjcfIntegrator::Euler);
  EXPECT_EQ(robot::parse_mjcf_integrator("RK4"), robot::MjcfIntegrator::RK4);
  EXPECT_STREQ(robot::mjcf_integrator_name(robot::MjcfIntegrator::RK4), "RK4");
}

// bad option values and broken models are rejected with a message naming the culprit
TEST(Mjcf, RejectsBadInput) {
  sim::Model m = test_robot();
  auto expect_error = [&](const sim::Model& model, const robot::MjcfOptions& o, const std::string& needle) {
    try {
      robot::to_mjcf(model, o);
      ADD_FAILURE() << "no error, expected one naming '" << needle << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  for (double dt : {0.0, -0.001, double(NAN), double(INFINITY)}) {
    robot::MjcfOptions o;
    o.timestep = dt;
    expect_error(m, o, "timestep");
  }
  robot::MjcfOptions bad_int;
  bad_int.integrator = static_cast<robot::MjcfIntegrator>(7);
  expect_error(m, bad_int, "integrator");
  EXPECT_THROW(robot::parse_mjcf_integrator("rk4"), std::invalid_argument);
  EXPECT_THROW(robot::parse_mjcf_integrator("implicit"), std::invalid_argument);

  robot::MjcfOptions hf;
  hf.heightfield_enabled = true;
  hf.heightfield.nrow = 3;
  hf.heightfield.ncol = 3;
  hf.heightfield.height = {0, 0, 0, 0, 0, 0, 0, 0};
  expect_error(m, hf, "heightfield.height");
  hf.heightfield.height.push_back(NAN);
  expect_error(m, hf, "heightfield.height[8]");
  hf.heightfield.height.back() = 0.0;
  hf.heightfield.spacing = 0.0;
  expect_error(m, hf, "heightfield.spacing");

  robot::MjcfOptions o;
  sim::Model b = m;
  b.body_mass[2] = 0.0;
  expect_error(b, o, "'thigh'");
  b = m;
  b.body_inertia[1][0] = -1.0;
  expect_error(b, o, "positive definite");
  b = m;
  b.body_inertia[1][1] = 0.5;
  expect_error(b, o, "symmetric");
  b = m;
  b.jnt_axis[0] = {1, 1, 0};
  expect_error(b, o, "'hip_j'");
  b = m;
  b.jnt_lower[0] = 1.0;
  expect_error(b, o, "range");
  b = m;
  b.body_parent[3] = 3;
  expect_error(b, o, "parent");
  b = m;
  b.body_parent[3] = 1;  // foot on the hip, slider on the thigh: depth-first is 0 1 2 4 3
  b.body_parent[4] = 2;
  expect_error(b, o, "depth-first");
  b = m;
  b.geom_size[3] = {-0.1, 0, 0};
  expect_error(b, o, "'foot/0'");
  b = m;
  b.body_rot[1][0] = 2.0;
  expect_error(b, o, "orthonormal");
  b = m;
  b.body_com.pop_back();
  expect_error(b, o, "body_com");
}

// numbers carry 17 significant digits: awkward doubles come back bit for bit
TEST(Mjcf, NumbersRoundTripExactly) {
  sim::Model m = test_robot();
  m.body_mass[1] = 0.1 + 0.2;                 // 0.30000000000000004
  m.body_pos[2] = {1.0 / 3.0, -2.0 / 7.0, 1e-300};
  auto mj = load_xml_string(robot::to_mjcf(m));
  EXPECT_EQ(mj->body_mass[2], 0.1 + 0.2);
  EXPECT_EQ(mj->body_pos[9], 1.0 / 3.0);
  EXPECT_EQ(mj->body_pos[10], -2.0 / 7.0);
  EXPECT_EQ(mj->body_pos[11], 1e-300);
}

// names with XML special characters are escaped, not broken
TEST(Mjcf, EscapesNames) {
  sim::Model m = test_robot();
  m.body_name[1] = "hip<&\"'>";
  m.name = "a&b";
  auto mj = load_xml_string(robot::to_mjcf(m));
  EXPECT_EQ(mj_name2id(mj.get(), mjOBJ_BODY, "hip<&\"'>"), 2);
}

// the heightfield placeholder: a ray straight down hits each sample at its height
TEST(Mjcf, HeightfieldSamplesAtTheirHeights) {
  sim::Model m = test_robot();
  robot::MjcfOptions o;
  o.heightfield_enabled = true;
  auto& h = o.heightfield;
  h.nrow = 4;
  h.ncol = 5;
  h.spacing = 0.5;
  h.center_x = 1.0;
  h.center_y = -2.0;
  for (int r = 0; r < h.nrow; ++r)
    for (int c = 0; c < h.ncol; ++c) h.height.push_back(0.1 * r - 0.03 * c * c + 0.2);
  auto mj = load_xml_string(robot::to_mjcf(m, o));
  ASSERT_EQ(mj->nhfield, 1);
  ASSERT_EQ(mj->hfield_nrow[0], h.nrow);
  ASSERT_EQ(mj->hfield_ncol[0], h.ncol);
  std::vector<float> data = robot::mjcf_hfield_data(h);
  std::copy(data.begin(), data.end(), mj->hfield_data + mj->hfield_adr[0]);
  test_support::MjDataPtr d(mj_makeData(mj.get()));
  mj_forward(mj.get(), d.get());
  int terrain = mj_name2id(mj.get(), mjOBJ_GEOM, "terrain");
  ASSERT_GE(terrain, 0);
  for (int r = 0; r < h.nrow; ++r)
    for (int c = 0; c < h.ncol; ++c) {
      double x = h.center_x + (c - 0.5 * (h.ncol - 1)) * h.spacing;
      double y = h.center_y + (r - 0.5 * (h.nrow - 1)) * h.spacing;
      // nudge inside the grid so the edge samples are hit too
      x += c == h.ncol - 1 ? -1e-9 : 1e-9;
      y += r == h.nrow - 1 ? -1e-9 : 1e-9;
      mjtNum pnt[3] = {x, y, 5.0}, dir[3] = {0, 0, -1};
      mjtByte groups[mjNGROUP] = {1, 1, 1, 1, 1, 1};
      int hit = -1;
      mjtNum dist = mj_ray(mj.get(), d.get(), pnt, dir, groups, 1, -1, &hit);
      ASSERT_EQ(hit, terrain) << "row " << r << " col " << c;
      // hfield_data is float: about 1e-7 of the height range
      EXPECT_NEAR(5.0 - dist, h.height[r * h.ncol + c], 1e-6) << "row " << r << " col " << c;
    }
}

// MuJoCo's own URDF import of the upstream file as an independent check of the total mass.
// MuJoCo cannot freeze the payload's two revolute joints and fuses the fixed links, so only
// the total mass is comparable with Herd's lumped model (the tree differs by those two joints).
TEST(Mjcf, UpstreamUrdfTotalMassInMujoco) {
  std::filesystem::path urdf = std::filesystem::path(HERD_SHARED_DIR) / "robots/anymal_d/anymal.urdf";
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << urdf << " is absent";
  std::ifstream in(urdf);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  // a floating root (else MuJoCo fuses the base into the world and drops its mass), masses from
  // <inertial> only (else MuJoCo gives inertia-less links geom masses), no visual meshes
  const std::string tag = "<robot name=\"anymal\">";
  auto at = xml.find(tag);
  ASSERT_NE(at, std::string::npos);
  xml.insert(at + tag.size(),
             "<mujoco><compiler discardvisual=\"true\" inertiafromgeom=\"false\"/></mujoco>"
             "<link name=\"world\"/><joint name=\"floating\" type=\"floating\"><parent link=\"world\"/>"
             "<child link=\"base\"/></joint>");
  auto mj = load_xml_string(xml, ".urdf");
  double total = 0.0;
  for (int i = 0; i < mj->nbody; ++i) total += mj->body_mass[i];
  EXPECT_NEAR(total, 57.028, 5e-4);
  EXPECT_EQ(mj->nv, 6 + 12 + 2);  // 12 leg joints + the payload's pan and tilt
}

// Herd's ANYmal D (13 bodies, 12 revolute joints) exports with its masses, inertias and geoms intact
TEST(Mjcf, AnymalD) {
  sim::Model m = robot::load_anymal_d();
  auto mj = load_xml_string(robot::to_mjcf(m));
  ASSERT_EQ(mj->nbody, 14);
  EXPECT_EQ(mj->nq, 19);
  EXPECT_EQ(mj->nv, 18);
  ASSERT_EQ(mj->ngeom, m.ngeom);
  double total = 0.0;
  for (int i = 0; i < m.nbody; ++i) {
    SCOPED_TRACE(m.body_name[i]);
    EXPECT_EQ(mj->body_mass[i + 1], m.body_mass[i]);
    total += mj->body_mass[i + 1];
    auto I = test_support::mujoco_body_inertia(mj.get(), i + 1);
    double scale = std::max({m.body_inertia[i][0], m.body_inertia[i][4], m.body_inertia[i][8]});
    EXPECT_LE(max_abs_diff(I.data(), m.body_inertia[i].data(), 9), 1e-14 * scale);
  }
  EXPECT_NEAR(total, 57.028, 5e-4);
  for (int g = 0; g < m.ngeom; ++g) {
    int id = mj_name2id(mj.get(), mjOBJ_GEOM, m.geom_name[g].c_str());
    ASSERT_GE(id, 0) << m.geom_name[g];
    EXPECT_EQ(mj->geom_bodyid[id], m.geom_body[g] + 1) << m.geom_name[g];
  }
  int feet = 0;
  for (int g = 0; g < mj->ngeom; ++g) feet += mj->geom_type[g] == mjGEOM_SPHERE;
  EXPECT_EQ(feet, 4);
}

// with a floor and contacts on, the dropped (unactuated) robot first lands on its four feet and
// then collapses onto the floor without passing through it; robot geoms never touch each other
// unless self_collision is on
TEST(Mjcf, FloorContactsAndNoSelfCollision) {
  sim::Model m = robot::load_anymal_d();
  robot::MjcfOptions o;
  o.floor = true;
  for (bool self : {false, true}) {
    SCOPED_TRACE(self ? "self_collision on" : "self_collision off");
    o.self_collision = self;
    auto mj = load_xml_string(robot::to_mjcf(m, o));
    test_support::MjDataPtr d(mj_makeData(mj.get()));
    d->qpos[2] = 0.6;
    std::vector<double> q0 = robot::anymal_d_default_joint_angles(m);
    for (int j = 0; j < m.njnt; ++j) d->qpos[7 + j] = q0[j];
    int floor = mj_name2id(mj.get(), mjOBJ_GEOM, "floor");
    std::set<int> feet;
    int robot_robot = 0;
    for (int step = 0; step < 200; ++step) {  // 1 s
      mj_step(mj.get(), d.get());
      for (int c = 0; c < d->ncon; ++c) {
        int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
        if (g1 != floor && g2 != floor) ++robot_robot;
        int other = g1 == floor ? g2 : g1;
        if ((g1 == floor || g2 == floor) && mj->geom_type[other] == mjGEOM_SPHERE) feet.insert(other);
      }
    }
    EXPECT_EQ(feet.size(), 4u);
    EXPECT_GT(d->qpos[2], 0.05) << "the base sank into the floor";
    EXPECT_LT(d->qpos[2], 0.3) << "the unactuated robot should have collapsed";
    if (!self) {
      EXPECT_EQ(robot_robot, 0);
    }
  }
}

// the visual extras: a skybox, the ground material on the terrain and floor, a light; the physics
// (bodies, joints, geoms' collision flags, options) is that of the file without them
TEST(Mjcf, VisualExtrasLeaveThePhysicsAlone) {
  sim::Model m = test_robot();
  robot::MjcfOptions o;
  o.floor = true;
  o.heightfield_enabled = true;
  o.heightfield.nrow = 3;
  o.heightfield.ncol = 3;
  o.heightfield.height.assign(9, 0.25);
  auto plain = load_xml_string(robot::to_mjcf(m, o));
  o.visual = true;
  auto vis = load_xml_string(robot::to_mjcf(m, o));
  EXPECT_EQ(plain->ntex, 0);
  EXPECT_EQ(plain->nlight, 0);
  EXPECT_EQ(vis->ntex, 2);
  EXPECT_EQ(vis->nlight, 1);
  ASSERT_EQ(vis->nmat, 1);
  EXPECT_EQ(mj_name2id(vis.get(), mjOBJ_LIGHT, "herd_sun"), 0);
  for (const char* g : {"terrain", "floor"})
    EXPECT_EQ(vis->geom_matid[mj_name2id(vis.get(), mjOBJ_GEOM, g)], mj_name2id(vis.get(), mjOBJ_MATERIAL, "herd_ground")) << g;
  ASSERT_EQ(vis->ngeom, plain->ngeom);
  EXPECT_EQ(vis->nbody, plain->nbody);
  EXPECT_EQ(vis->njnt, plain->njnt);
  for (int g = 0; g < vis->ngeom; ++g) {
    EXPECT_EQ(vis->geom_type[g], plain->geom_type[g]) << g;
    EXPECT_EQ(vis->geom_contype[g], plain->geom_contype[g]) << g;
    EXPECT_EQ(vis->geom_conaffinity[g], plain->geom_conaffinity[g]) << g;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(vis->geom_friction[3 * g + k], plain->geom_friction[3 * g + k]) << g;
  }
  EXPECT_EQ(vis->opt.timestep, plain->opt.timestep);
}
