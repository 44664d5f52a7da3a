// Models built in code for the sim tests: random trees with a floating base, chains, and the MJCF of a
// Model (for the MuJoCo cross-checks; joints unlimited, no geoms, so no constraints).
#pragma once
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "sim/model.h"

namespace sim::test {

inline std::array<double, 4> random_quat(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<double, 4> q{n(rng), n(rng), n(rng), n(rng)};
  double s = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= s;
  return q;
}

inline Mat3d quat_matrix(const std::array<double, 4>& q) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

// w x y z of a rotation matrix (row-major), for the MJCF
inline std::array<double, 4> matrix_quat(const Mat3d& r) {
  double t = r[0] + r[4] + r[8];
  std::array<double, 4> q;
  if (t > 0) {
    double s = std::sqrt(t + 1.0) * 2;
    q = {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
  } else if (r[0] > r[4] && r[0] > r[8]) {
    double s = std::sqrt(1.0 + r[0] - r[4] - r[8]) * 2;
    q = {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
  } else if (r[4] > r[8]) {
    double s = std::sqrt(1.0 + r[4] - r[0] - r[8]) * 2;
    q = {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
  } else {
    double s = std::sqrt(1.0 + r[8] - r[0] - r[4]) * 2;
    q = {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
  }
  return q;
}

// an empty model with nbody bodies; fill the body and joint data afterwards
inline Model empty_model(int nbody) {
  Model m;
  m.name = "test";
  m.nbody = nbody;
  m.njnt = nbody - 1;
  m.nq = 7 + m.njnt;
  m.nv = 6 + m.njnt;
  m.body_name.resize(nbody);
  m.body_parent.assign(nbody, 0);
  m.body_parent[0] = -1;
  m.body_pos.assign(nbody, {0, 0, 0});
  m.body_rot.assign(nbody, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.body_mass.assign(nbody, 1.0);
  m.body_com.assign(nbody, {0, 0, 0});
  m.body_inertia.assign(nbody, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  char name[32];
  for (int i = 0; i < nbody; ++i) {
    std::snprintf(name, sizeof(name), "b%d", i);
    m.body_name[i] = name;
  }
  m.jnt_name.resize(m.njnt);
  m.jnt_type.assign(m.njnt, JointType::Revolute);
  m.jnt_axis.assign(m.njnt, {0, 0, 1});
  m.jnt_limited.assign(m.njnt, false);
  m.jnt_lower.assign(m.njnt, 0.0);
  m.jnt_upper.assign(m.njnt, 0.0);
  m.jnt_effort.assign(m.njnt, 0.0);
  m.jnt_velocity.assign(m.njnt, 0.0);
  m.jnt_damping.assign(m.njnt, 0.0);
  for (int j = 0; j < m.njnt; ++j) {
    std::snprintf(name, sizeof(name), "j%d", j);
    m.jnt_name[j] = name;
  }
  return m;
}

// a random tree: random parents, offsets, rotations, masses, PD inertias, revolute and prismatic axes
inline Model random_tree(unsigned seed, int nbody, double prismatic_fraction = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 3.0), frac(0.0, 1.0);
  Model m = empty_model(nbody);
  for (int i = 0; i < nbody; ++i) {
    // the parent is body i - 1 or one of its ancestors: the ids are then in depth-first order, as
    // MuJoCo numbers the bodies of the MJCF
    if (i > 0) {
      int p = i - 1;
      while (p > 0 && frac(rng) < 0.4) p = m.body_parent[p];
      m.body_parent[i] = p;
    }
    m.body_pos[i] = {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
    m.body_rot[i] = quat_matrix(random_quat(rng));
    m.body_mass[i] = pos(rng);
    m.body_com[i] = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
    // principal moments satisfying the triangle inequality, in a random principal frame
    double a = 0.01 * pos(rng), b = 0.01 * pos(rng);
    double lo = std::fabs(a - b), hi = a + b;
    double d[3] = {a, b, lo + (hi - lo) * (0.1 + 0.8 * frac(rng))};
    Mat3d r = quat_matrix(random_quat(rng));
    Mat3d in{};
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q)
        for (int k = 0; k < 3; ++k) in[3 * p + q] += r[3 * p + k] * d[k] * r[3 * q + k];
    m.body_inertia[i] = in;
  }
  for (int j = 0; j < m.njnt; ++j) {
    m.jnt_type[j] = frac(rng) < prismatic_fraction ? JointType::Prismatic : JointType::Revolute;
    Vec3d a{u(rng), u(rng), u(rng)};
    double s = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    m.jnt_axis[j] = {a[0] / s, a[1] / s, a[2] / s};
  }
  m.gravity = {0.3 * u(rng), 0.3 * u(rng), -9.81};
  return m;
}

// a tree of the shape of ANYmal D: a base and four legs of three revolute joints (13 bodies)
inline Model anymal_shaped(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Model m = empty_model(13);
  m.body_mass[0] = 25.0;
  m.body_inertia[0] = {0.4, 0.01, 0.0, 0.01, 1.0, 0.0, 0.0, 0.0, 1.1};
  for (int leg = 0; leg < 4; ++leg) {
    double sx = leg < 2 ? 1.0 : -1.0, sy = leg % 2 == 0 ? 1.0 : -1.0;
    int hip = 1 + 3 * leg, thigh = hip + 1, shank = hip + 2;
    m.body_parent[hip] = 0;
    m.body_parent[thigh] = hip;
    m.body_parent[shank] = thigh;
    m.body_pos[hip] = {0.3 * sx, 0.1 * sy, 0.0};
    m.body_pos[thigh] = {0.06 * sx, 0.07 * sy, 0.0};
    m.body_pos[shank] = {0.1 * sx, 0.1 * sy, -0.28};
    m.jnt_axis[hip - 1] = {1, 0, 0};
    m.jnt_axis[thigh - 1] = {0, 1, 0};
    m.jnt_axis[shank - 1] = {0, 1, 0};
    m.body_mass[hip] = 2.0;
    m.body_mass[thigh] = 2.5;
    m.body_mass[shank] = 0.6;
    for (int b : {hip, thigh, shank}) {
      m.body_com[b] = {0.03 * u(rng), 0.03 * u(rng), -0.1 + 0.03 * u(rng)};
      m.body_inertia[b] = {0.01, 0.0005, 0.0, 0.0005, 0.012, 0.0, 0.0, 0.0, 0.006};
    }
  }
  return m;
}

// MJCF of a Model (bodies, inertials, joints; no geoms, no limits, zero damping)
inline std::string to_mjcf(const Model& m) {
  std::ostringstream o;
  o.precision(17);
  auto vec = [&](const Vec3d& a) {
    std::ostringstream s;
    s.precision(17);
    s << a[0] << " " << a[1] << " " << a[2];
    return s.str();
  };
  o << "<mujoco model='test'><compiler angle='radian' autolimits='true'/><option gravity='" << vec(m.gravity)
    << "' timestep='0.001'><flag contact='disable'/></option><worldbody>";
  std::vector<std::vector<int>> children(m.nbody);
  for (int i = 1; i < m.nbody; ++i) children[m.body_parent[i]].push_back(i);
  std::function<void(int)> body = [&](int i) {
    auto q = matrix_quat(m.body_rot[i]);
    o << "<body name='" << m.body_name[i] << "' pos='" << vec(m.body_pos[i]) << "' quat='" << q[0] << " " << q[1]
      << " " << q[2] << " " << q[3] << "'>";
    // principal axes by Eigen (to full precision; MuJoCo's own eig3 of fullinertia is looser)
    Eigen::Matrix3d I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = m.body_inertia[i][3 * r + c];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    Eigen::Matrix3d V = eig.eigenvectors();
    if (V.determinant() < 0) V.col(2) *= -1.0;
    Mat3d vr;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) vr[3 * r + c] = V(r, c);
    auto iq = matrix_quat(vr);
    Vec3d d{eig.eigenvalues()[0], eig.eigenvalues()[1], eig.eigenvalues()[2]};
    o << "<inertial pos='" << vec(m.body_com[i]) << "' mass='" << m.body_mass[i] << "' quat='" << iq[0] << " "
      << iq[1] << " " << iq[2] << " " << iq[3] << "' diaginertia='" << vec(d) << "'/>";
    if (i == 0)
      o << "<freejoint name='root'/>";
    else
      o << "<joint name='" << m.jnt_name[i - 1] << "' type='"
        << (m.jnt_type[i - 1] == JointType::Prismatic ? "slide" : "hinge") << "' axis='" << vec(m.jnt_axis[i - 1])
        << "'/>";
    for (int c : children[i]) body(c);
    o << "</body>";
  };
  body(0);
  o << "</worldbody></mujoco>";
  return o.str();
}

// the Model compiled by MuJoCo (through a temporary MJCF file); nullptr and err on failure
inline mjModel* load_mujoco(const Model& m, char* err, int err_size) {
  static int counter = 0;
  std::string name = "herd_sim_test_";
  name += std::to_string(::getpid());
  name += "_";
  name += std::to_string(counter++);
  name += ".xml";
  auto path = std::filesystem::temp_directory_path() / name;
  {
    std::ofstream f(path);
    f << to_mjcf(m);
  }
  mjModel* mm = mj_loadXML(path.c_str(), nullptr, err, err_size);
  std::filesystem::remove(path);
  return mm;
}

// a random state: q with a random unit quaternion, v and tau of the given scales
struct RandomState {
  std::vector<double> q, v, tau;
};
inline RandomState random_state(const Model& m, unsigned seed, double vscale = 1.0, double tscale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomState s;
  s.q.resize(m.nq);
  s.v.resize(m.nv);
  s.tau.resize(m.nv);
  for (int i = 0; i < 3; ++i) s.q[i] = u(rng);
  auto quat = random_quat(rng);
  for (int i = 0; i < 4; ++i) s.q[3 + i] = quat[i];
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = 1.5 * u(rng);
  for (double& x : s.v) x = vscale * u(rng);
  for (double& x : s.tau) x = tscale * u(rng);
  return s;
}

}  // namespace sim::test
