// sim::Model -> URDF text: one link per moving body, numbers with 17 significant digits.
#include <cmath>
#include <sstream>

#include "base/format.h"
#include "robot/urdf.h"

namespace robot {
namespace {

// names go into attribute values
std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string vec(const sim::Vec3d& v) {
  return base::num_double(v[0]) + " " + base::num_double(v[1]) + " " + base::num_double(v[2]);
}

// roll-pitch-yaw of R = Rz(yaw) Ry(pitch) Rx(roll) (URDF's convention); roll is read from
// Ry(pitch)^T Rz(yaw)^T R, so it stays accurate near pitch = +-pi/2 where yaw and roll couple
sim::Vec3d rpy(const sim::Mat3d& r) {
  auto R = [&](int i, int j) { return r[3 * i + j]; };
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  const double cy = std::cos(yaw), sy = std::sin(yaw), cp = std::cos(pitch), sp = std::sin(pitch);
  // rows 1 and 2 of Ry^T Rz^T R, column 1 and 2: Rx(roll) = [1 0 0; 0 c -s; 0 s c]
  double a[3][3];
  for (int j = 0; j < 3; ++j) {
    const double u = cy * R(0, j) + sy * R(1, j);  // (Rz^T R)(0, j)
    const double w = -sy * R(0, j) + cy * R(1, j);  // (Rz^T R)(1, j)
    const double z = R(2, j);                       // (Rz^T R)(2, j)
    a[0][j] = cp * u - sp * z;
    a[1][j] = w;
    a[2][j] = sp * u + cp * z;
  }
  const double roll = std::atan2(a[2][1] - a[1][2], a[1][1] + a[2][2]);
  return {roll, pitch, yaw};
}

std::string origin(const sim::Vec3d& p, const sim::Mat3d& r) {
  return "<origin xyz=\"" + vec(p) + "\" rpy=\"" + vec(rpy(r)) + "\"/>";
}

const char* joint_type(const sim::Model& m, int j) {
  if (m.jnt_type[j] == sim::JointType::Prismatic) return "prismatic";
  return m.jnt_limited[j] ? "revolute" : "continuous";
}

}  // namespace

std::string write_urdf(const sim::Model& m, const std::string& header) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  if (!header.empty()) {
    if (header.find("--") != std::string::npos)
      throw UrdfError("write_urdf: the header comment must not contain \"--\"");
    o << "<!--\n" << header << (header.back() == '\n' ? "" : "\n") << "-->\n";
  }
  o << "<robot name=\"" << esc(m.name) << "\">\n";
  for (int b = 0; b < m.nbody; ++b) {
    // the joint that moves body b, then its link
    if (b > 0) {
      const int j = b - 1;
      o << "  <joint name=\"" << esc(m.jnt_name[j]) << "\" type=\"" << joint_type(m, j) << "\">\n"
        << "    <parent link=\"" << esc(m.body_name[m.body_parent[b]]) << "\"/>\n"
        << "    <child link=\"" << esc(m.body_name[b]) << "\"/>\n"
        << "    " << origin(m.body_pos[b], m.body_rot[b]) << "\n"
        << "    <axis xyz=\"" << vec(m.jnt_axis[j]) << "\"/>\n"
        << "    <limit";
      if (m.jnt_limited[j])
        o << " lower=\"" << base::num_double(m.jnt_lower[j]) << "\" upper=\"" << base::num_double(m.jnt_upper[j])
          << "\"";
      o << " effort=\"" << base::num_double(m.jnt_effort[j]) << "\" velocity=\"" << base::num_double(m.jnt_velocity[j])
        << "\"/>\n"
        << "    <dynamics damping=\"" << base::num_double(m.jnt_damping[j]) << "\"/>\n"
        << "  </joint>\n";
    }
    const auto& I = m.body_inertia[b];
    o << "  <link name=\"" << esc(m.body_name[b]) << "\">\n"
      << "    <inertial>\n"
      << "      <origin xyz=\"" << vec(m.body_com[b]) << "\" rpy=\"0 0 0\"/>\n"
      << "      <mass value=\"" << base::num_double(m.body_mass[b]) << "\"/>\n"
      << "      <inertia ixx=\"" << base::num_double(I[0]) << "\" ixy=\"" << base::num_double(I[1]) << "\" ixz=\""
      << base::num_double(I[2]) << "\" iyy=\"" << base::num_double(I[4]) << "\" iyz=\"" << base::num_double(I[5])
      << "\" izz=\"" << base::num_double(I[8]) << "\"/>\n"
      << "    </inertial>\n";
    for (int g = 0; g < m.ngeom; ++g) {
      if (m.geom_body[g] != b) continue;
      const auto& s = m.geom_size[g];
      o << "    <collision name=\"" << esc(m.geom_name[g]) << "\">\n"
        << "      " << origin(m.geom_pos[g], m.geom_rot[g]) << "\n"
        << "      <geometry>\n";
      switch (m.geom_type[g]) {
        case sim::GeomType::Sphere: o << "        <sphere radius=\"" << base::num_double(s[0]) << "\"/>\n"; break;
        case sim::GeomType::Box:
          o << "        <box size=\"" << base::num_double(2 * s[0]) << " " << base::num_double(2 * s[1]) << " "
            << base::num_double(2 * s[2]) << "\"/>\n";
          break;
        case sim::GeomType::Cylinder:
          o << "        <cylinder radius=\"" << base::num_double(s[0]) << "\" length=\"" << base::num_double(2 * s[1])
            << "\"/>\n";
          break;
      }
      o << "      </geometry>\n"
        << "    </collision>\n";
    }
    o << "  </link>\n";
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace robot
