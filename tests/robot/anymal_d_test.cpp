#include "robot/anymal_d.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "robot/urdf.h"

namespace {

const std::string kUpstream = std::string(HERD_SHARED_DIR) + "/robots/anymal_d/anymal.urdf";

std::string read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

const std::vector<std::string> kJoints = {"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                          "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};

void expect_near(const double* a, const double* b, int n, double tol, const std::string& what) {
  for (int k = 0; k < n; ++k) EXPECT_NEAR(a[k], b[k], tol) << what << " [" << k << "]";
}

// every number of two models agrees to `tol`; names, types and structure exactly
void expect_same_model(const sim::Model& a, const sim::Model& b, double tol) {
  ASSERT_EQ(a.nbody, b.nbody);
  ASSERT_EQ(a.njnt, b.njnt);
  ASSERT_EQ(a.ngeom, b.ngeom);
  EXPECT_EQ(a.nq, b.nq);
  EXPECT_EQ(a.nv, b.nv);
  EXPECT_EQ(a.body_name, b.body_name);
  EXPECT_EQ(a.body_parent, b.body_parent);
  for (int i = 0; i < a.nbody; ++i) {
    const std::string n = "body " + a.body_name[i];
    EXPECT_NEAR(a.body_mass[i], b.body_mass[i], tol) << n;
    expect_near(a.body_com[i].data(), b.body_com[i].data(), 3, tol, n + " com");
    expect_near(a.body_inertia[i].data(), b.body_inertia[i].data(), 9, tol, n + " inertia");
    expect_near(a.body_pos[i].data(), b.body_pos[i].data(), 3, tol, n + " pos");
    expect_near(a.body_rot[i].data(), b.body_rot[i].data(), 9, tol, n + " rot");
  }
  EXPECT_EQ(a.jnt_name, b.jnt_name);
  EXPECT_EQ(a.jnt_type, b.jnt_type);
  EXPECT_EQ(a.jnt_limited, b.jnt_limited);
  for (int j = 0; j < a.njnt; ++j) {
    const std::string n = "joint " + a.jnt_name[j];
    expect_near(a.jnt_axis[j].data(), b.jnt_axis[j].data(), 3, tol, n + " axis");
    EXPECT_NEAR(a.jnt_lower[j], b.jnt_lower[j], tol) << n;
    EXPECT_NEAR(a.jnt_upper[j], b.jnt_upper[j], tol) << n;
    EXPECT_NEAR(a.jnt_effort[j], b.jnt_effort[j], tol) << n;
    EXPECT_NEAR(a.jnt_velocity[j], b.jnt_velocity[j], tol) << n;
    EXPECT_NEAR(a.jnt_damping[j], b.jnt_damping[j], tol) << n;
  }
  EXPECT_EQ(a.geom_name, b.geom_name);
  EXPECT_EQ(a.geom_type, b.geom_type);
  EXPECT_EQ(a.geom_body, b.geom_body);
  for (int g = 0; g < a.ngeom; ++g) {
    const std::string n = "geom " + a.geom_name[g];
    expect_near(a.geom_pos[g].data(), b.geom_pos[g].data(), 3, tol, n + " pos");
    expect_near(a.geom_rot[g].data(), b.geom_rot[g].data(), 9, tol, n + " rot");
    expect_near(a.geom_size[g].data(), b.geom_size[g].data(), 3, tol, n + " size");
  }
}

// MuJoCo's own URDF import as an independent oracle of the lumping: `text` gets a free root joint,
// fused static bodies, no visuals, and no inertia invented from geoms (the upstream base link has
// collision shapes but no <inertial>: MuJoCo's default would give it 51.7 kg of "geom density" mass)
void expect_matches_mujoco(const sim::Model& m, std::string text, const std::string& tag, bool fused) {
  const std::string robot_tag = "<robot name=\"" + m.name + "\">";
  size_t at = text.find(robot_tag);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + robot_tag.size(),
              "<mujoco><compiler discardvisual=\"true\" fusestatic=\"true\" balanceinertia=\"false\" "
              "inertiafromgeom=\"false\"/></mujoco><link name=\"world\"/><joint name=\"root\" type=\"floating\">"
              "<parent link=\"world\"/><child link=\"" + m.body_name[0] + "\"/></joint>");
  const std::string path = std::string(HERD_BINARY_DIR) + "/anymal_d_test_mujoco_" + tag + ".urdf";
  std::ofstream(path) << text;
  char err[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> mj(mj_loadXML(path.c_str(), nullptr, err, sizeof err), mj_deleteModel);
  std::remove(path.c_str());
  ASSERT_TRUE(mj) << err;
  ASSERT_EQ(mj->nbody, m.nbody + 1);  // MuJoCo's world is body 0
  ASSERT_EQ(mj->ngeom, m.ngeom);
  for (int b = 0; b < m.nbody; ++b) {
    const int k = b + 1;
    const std::string n = "body " + m.body_name[b];
    EXPECT_EQ(mj_id2name(mj.get(), mjOBJ_BODY, k), m.body_name[b]);
    EXPECT_EQ(mj->body_parentid[k], m.body_parent[b] + 1) << n;
    EXPECT_NEAR(mj->body_mass[k], m.body_mass[b], 1e-9) << n;
    expect_near(mj->body_ipos + 3 * k, m.body_com[b].data(), 3, 1e-9, n + " com");
    // principal moments to 1e-10 (1e-6 of the trace where MuJoCo fused links: it sums them through
    // their principal axes); the full tensor R diag(I) R^T to 1e-6 of its trace, because MuJoCo's
    // 3x3 eigen solver gives the principal axes (body_iquat) to about 1e-6 rad
    Eigen::Matrix3d H = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.body_inertia[b].data());
    Eigen::Vector3d herd_moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(H).eigenvalues();
    Eigen::Vector3d mj_moments(mj->body_inertia + 3 * k);
    std::sort(mj_moments.data(), mj_moments.data() + 3);
    expect_near(mj_moments.data(), herd_moments.data(), 3, fused ? 1e-6 * H.trace() : 1e-10, n + " principal moments");
    double R[9], I[9] = {0};
    mju_quat2Mat(R, mj->body_iquat + 4 * k);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 3; ++a) I[3 * i + j] += R[3 * i + a] * mj->body_inertia[3 * k + a] * R[3 * j + a];
    expect_near(I, m.body_inertia[b].data(), 9, 1e-6 * H.trace(), n + " inertia");
    if (b == 0) continue;
    expect_near(mj->body_pos + 3 * k, m.body_pos[b].data(), 3, 1e-9, n + " pos");
    mju_quat2Mat(R, mj->body_quat + 4 * k);
    expect_near(R, m.body_rot[b].data(), 9, 1e-9, n + " rot");
    const int jnt = mj->body_jntadr[k];
    ASSERT_GE(jnt, 0) << n;
    EXPECT_EQ(mj_id2name(mj.get(), mjOBJ_JOINT, jnt), m.jnt_name[b - 1]);
    expect_near(mj->jnt_axis + 3 * jnt, m.jnt_axis[b - 1].data(), 3, 1e-12, n + " axis");
    EXPECT_NEAR(mj->jnt_range[2 * jnt], m.jnt_lower[b - 1], 1e-12) << n;
    EXPECT_NEAR(mj->jnt_range[2 * jnt + 1], m.jnt_upper[b - 1], 1e-12) << n;
  }
  // each Herd primitive is a MuJoCo geom on the same body, at the same place, of the same shape
  const int mj_type[3] = {mjGEOM_SPHERE, mjGEOM_BOX, mjGEOM_CYLINDER};
  for (int g = 0; g < m.ngeom; ++g) {
    int found = -1;
    for (int h = 0; h < mj->ngeom && found < 0; ++h) {
      if (mj->geom_bodyid[h] != m.geom_body[g] + 1 || mj->geom_type[h] != mj_type[int(m.geom_type[g])]) continue;
      double d = 0;
      for (int a = 0; a < 3; ++a) d += std::abs(mj->geom_pos[3 * h + a] - m.geom_pos[g][a]);
      if (d < 1e-9) found = h;
    }
    ASSERT_GE(found, 0) << "geom " << m.geom_name[g] << " has no MuJoCo counterpart";
    const int nsize = m.geom_type[g] == sim::GeomType::Sphere ? 1 : m.geom_type[g] == sim::GeomType::Box ? 3 : 2;
    expect_near(mj->geom_size + 3 * found, m.geom_size[g].data(), nsize, 1e-12, "geom " + m.geom_name[g] + " size");
    double R[9];
    mju_quat2Mat(R, mj->geom_quat + 4 * found);
    expect_near(R, m.geom_rot[g].data(), 9, 1e-9, "geom " + m.geom_name[g] + " rot");
  }
}

}  // namespace

