// The locomotion task's mirror about the base's x-z plane (left <-> right) for PPO's symmetry terms.
#include <cmath>
#include <stdexcept>
#include <string>

#include "rl/locomotion.h"
#include "robot/anymal_d.h"
#include "sim/kinematics.h"
#include "terrain/height_scan.h"

namespace rl {

namespace {

// the name of the other side's joint: LF_x <-> RF_x, LH_x <-> RH_x
std::string other_side(const std::string& name) {
  if (name.size() < 2 || (name[0] != 'L' && name[0] != 'R'))
    throw std::invalid_argument("locomotion symmetry: joint \"" + name + "\" has no L/R prefix to mirror");
  std::string o = name;
  o[0] = name[0] == 'L' ? 'R' : 'L';
  return o;
}

}  // namespace

std::vector<std::pair<int, float>> joint_mirror(const sim::Model& m) {
  // each body's pose at q = 0 with the base at the identity: base <- body (joint i moves body i + 1)
  std::vector<double> q(size_t(m.nq), 0.0);
  q[3] = 1.0;
  const std::vector<sim::Pose<double>> X = sim::body_poses(m, q);
  auto axis = [&](int j) {
    return X[size_t(j + 1)].R * sim::Vec3<double>{m.jnt_axis[j][0], m.jnt_axis[j][1], m.jnt_axis[j][2]};
  };
  std::vector<std::pair<int, float>> out(m.njnt);
  for (int j = 0; j < m.njnt; ++j) {
    const std::string other = other_side(m.jnt_name[j]);
    int k = 0;
    while (k < m.njnt && m.jnt_name[k] != other) ++k;
    if (k == m.njnt)
      throw std::invalid_argument("locomotion symmetry: joint \"" + m.jnt_name[j] + "\" has no mirror joint \"" + other + "\"");
    // a rotation by q about axis a mirrors (y -> -y) to a rotation by -q about (a_x, -a_y, a_z), an
    // axial vector: the mirror joint's q' = -q when its axis is M a, q' = q when it is -M a
    const sim::Vec3<double> a = axis(j), b = axis(k);
    const double cosine = sim::dot(sim::Vec3<double>{a.x, -a.y, a.z}, b);  // (M a) . b
    if (std::abs(std::abs(cosine) - 1.0) > 1e-6)
      throw std::invalid_argument("locomotion symmetry: the axis of joint \"" + other + "\" is not the mirror of \"" +
                                  m.jnt_name[j] + "\"'s (cosine " + std::to_string(cosine) + ")");
    out[j] = {k, cosine > 0 ? -1.0f : 1.0f};
  }
  return out;
}

Symmetry locomotion_symmetry(const LocomotionConfig& c, const sim::Model& m) {
  if (m.njnt != kNumActions)
    throw std::invalid_argument("locomotion symmetry: the model has " + std::to_string(m.njnt) + " joints, not " +
                                std::to_string(kNumActions));
  const std::vector<std::pair<int, float>> jm = joint_mirror(m);
  // the observation's joint positions are relative to the default pose: it must mirror to itself
  const std::vector<double> q0 = robot::anymal_d_default_joint_angles(m);
  for (int j = 0; j < kNumActions; ++j)
    if (std::abs(q0[jm[j].first] - jm[j].second * q0[j]) > 1e-12)
      throw std::invalid_argument("locomotion symmetry: the default angle of \"" + m.jnt_name[jm[j].first] + "\" (" +
                                  std::to_string(q0[jm[j].first]) + ") is not the mirror of \"" + m.jnt_name[j] +
                                  "\"'s (" + std::to_string(q0[j]) + ")");
  const int n = num_observations(c);
  SignedPermutation o;
  o.perm.resize(n);
  o.sign.assign(n, 1.0f);
  auto put = [&](int i, int p, float s) { o.perm[i] = p, o.sign[i] = s; };
  // vectors (v, g) keep x, z and flip y; axial vectors (w) flip x and z; the command (v_x, v_y, w_z)
  const float vec[3] = {1, -1, 1}, axial[3] = {-1, 1, -1}, cmd[3] = {1, -1, -1};
  for (int i = 0; i < 3; ++i) {
    put(i, i, vec[i]);
    put(3 + i, 3 + i, axial[i]);
    put(6 + i, 6 + i, vec[i]);
    put(9 + i, 9 + i, cmd[i]);
  }
  // joint position (relative to a mirror-symmetric default), velocity and the last action
  SignedPermutation a;
  a.perm.resize(kNumActions);
  a.sign.resize(kNumActions);
  for (int j = 0; j < kNumActions; ++j) {
    a.perm[j] = jm[j].first, a.sign[j] = jm[j].second;
    for (int block : {12, 24, 36}) put(block + j, block + jm[j].first, jm[j].second);
  }
  if (c.height_scan) {
    // the scan point at (x, -y)
    const terrain::HeightScan scan;
    for (int p = 0; p < scan.num_points(); ++p) {
      int q = 0;
      while (q < scan.num_points() &&
             !(std::abs(scan.point_x(q) - scan.point_x(p)) < 1e-9 && std::abs(scan.point_y(q) + scan.point_y(p)) < 1e-9))
        ++q;
      if (q == scan.num_points())
        throw std::invalid_argument("locomotion symmetry: height-scan point " + std::to_string(p) + " has no mirror point");
      put(kNumProprio + p, kNumProprio + q, 1.0f);
    }
  }
  o.validate(n, "locomotion observation mirror");
  a.validate(kNumActions, "locomotion action mirror");
  return Symmetry{o, {}, a};
}

}  // namespace rl
