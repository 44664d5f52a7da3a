#include "robot/mjcf.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "base/format.h"

namespace robot {
namespace {

std::string nums(const double* x, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += base::num_double(x[i]);
  }
  return s;
}

std::string vec(const sim::Vec3d& v) { return nums(v.data(), 3); }

// XML attribute value escaping
std::string esc(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("to_mjcf: " + where + ": " + what);
}

std::string body_where(const sim::Model& m, int i) {
  return "body " + std::to_string(i) + " ('" + m.body_name[i] + "')";
}

bool finite(const double* x, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

// a proper rotation: R R^T = I and det R = +1, both to 1e-9
void check_rotation(const sim::Mat3d& r, const std::string& where) {
  if (!finite(r.data(), 9)) fail(where, "rotation has a non-finite entry");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double d = 0.0;
      for (int k = 0; k < 3; ++k) d += r[3 * i + k] * r[3 * j + k];
      if (std::abs(d - (i == j ? 1.0 : 0.0)) > 1e-9) fail(where, "rotation is not orthonormal");
    }
  double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
               r[2] * (r[3] * r[7] - r[4] * r[6]);
  if (det < 0.0) fail(where, "rotation is a reflection (det < 0)");
}

// rotation matrix -> unit quaternion w x y z, largest-pivot branch (Shepperd 1978)
std::array<double, 4> quat_of(const sim::Mat3d& r) {
  double tr = r[0] + r[4] + r[8];
  std::array<double, 4> q;
  if (tr >= r[0] && tr >= r[4] && tr >= r[8]) {
    double s = 2.0 * std::sqrt(1.0 + tr);
    q = {0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s};
  } else if (r[0] >= r[4] && r[0] >= r[8]) {
    double s = 2.0 * std::sqrt(1.0 + r[0] - r[4] - r[8]);
    q = {(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s};
  } else if (r[4] >= r[8]) {
    double s = 2.0 * std::sqrt(1.0 + r[4] - r[0] - r[8]);
    q = {(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s};
  } else {
    double s = 2.0 * std::sqrt(1.0 + r[8] - r[0] - r[4]);
    q = {(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s};
  }
  if (q[0] < 0.0)
    for (double& c : q) c = -c;
  return q;
}

std::string quat_attr(const sim::Mat3d& r) {
  auto q = quat_of(r);
  return nums(q.data(), 4);
}

// I = R diag(d) R^T with R a proper rotation (columns = principal axes), by Eigen's QR iteration
sim::Vec3d principal_inertia(const sim::Mat3d& inertia, sim::Mat3d& rot) {
  Eigen::Matrix3d I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = 0.5 * (inertia[3 * r + c] + inertia[3 * c + r]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0.0) R.col(2) = -R.col(2);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rot[3 * r + c] = R(r, c);
  return {eig.eigenvalues()(0), eig.eigenvalues()(1), eig.eigenvalues()(2)};
}

// every per-element array has the size the counts promise
void check_sizes(const sim::Model& m) {
  auto need = [](size_t got, int want, const char* field) {
    if (got != static_cast<size_t>(want))
      fail(std::string("model field ") + field,
           "has " + std::to_string(got) + " entries, expected " + std::to_string(want));
  };
  if (m.nbody < 1) fail("model", "nbody = " + std::to_string(m.nbody) + " (needs a base)");
  if (m.njnt != m.nbody - 1) fail("model", "njnt must be nbody - 1");
  if (m.nq != 7 + m.njnt || m.nv != 6 + m.njnt) fail("model", "nq/nv do not match njnt");
  if (m.ngeom < 0) fail("model", "ngeom < 0");
  need(m.body_name.size(), m.nbody, "body_name");
  need(m.body_parent.size(), m.nbody, "body_parent");
  need(m.body_pos.size(), m.nbody, "body_pos");
  need(m.body_rot.size(), m.nbody, "body_rot");
  need(m.body_mass.size(), m.nbody, "body_mass");
  need(m.body_com.size(), m.nbody, "body_com");
  need(m.body_inertia.size(), m.nbody, "body_inertia");
  need(m.jnt_name.size(), m.njnt, "jnt_name");
  need(m.jnt_type.size(), m.njnt, "jnt_type");
  need(m.jnt_axis.size(), m.njnt, "jnt_axis");
  need(m.jnt_limited.size(), m.njnt, "jnt_limited");
  need(m.jnt_lower.size(), m.njnt, "jnt_lower");
  need(m.jnt_upper.size(), m.njnt, "jnt_upper");
  need(m.geom_name.size(), m.ngeom, "geom_name");
  need(m.geom_type.size(), m.ngeom, "geom_type");
  need(m.geom_body.size(), m.ngeom, "geom_body");
  need(m.geom_pos.size(), m.ngeom, "geom_pos");
  need(m.geom_rot.size(), m.ngeom, "geom_rot");
  need(m.geom_size.size(), m.ngeom, "geom_size");
}

void check_body(const sim::Model& m, int i) {
  std::string w = body_where(m, i);
  if (i == 0 && m.body_parent[0] != -1) fail(w, "the base must have parent -1");
  if (i > 0 && (m.body_parent[i] < 0 || m.body_parent[i] >= i))
    fail(w, "parent " + std::to_string(m.body_parent[i]) + " must be in [0, " + std::to_string(i) + ")");
  if (m.body_name[i].empty()) fail(w, "empty name");
  if (!finite(m.body_pos[i].data(), 3)) fail(w, "pos is not finite");
  check_rotation(m.body_rot[i], w);
  double mass = m.body_mass[i];
  if (!std::isfinite(mass) || mass <= 0.0) fail(w, "mass " + base::num_double(mass) + " must be positive");
  if (!finite(m.body_com[i].data(), 3)) fail(w, "com is not finite");
  const sim::Mat3d& I = m.body_inertia[i];
  if (!finite(I.data(), 9)) fail(w, "inertia is not finite");
  double scale = std::max({std::abs(I[0]), std::abs(I[4]), std::abs(I[8])});
  if (std::abs(I[1] - I[3]) > 1e-12 * scale || std::abs(I[2] - I[6]) > 1e-12 * scale ||
      std::abs(I[5] - I[7]) > 1e-12 * scale)
    fail(w, "inertia is not symmetric");
  // positive definite: leading principal minors (Sylvester)
  double m1 = I[0], m2 = I[0] * I[4] - I[1] * I[3];
  double m3 = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) +
              I[2] * (I[3] * I[7] - I[4] * I[6]);
  if (!(m1 > 0.0 && m2 > 0.0 && m3 > 0.0)) fail(w, "inertia is not positive definite");
}

void check_joint(const sim::Model& m, int j) {
  std::string w = "joint " + std::to_string(j) + " ('" + m.jnt_name[j] + "')";
  if (m.jnt_name[j].empty()) fail(w, "empty name");
  if (m.jnt_type[j] == sim::JointType::Free) fail(w, "only the base has a free joint");
  const sim::Vec3d& a = m.jnt_axis[j];
  if (!finite(a.data(), 3) || std::abs(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) - 1.0) > 1e-9)
    fail(w, "axis " + vec(a) + " is not a unit vector");
  if (m.jnt_limited[j] &&
      !(std::isfinite(m.jnt_lower[j]) && std::isfinite(m.jnt_upper[j]) && m.jnt_lower[j] < m.jnt_upper[j]))
    fail(w, "range [" + base::num_double(m.jnt_lower[j]) + ", " + base::num_double(m.jnt_upper[j]) +
            "] is not a finite interval");
}

void check_geom(const sim::Model& m, int g) {
  std::string w = "geom " + std::to_string(g) + " ('" + m.geom_name[g] + "')";
  if (m.geom_body[g] < 0 || m.geom_body[g] >= m.nbody)
    fail(w, "body " + std::to_string(m.geom_body[g]) + " out of range");
  if (!finite(m.geom_pos[g].data(), 3)) fail(w, "pos is not finite");
  check_rotation(m.geom_rot[g], w);
  const sim::Vec3d& s = m.geom_size[g];
  int n = m.geom_type[g] == sim::GeomType::Sphere ? 1 : m.geom_type[g] == sim::GeomType::Box ? 3 : 2;
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(s[k]) || s[k] <= 0.0) fail(w, "size " + vec(s) + " must be positive");
}

// MuJoCo numbers bodies (and so qpos/qvel) in depth-first order of the XML nesting; Herd's ids must
// be that order already, else MuJoCo's q and v would be a permutation of Herd's
void check_preorder(const sim::Model& m, const std::vector<std::vector<int>>& children) {
  std::vector<int> order, stack{0};
  while (!stack.empty()) {
    int b = stack.back();
    stack.pop_back();
    order.push_back(b);
    for (auto c = children[b].rbegin(); c != children[b].rend(); ++c) stack.push_back(*c);
  }
  for (int i = 0; i < m.nbody; ++i)
    if (order[i] != i)
      fail(body_where(m, order[i]),
           "body ids are not in depth-first order (MuJoCo would renumber bodies and permute q, v): "
           "position " + std::to_string(i) + " in the nesting");
}

void check_options(const MjcfOptions& o) {
  if (!std::isfinite(o.timestep) || o.timestep <= 0.0)
    fail("option timestep", base::num_double(o.timestep) + " must be a positive number");
  if (o.integrator != MjcfIntegrator::Euler && o.integrator != MjcfIntegrator::RK4)
    fail("option integrator", "unknown value " + std::to_string(static_cast<int>(o.integrator)));
  if (!o.heightfield_enabled) return;
  const MjcfHeightfield& h = o.heightfield;
  if (h.nrow < 2 || h.ncol < 2)
    fail("option heightfield", "needs at least 2 x 2 samples, got " + std::to_string(h.nrow) + " x " +
                                   std::to_string(h.ncol));
  if (!std::isfinite(h.spacing) || h.spacing <= 0.0)
    fail("option heightfield.spacing", base::num_double(h.spacing) + " must be positive");
  if (!std::isfinite(h.center_x) || !std::isfinite(h.center_y))
    fail("option heightfield.center", "is not finite");
  if (h.height.size() != static_cast<size_t>(h.nrow) * h.ncol)
    fail("option heightfield.height", "has " + std::to_string(h.height.size()) + " values, expected " +
                                          std::to_string(h.nrow * h.ncol));
  for (size_t k = 0; k < h.height.size(); ++k)
    if (!std::isfinite(h.height[k])) fail("option heightfield.height[" + std::to_string(k) + "]", "is not finite");
}

std::string geom_type_name(sim::GeomType t) {
  switch (t) {
    case sim::GeomType::Sphere: return "sphere";
    case sim::GeomType::Box: return "box";
    case sim::GeomType::Cylinder: return "cylinder";
  }
  return "";
}

// writes body i with its inertial, joint, geoms and children, indented by depth
void write_body(const sim::Model& m, const MjcfOptions& o, const std::vector<std::vector<int>>& children,
                const std::vector<std::vector<int>>& geoms, int i, int depth, std::string& out) {
  std::string ind(2 * depth, ' ');
  out += ind + "<body name=\"" + esc(m.body_name[i]) + "\" pos=\"" + vec(m.body_pos[i]) + "\" quat=\"" +
         quat_attr(m.body_rot[i]) + "\">\n";
  // principal inertia and axes computed here: MuJoCo's own fullinertia diagonalization (mju_eig3)
  // rebuilds the tensor only to ~1e-9 relative, a precise one to ~1e-16
  sim::Mat3d axes;
  sim::Vec3d principal = principal_inertia(m.body_inertia[i], axes);
  out += ind + "  <inertial pos=\"" + vec(m.body_com[i]) + "\" quat=\"" + quat_attr(axes) + "\" mass=\"" +
         base::num_double(m.body_mass[i]) + "\" diaginertia=\"" + vec(principal) + "\"/>\n";
  if (i == 0) {
    out += ind + "  <freejoint name=\"" + esc(m.body_name[0]) + "_free\"/>\n";
  } else {
    int j = i - 1;
    const char* type = m.jnt_type[j] == sim::JointType::Prismatic ? "slide" : "hinge";
    out += ind + "  <joint name=\"" + esc(m.jnt_name[j]) + "\" type=\"" + type + "\" axis=\"" +
           vec(m.jnt_axis[j]) + "\"";
    if (m.jnt_limited[j])
      out += " limited=\"true\" range=\"" + base::num_double(m.jnt_lower[j]) + " " +
             base::num_double(m.jnt_upper[j]) + "\"";
    else
      out += " limited=\"false\"";
    out += "/>\n";
  }
  // robot-robot contacts need conaffinity; the ground accepts contype 1 either way
  const char* affinity = o.self_collision ? "1" : "0";
  for (int g : geoms[i]) {
    const sim::Vec3d& s = m.geom_size[g];
    int n = m.geom_type[g] == sim::GeomType::Sphere ? 1 : m.geom_type[g] == sim::GeomType::Box ? 3 : 2;
    out += ind + "  <geom name=\"" + esc(m.geom_name[g]) + "\" type=\"" + geom_type_name(m.geom_type[g]) +
           "\" size=\"" + nums(s.data(), n) + "\" pos=\"" + vec(m.geom_pos[g]) + "\" quat=\"" +
           quat_attr(m.geom_rot[g]) + "\" contype=\"1\" conaffinity=\"" + affinity + "\"/>\n";
  }
  for (int c : children[i]) write_body(m, o, children, geoms, c, depth + 1, out);
  out += ind + "</body>\n";
}

// the hfield asset: MuJoCo 2.2.2 reads no inline elevation, so the samples go in at run time
// (mjcf_hfield_data); MuJoCo scales them by size[2] and lifts them by the geom's z
void write_hfield_asset(const MjcfHeightfield& h, double zrange, std::string& out) {
  double size[4] = {0.5 * (h.ncol - 1) * h.spacing, 0.5 * (h.nrow - 1) * h.spacing,
                    zrange > 0.0 ? zrange : 1.0, 1.0};
  out += "  <asset>\n    <hfield name=\"terrain\" nrow=\"" + std::to_string(h.nrow) + "\" ncol=\"" +
         std::to_string(h.ncol) + "\" size=\"" + nums(size, 4) + "\"/>\n  </asset>\n";
}

}  // namespace