// MuJoCo imports Herd's file as the same bodies, joints and shapes
TEST(AnymalD, ShippedMatchesMujocoImport) {
  expect_matches_mujoco(robot::load_anymal_d(), read(robot::anymal_d_urdf_path()), "shipped", false);
}

// MuJoCo's import of the upstream file, payload joints made fixed, lumps it as Herd does
TEST(AnymalD, UpstreamLumpingMatchesMujoco) {
  if (!std::filesystem::exists(kUpstream)) GTEST_SKIP() << kUpstream << " absent: MuJoCo comparison skipped";
  std::string text = read(kUpstream);
  for (const auto& j : robot::anymal_d_frozen_joints()) {
    const std::string from = "<joint name=\"" + j + "\" type=\"revolute\">";
    size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << j;
    text.replace(at, from.size(), "<joint name=\"" + j + "\" type=\"fixed\">");
  }
  expect_matches_mujoco(robot::load_urdf(kUpstream, robot::anymal_d_frozen_joints()), text, "upstream", true);
}

// the shipped description: 13 bodies, 18 DoF, 57.028 kg, the leg joints in URDF order
TEST(AnymalD, ShippedDescription) {
  sim::Model m = robot::load_anymal_d();
  EXPECT_EQ(m.source, robot::anymal_d_urdf_path());
  EXPECT_EQ(m.nbody, 13);
  EXPECT_EQ(m.njnt, 12);
  EXPECT_EQ(m.nq, 19);
  EXPECT_EQ(m.nv, 18);
  EXPECT_NEAR(m.total_mass(), 57.028, 5e-4);
  EXPECT_EQ(m.jnt_name, kJoints);
  EXPECT_EQ(m.body_name[0], "base");
  for (int j = 0; j < m.njnt; ++j) {
    EXPECT_EQ(m.jnt_type[j], sim::JointType::Revolute);
    EXPECT_TRUE(m.jnt_limited[j]);
    EXPECT_EQ(m.jnt_effort[j], 80.0);
    EXPECT_EQ(m.jnt_velocity[j], 8.5);
  }
  // each leg: hip on the base, thigh on the hip, shank on the thigh
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(m.body_parent[1 + 3 * leg], 0);
    EXPECT_EQ(m.body_parent[2 + 3 * leg], 1 + 3 * leg);
    EXPECT_EQ(m.body_parent[3 + 3 * leg], 2 + 3 * leg);
  }
  // four foot spheres of the spec's radius, one on each shank
  int feet = 0;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_type[g] != sim::GeomType::Sphere) continue;
    ++feet;
    EXPECT_EQ(m.geom_size[g][0], robot::anymal_d_foot_radius) << m.geom_name[g];
    EXPECT_NE(m.body_name[m.geom_body[g]].find("SHANK"), std::string::npos) << m.geom_name[g];
  }
  EXPECT_EQ(feet, 4);
}