MjcfIntegrator parse_mjcf_integrator(const std::string& name) {
  if (name == "Euler") return MjcfIntegrator::Euler;
  if (name == "RK4") return MjcfIntegrator::RK4;
  throw std::invalid_argument("integrator '" + name + "' is not one of Euler, RK4");
}

std::vector<float> mjcf_hfield_data(const MjcfHeightfield& h) {
  MjcfOptions o;
  o.heightfield_enabled = true;
  o.heightfield = h;
  check_options(o);
  double zmin = *std::min_element(h.height.begin(), h.height.end());
  double zrange = *std::max_element(h.height.begin(), h.height.end()) - zmin;
  std::vector<float> data(h.height.size(), 0.0f);
  if (zrange > 0.0)
    for (size_t k = 0; k < data.size(); ++k) data[k] = static_cast<float>((h.height[k] - zmin) / zrange);
  return data;
}

const char* mjcf_integrator_name(MjcfIntegrator integrator) {
  return integrator == MjcfIntegrator::RK4 ? "RK4" : "Euler";
}

std::string to_mjcf(const sim::Model& m, const MjcfOptions& o) {
  check_options(o);
  check_sizes(m);
  if (!finite(m.gravity.data(), 3)) fail("model gravity", vec(m.gravity) + " is not finite");
  for (int i = 0; i < m.nbody; ++i) check_body(m, i);
  for (int j = 0; j < m.njnt; ++j) check_joint(m, j);
  for (int g = 0; g < m.ngeom; ++g) check_geom(m, g);

  std::vector<std::vector<int>> children(m.nbody), geoms(m.nbody);
  for (int i = 1; i < m.nbody; ++i) children[m.body_parent[i]].push_back(i);
  for (int g = 0; g < m.ngeom; ++g) geoms[m.geom_body[g]].push_back(g);
  check_preorder(m, children);

  std::string out;
  out += "<!-- written by Herd's robot::to_mjcf from " +
         esc(m.source.empty() ? std::string("a model built in code") : m.source) + " -->\n";
  out += "<mujoco model=\"" + esc(m.name.empty() ? std::string("herd") : m.name) + "\">\n";
  // keep the given inertias exactly: none from geoms, no lower bounds, no balancing, no rescaling
  out += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" "
         "balanceinertia=\"false\" boundmass=\"0\" boundinertia=\"0\" settotalmass=\"-1\" "
         "fusestatic=\"false\"/>\n";
  out += "  <option timestep=\"" + base::num_double(o.timestep) + "\" gravity=\"" + vec(m.gravity) +
         "\" integrator=\"" + mjcf_integrator_name(o.integrator) + "\">\n";
  out += std::string("    <flag contact=\"") + (o.contacts ? "enable" : "disable") + "\" limit=\"" +
         (o.joint_limits ? "enable" : "disable") + "\"/>\n  </option>\n";
  // joints carry no armature, damping, stiffness or friction loss (the defaults, stated anyway)
  out += "  <default>\n    <joint armature=\"0\" damping=\"0\" stiffness=\"0\" frictionloss=\"0\"/>\n"
         "  </default>\n";
  double zmin = 0.0, zrange = 0.0;
  if (o.heightfield_enabled) {
    const auto& hh = o.heightfield.height;
    zmin = *std::min_element(hh.begin(), hh.end());
    zrange = *std::max_element(hh.begin(), hh.end()) - zmin;
    write_hfield_asset(o.heightfield, zrange, out);
  }
  // a checker of 1 m squares (texrepeat 0.5 per metre of MuJoCo's 2 x 2 checker) on the ground
  const std::string material = o.visual ? " material=\"herd_ground\"" : "";
  if (o.visual)
    out += "  <asset>\n"
           "    <texture name=\"herd_sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.7 0.85\" "
           "rgb2=\"0.1 0.12 0.15\" width=\"256\" height=\"1536\"/>\n"
           "    <texture name=\"herd_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.42 0.45 0.48\" "
           "rgb2=\"0.3 0.33 0.36\" width=\"256\" height=\"256\" mark=\"edge\" markrgb=\"0.2 0.22 0.24\"/>\n"
           "    <material name=\"herd_ground\" texture=\"herd_grid\" texrepeat=\"0.5 0.5\" texuniform=\"true\" "
           "reflectance=\"0.05\"/>\n"
           "  </asset>\n";
  out += "  <worldbody>\n";
  if (o.visual)
    out += "    <light name=\"herd_sun\" directional=\"true\" castshadow=\"true\" pos=\"0 0 10\" "
           "dir=\"-0.3 0.2 -1\" diffuse=\"0.7 0.7 0.7\" specular=\"0.1 0.1 0.1\"/>\n";
  if (o.floor)
    out += "    <geom name=\"floor\" type=\"plane\" size=\"0 0 1\" contype=\"1\" conaffinity=\"1\"" + material + "/>\n";
  if (o.heightfield_enabled) {
    double pos[3] = {o.heightfield.center_x, o.heightfield.center_y, zmin};
    out += "    <geom name=\"terrain\" type=\"hfield\" hfield=\"terrain\" pos=\"" + nums(pos, 3) +
           "\" contype=\"1\" conaffinity=\"1\"" + material + "/>\n";
  }
  write_body(m, o, children, geoms, 0, 2, out);
  out += "  </worldbody>\n</mujoco>\n";
  return out;
}

}  // namespace robot