// Herd's file carries the credit and the whole BSD-3-Clause notice, and nothing but primitives
TEST(AnymalD, FileHeaderAndContents) {
  std::string text = read(robot::anymal_d_urdf_path());
  EXPECT_NE(text.find("anymal_d_simple_description by ANYbotics"), std::string::npos);
  EXPECT_NE(text.find(robot::anymal_d_header()), std::string::npos);
  EXPECT_EQ(text.find("<mesh"), std::string::npos);
  EXPECT_EQ(text.find("<visual"), std::string::npos);
  const std::string license = std::string(HERD_SHARED_DIR) + "/robots/anymal_d/LICENSE";
  if (!std::filesystem::exists(license)) GTEST_SKIP() << license << " absent: licence text not compared";
  EXPECT_NE(text.find(read(license)), std::string::npos) << "the LICENSE text is not verbatim in the header";
}

// the upstream file (payload frozen) and Herd's file are the same model, and the file regenerates exactly
TEST(AnymalD, UpstreamAndShippedAgree) {
  if (!std::filesystem::exists(kUpstream)) GTEST_SKIP() << kUpstream << " absent: upstream comparison skipped";
  sim::Model up = robot::load_urdf(kUpstream, robot::anymal_d_frozen_joints());
  sim::Model herd = robot::load_anymal_d();
  EXPECT_NEAR(up.total_mass(), 57.028, 5e-4);
  EXPECT_EQ(up.jnt_name, kJoints);
  expect_same_model(up, herd, 1e-9);
  EXPECT_EQ(robot::write_urdf(up, robot::anymal_d_header()), read(robot::anymal_d_urdf_path()))
      << "robot/anymal_d.urdf is stale: regenerate it with herd model --write-urdf";
}

// without the freeze the payload joints are two more moving bodies
TEST(AnymalD, UpstreamWithoutFreezeHasPayloadJoints) {
  if (!std::filesystem::exists(kUpstream)) GTEST_SKIP() << kUpstream << " absent";
  sim::Model up = robot::load_urdf(kUpstream);
  EXPECT_EQ(up.njnt, 14);
  for (const auto& j : robot::anymal_d_frozen_joints()) EXPECT_GE(up.joint_id(j), 0) << j;
  EXPECT_NEAR(up.total_mass(), 57.028, 5e-4);
}

// SPEC §1's default pose and constants
TEST(AnymalD, DefaultsAndConstants) {
  sim::Model m = robot::load_anymal_d();
  std::vector<double> q = robot::anymal_d_default_joint_angles(m);
  EXPECT_EQ(q, (std::vector<double>{0, 0.4, -0.8, 0, 0.4, -0.8, 0, -0.4, 0.8, 0, -0.4, 0.8}));
  EXPECT_EQ(robot::anymal_d_default_angle("RH_KFE"), 0.8);
  EXPECT_THROW(robot::anymal_d_default_angle("LF_XYZ"), std::invalid_argument);
  EXPECT_THROW(robot::anymal_d_default_angle("inspection_payload_pan_to_tilt"), std::invalid_argument);
  EXPECT_EQ(robot::anymal_d_spawn_height, 0.6);
  EXPECT_EQ(robot::anymal_d_foot_radius, 0.031455);
  EXPECT_EQ(robot::anymal_d_kp, 80.0);
  EXPECT_EQ(robot::anymal_d_kd, 2.0);
  EXPECT_EQ(robot::anymal_d_frozen_joints(),
            (std::vector<std::string>{"inspection_payload_mount_to_pan", "inspection_payload_pan_to_tilt"}));
}

// the four foot spheres, leg by leg, and a clear error on a model without them
TEST(AnymalD, FootGeoms) {
  sim::Model m = robot::load_anymal_d();
  std::array<int, 4> feet = robot::anymal_d_foot_geoms(m);
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(m.geom_name[feet[leg]], std::string(robot::anymal_d_legs[leg]) + "_FOOT/1");
    EXPECT_EQ(m.geom_size[feet[leg]][0], robot::anymal_d_foot_radius);
  }
  sim::Model other = robot::load_urdf_string(
      "<robot name=\"x\"><link name=\"base\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" "
      "ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link></robot>",
      "x.urdf");
  EXPECT_THROW(robot::anymal_d_foot_geoms(other), std::invalid_argument);
}
