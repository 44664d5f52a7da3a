#include "robot/urdf.h"

#include <console_bridge/console.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <urdf_parser/urdf_parser.h>

#include "base/format.h"
#include "robot/xml_scan.h"

namespace robot {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// what the scan knows about the file: joints in file order, links with their element lines
struct Scan {
  struct Joint {
    std::string name, type, parent, child;
    int line = 0;
  };
  struct Link {
    int line = 0, inertial_line = 0;
    std::vector<int> collision_lines;
  };
  std::vector<Joint> joints;
  std::map<std::string, Link> links;
};

// console_bridge -> a string: urdfdom reports its parse errors through it, never to stderr here
class Capture : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// console_bridge's handler is process-global: one urdfdom parse at a time
std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string& messages) {
  std::lock_guard<std::mutex> lock(parse_mutex());
  Capture capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr m;
  try {
    m = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    messages = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!capture.text().empty()) messages += (messages.empty() ? "" : "; ") + capture.text();
  return m;
}

// "joint 'x'" / "link 'y'": the top-level element an element belongs to
std::string owner(const std::vector<XmlElement>& els, int i) {
  while (i >= 0 && els[i].depth > 1) i = els[i].parent;
  if (i < 0 || els[i].depth != 1) return "<robot>";
  const std::string* n = els[i].attr("name");
  return els[i].tag + " '" + (n ? *n : std::string()) + "'";
}

// a word that is not a number, NaN or Inf in any numeric attribute, found before urdfdom (which
// reads "abc" as 0) so the message can name the element
void check_numbers(const std::vector<XmlElement>& els, const std::string& src) {
  static const std::set<std::string> numeric_tags = {"origin", "mass", "inertia", "box", "cylinder",
                                                     "sphere", "axis", "limit", "dynamics", "mesh",
                                                     "safety_controller", "calibration", "mimic"};
  for (size_t i = 0; i < els.size(); ++i) {
    const XmlElement& e = els[i];
    if (!numeric_tags.count(e.tag)) continue;
    for (const auto& [aname, value] : e.attrs) {
      if (aname == "name" || aname == "filename" || aname == "joint") continue;
      std::istringstream tokens(value);
      std::string tok;
      while (tokens >> tok) {
        char* end = nullptr;
        double v = std::strtod(tok.c_str(), &end);
        if (end == tok.c_str() || *end != '\0')
          throw UrdfError(src + ":" + std::to_string(e.line) + ": <" + e.tag + "> of " +
                          owner(els, static_cast<int>(i)) + ": " + aname + "=\"" + value + "\": '" + tok +
                          "' is not a number");
        if (!std::isfinite(v))
          throw UrdfError(src + ":" + std::to_string(e.line) + ": <" + e.tag + "> of " +
                          owner(els, static_cast<int>(i)) + ": " + aname + "=\"" + value +
                          "\" is not a finite number");
      }
    }
  }
}

Scan scan_structure(const std::vector<XmlElement>& els) {
  Scan s;
  for (size_t i = 0; i < els.size(); ++i) {
    const XmlElement& e = els[i];
    if (e.depth == 1 && e.tag == "joint") {
      Scan::Joint j;
      j.line = e.line;
      if (auto n = e.attr("name")) j.name = *n;
      if (auto t = e.attr("type")) j.type = *t;
      s.joints.push_back(j);
    } else if (e.depth == 1 && e.tag == "link") {
      if (auto n = e.attr("name")) s.links[*n].line = e.line;
    } else if (e.depth == 2 && els[e.parent].tag == "joint" && (e.tag == "parent" || e.tag == "child")) {
      const std::string* l = e.attr("link");
      if (l && !s.joints.empty()) (e.tag == "parent" ? s.joints.back().parent : s.joints.back().child) = *l;
    } else if (e.depth == 2 && els[e.parent].tag == "link") {
      const std::string* n = els[e.parent].attr("name");
      if (!n) continue;
      if (e.tag == "inertial") s.links[*n].inertial_line = e.line;
      if (e.tag == "collision") s.links[*n].collision_lines.push_back(e.line);
    }
  }
  return s;
}

// a tree: every link at most one parent joint, no cycle (urdfdom lets a second parent overwrite the first)
void check_tree(const Scan& s, const std::string& src) {
  std::map<std::string, const Scan::Joint*> parent_joint;
  for (const auto& j : s.joints) {
    std::string at = src + ":" + std::to_string(j.line) + ": joint '" + j.name + "'";
    if (j.parent.empty() || j.child.empty()) continue;  // urdfdom reports it
    if (j.parent == j.child)
      throw UrdfError(at + ": kinematic loop: link '" + j.child + "' is its own parent");
    auto it = parent_joint.find(j.child);
    if (it != parent_joint.end())
      throw UrdfError(at + ": link '" + j.child + "' has two parents (joint '" + it->second->name +
                      "' at line " + std::to_string(it->second->line) + " and this one): a kinematic loop");
    parent_joint[j.child] = &j;
  }
  // walk up from every link; more steps than joints means a cycle
  for (const auto& [link, j0] : parent_joint) {
    std::string l = link;
    std::string path = l;
    for (size_t steps = 0; parent_joint.count(l); ++steps) {
      l = parent_joint.at(l)->parent;
      path += " <- " + l;
      if (steps > s.joints.size())
        throw UrdfError(src + ":" + std::to_string(j0->line) + ": joint '" + j0->name +
                        "': kinematic loop through links " + path.substr(0, 300));
    }
  }
}

Isometry3d to_iso(const urdf::Pose& p) {
  Isometry3d x = Isometry3d::Identity();
  x.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  x.translation() = Vector3d(p.position.x, p.position.y, p.position.z);
  return x;
}

void check_finite_pose(const urdf::Pose& p, const std::string& at) {
  double v[7] = {p.position.x, p.position.y, p.position.z, p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w};
  for (double d : v)
    if (!std::isfinite(d)) throw UrdfError(at + ": <origin> is not finite");
}

sim::Vec3d vec3(const Vector3d& v) { return {v.x(), v.y(), v.z()}; }
sim::Mat3d mat3(const Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}

// the inertia tensor of an <inertial> about its origin, in its frame
Matrix3d inertia_matrix(const urdf::Inertial& in) {
  Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return I;
}

// the file scanned and checked, then parsed by urdfdom
struct Parsed {
  Scan scan;
  urdf::ModelInterfaceSharedPtr urdf;
};

// XML without an encoding declaration is UTF-8; tinyxml reads bytes that are not as single
// characters, which an encoding declaration (write_urdf's) would then read otherwise
void check_utf8(const std::string& xml, const std::string& src) {
  int line = 1;
  for (size_t i = 0; i < xml.size();) {
    const auto b = static_cast<unsigned char>(xml[i]);
    if (b == '\n') ++line;
    // the sequence's length and the range of its second byte (RFC 3629: no overlongs, no surrogates)
    size_t n = 1;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b >= 0xC2 && b <= 0xDF) n = 2;
    else if (b >= 0xE0 && b <= 0xEF) n = 3, lo = b == 0xE0 ? 0xA0 : 0x80, hi = b == 0xED ? 0x9F : 0xBF;
    else if (b >= 0xF0 && b <= 0xF4) n = 4, lo = b == 0xF0 ? 0x90 : 0x80, hi = b == 0xF4 ? 0x8F : 0xBF;
    else if (b >= 0x80) n = 0;
    bool ok = n != 0 && i + n <= xml.size();
    for (size_t k = 1; ok && k < n; ++k) {
      const auto c = static_cast<unsigned char>(xml[i + k]);
      ok = k == 1 ? (c >= lo && c <= hi) : (c >= 0x80 && c <= 0xBF);
    }
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", b);
      throw UrdfError(src + ":" + std::to_string(line) + ": byte " + hex + " at offset " + std::to_string(i) +
                      " is not UTF-8 (a URDF is XML in UTF-8)");
    }
    i += n;
  }
}

// the scan: file order, line numbers, NaN/Inf and tree checks before urdfdom sees the text
Parsed parse(const std::string& xml, const std::string& src) {
  check_utf8(xml, src);
  Parsed p;
  std::vector<XmlElement> els;
  std::string scan_error;
  const bool scanned = scan_xml(xml, els, scan_error);
  // tinyxml recurses once per level: a deep file is refused before urdfdom sees it (a URDF needs 5)
  constexpr int kMaxDepth = 100;
  for (const XmlElement& e : els)
    if (e.depth > kMaxDepth)
      throw UrdfError(src + ":" + std::to_string(e.line) + ": <" + e.tag + "> nested " + std::to_string(e.depth) +
                      " levels deep, more than " + std::to_string(kMaxDepth));
  if (scanned) {
    check_numbers(els, src);
    p.scan = scan_structure(els);
    check_tree(p.scan, src);
  }
  std::string messages;
  p.urdf = parse_with_urdfdom(xml, messages);
  if (!p.urdf) {
    if (messages.empty()) messages = "urdfdom rejected the file";
    if (!scanned) messages += " (" + scan_error + ")";
    throw UrdfError(src + ": malformed URDF: " + messages);
  }
  if (!scanned) throw UrdfError(src + ": cannot follow the XML structure: " + scan_error);
  return p;
}

// "<src>:<line>: link 'x'": where the scan found an element, for messages (line 0 if it did not)
class Places {
 public:
  Places(const std::string& src, const Scan& scan) : src(src), scan_(scan) {
    for (const auto& j : scan.joints) joint_by_name_[j.name] = &j;
  }
  std::string link(const std::string& name) const { return at(link_scan(name).line) + ": link '" + name + "'"; }
  std::string joint(const std::string& name) const {
    auto it = joint_by_name_.find(name);
    return at(it == joint_by_name_.end() ? 0 : it->second->line) + ": joint '" + name + "'";
  }
  // the joint's type as the file writes it
  std::string joint_type(const std::string& name) const {
    auto it = joint_by_name_.find(name);
    return it != joint_by_name_.end() ? it->second->type : "?";
  }
  // collision c of a link, at its own line when the scan has it
  std::string collision(const std::string& link, size_t c) const {
    const Scan::Link& l = link_scan(link);
    return at(c < l.collision_lines.size() ? l.collision_lines[c] : l.line) + ": link '" + link + "' <collision> " +
           std::to_string(c);
  }

  const std::string& src;

 private:
  std::string at(int line) const { return src + ":" + std::to_string(line); }
  const Scan::Link& link_scan(const std::string& name) const {
    static const Scan::Link unknown;
    auto it = scan_.links.find(name);
    return it == scan_.links.end() ? unknown : it->second;
  }
  const Scan& scan_;
  std::map<std::string, const Scan::Joint*> joint_by_name_;
};

std::set<std::string> frozen_joints(const urdf::ModelInterface& u, const std::vector<std::string>& freeze,
                                    const std::string& src) {
  std::set<std::string> frozen;
  for (const auto& f : freeze) {
    if (!u.joints_.count(f)) throw UrdfError(src + ": frozen joint '" + f + "' does not exist in the URDF");
    frozen.insert(f);
  }
  return frozen;
}

// supported type, finite numbers, a non-zero axis, ordered limits
void check_joint(const std::string& name, const urdf::Joint& j, const Places& places) {
  const std::string at = places.joint(name);
  check_finite_pose(j.parent_to_joint_origin_transform, at);
  if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR || j.type == urdf::Joint::UNKNOWN)
    throw UrdfError(at + ": unsupported joint type '" + places.joint_type(name) +
                    "' inside the tree (Herd takes revolute, continuous, prismatic, fixed)");
  if (j.type == urdf::Joint::FIXED) return;
  if (j.mimic)
    throw UrdfError(at + ": <mimic> of joint '" + j.mimic->joint_name +
                    "' is not supported (every joint is independent)");
  Vector3d a(j.axis.x, j.axis.y, j.axis.z);
  if (!a.allFinite()) throw UrdfError(at + ": <axis> is not finite");
  if (a.norm() < 1e-12)
    throw UrdfError(at + ": zero joint axis xyz=\"" + base::num_double(a.x()) + " " + base::num_double(a.y()) + " " +
                    base::num_double(a.z()) + "\"");
  if (j.limits) {
    const auto& l = *j.limits;
    for (double v : {l.lower, l.upper, l.effort, l.velocity})
      if (!std::isfinite(v)) throw UrdfError(at + ": <limit> is not finite");
    if (j.type != urdf::Joint::CONTINUOUS && l.lower > l.upper)
      throw UrdfError(at + ": <limit> lower=" + base::num_double(l.lower) +
                      " is above upper=" + base::num_double(l.upper));
    if (l.effort < 0 || l.velocity < 0)
      throw UrdfError(at + ": <limit> effort=" + base::num_double(l.effort) +
                      " velocity=" + base::num_double(l.velocity) + " must not be negative");
  }
  if (j.dynamics && !(std::isfinite(j.dynamics->damping) && std::isfinite(j.dynamics->friction)))
    throw UrdfError(at + ": <dynamics> is not finite");
}

// finite numbers, non-negative mass, positive semi-definite inertia
void check_inertial(const urdf::Inertial& in, const std::string& at) {
  check_finite_pose(in.origin, at);
  for (double v : {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
    if (!std::isfinite(v)) throw UrdfError(at + " is not finite");
  if (in.mass < 0) throw UrdfError(at + ": negative mass " + base::num_double(in.mass));
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(inertia_matrix(in));
  double lo = es.eigenvalues().minCoeff(), hi = es.eigenvalues().cwiseAbs().maxCoeff();
  if (lo < -1e-12 * std::max(hi, 1.0))
    throw UrdfError(at + ": inertia is not positive semi-definite (smallest eigenvalue " + base::num_double(lo) + ")");
}

// a finite pose and a primitive with positive sizes
void check_collision(const urdf::Collision& col, const std::string& at) {
  check_finite_pose(col.origin, at);
  if (!col.geometry) throw UrdfError(at + ": no geometry");
  auto positive = [&](double v, const char* what) {
    if (!(std::isfinite(v) && v > 0))
      throw UrdfError(at + ": " + what + "=" + base::num_double(v) + " must be positive");
  };
  switch (col.geometry->type) {
    case urdf::Geometry::SPHERE:
      positive(static_cast<const urdf::Sphere&>(*col.geometry).radius, "sphere radius");
      break;
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(*col.geometry).dim;
      positive(d.x, "box size x");
      positive(d.y, "box size y");
      positive(d.z, "box size z");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cy = static_cast<const urdf::Cylinder&>(*col.geometry);
      positive(cy.radius, "cylinder radius");
      positive(cy.length, "cylinder length");
      break;
    }
    default:
      throw UrdfError(at + ": unsupported collision geometry 'mesh' (Herd takes sphere, box, cylinder)");
  }
}

// every link's inertial and collisions, then a positive total mass
void check_links(const urdf::ModelInterface& u, const Places& places) {
  double total = 0.0;
  for (const auto& [name, l] : u.links_) {
    if (l->inertial) {
      check_inertial(*l->inertial, places.link(name) + ": <inertial>");
      total += l->inertial->mass;
    }
    for (size_t c = 0; c < l->collision_array.size(); ++c)
      check_collision(*l->collision_array[c], places.collision(name, c));
  }
  if (!(total > 0)) throw UrdfError(places.src + ": total mass " + base::num_double(total) + " kg is not positive");
}

// one link lumped into a moving body: its pose in the body frame
struct Lumped {
  urdf::LinkConstSharedPtr link;
  int body = 0;
  Isometry3d x_body_link = Isometry3d::Identity();
};

// the links lumped into moving bodies (visit order) and each body's joint (none for the base)
struct Lumping {
  std::vector<Lumped> lumped;
  std::vector<urdf::JointConstSharedPtr> body_joint;
};

// depth first from the root, children in file order: a moving joint starts a body, a fixed or
// frozen one lumps; fills the model's body tree
Lumping lump_tree(const urdf::ModelInterface& u, const Scan& scan, const std::set<std::string>& frozen,
                  const Places& places, sim::Model& m) {
  std::map<std::string, std::vector<urdf::JointConstSharedPtr>> children;
  for (const auto& j : scan.joints) {
    auto it = u.joints_.find(j.name);
    if (it != u.joints_.end()) children[it->second->parent_link_name].push_back(it->second);
  }
  Lumping t;
  std::set<std::string> seen;
  auto visit = [&](auto&& self, urdf::LinkConstSharedPtr link, int body, const Isometry3d& x) -> void {
    if (!seen.insert(link->name).second) throw UrdfError(places.link(link->name) + ": reached twice (kinematic loop)");
    t.lumped.push_back({link, body, x});
    for (const auto& j : children[link->name]) {
      urdf::LinkConstSharedPtr child = u.getLink(j->child_link_name);
      if (!child) throw UrdfError(places.joint(j->name) + ": child link '" + j->child_link_name + "' not found");
      Isometry3d xj = x * to_iso(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::FIXED || frozen.count(j->name)) {
        self(self, child, body, xj);
        continue;
      }
      const int b = m.nbody++;
      t.body_joint.push_back(j);
      m.body_name.push_back(child->name);
      m.body_parent.push_back(body);
      m.body_pos.push_back(vec3(xj.translation()));
      m.body_rot.push_back(mat3(xj.linear()));
      self(self, child, b, Isometry3d::Identity());
    }
  };
  urdf::LinkConstSharedPtr root = u.getRoot();
  m.nbody = 1;
  m.body_name.push_back(root->name);
  m.body_parent.push_back(-1);
  m.body_pos.push_back({0, 0, 0});
  m.body_rot.push_back(mat3(Matrix3d::Identity()));
  t.body_joint.push_back(nullptr);
  visit(visit, root, 0, Isometry3d::Identity());
  if (seen.size() != u.links_.size())
    for (const auto& [name, l] : u.links_)
      if (!seen.count(name)) throw UrdfError(places.link(name) + ": not reachable from the root link (kinematic loop)");
  return t;
}

// each body's mass and centre of mass: the sums over its links
void lump_masses(const std::vector<Lumped>& lumped, const Places& places, sim::Model& m) {
  m.body_mass.assign(m.nbody, 0.0);
  std::vector<Vector3d> first(m.nbody, Vector3d::Zero());
  for (const auto& lp : lumped) {
    if (!lp.link->inertial) continue;
    const auto& in = *lp.link->inertial;
    m.body_mass[lp.body] += in.mass;
    first[lp.body] += in.mass * (lp.x_body_link * to_iso(in.origin)).translation();
  }
  m.body_com.resize(m.nbody);
  for (int b = 0; b < m.nbody; ++b) {
    if (!(m.body_mass[b] > 0))
      throw UrdfError(places.link(m.body_name[b]) + ": moving body with lumped mass " +
                      base::num_double(m.body_mass[b]) + " kg (its inertia is not positive definite)");
    m.body_com[b] = vec3(first[b] / m.body_mass[b]);
  }
}

// each body's inertia about its centre of mass: its links' inertias rotated and moved there
void lump_inertias(const std::vector<Lumped>& lumped, const Places& places, sim::Model& m) {
  std::vector<Matrix3d> inertia(m.nbody, Matrix3d::Zero());
  for (const auto& lp : lumped) {
    if (!lp.link->inertial) continue;
    const auto& in = *lp.link->inertial;
    Isometry3d xi = lp.x_body_link * to_iso(in.origin);
    const auto& c = m.body_com[lp.body];
    Vector3d d = xi.translation() - Vector3d(c[0], c[1], c[2]);
    // I_B = R I R^T + m (|d|^2 E - d d^T)   (rotation, then the parallel-axis theorem)
    inertia[lp.body] += xi.linear() * inertia_matrix(in) * xi.linear().transpose() +
                        in.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  m.body_inertia.resize(m.nbody);
  for (int b = 0; b < m.nbody; ++b) {
    Matrix3d I = 0.5 * (inertia[b] + inertia[b].transpose());
    Eigen::SelfAdjointEigenSolver<Matrix3d> es(I);
    Vector3d ev = es.eigenvalues();  // ascending
    const std::string moments =
        base::num_double(ev[0]) + ", " + base::num_double(ev[1]) + ", " + base::num_double(ev[2]);
    if (!(ev[0] > 1e-12 * std::max(ev[2], 1e-300)))
      throw UrdfError(places.link(m.body_name[b]) + ": lumped inertia of the moving body is not positive definite "
                      "(principal moments " + moments + ")");
    if (ev[0] + ev[1] < ev[2] * (1 - 1e-9))
      throw UrdfError(places.link(m.body_name[b]) + ": lumped principal moments " + moments +
                      " violate the triangle inequality A + B >= C");
    m.body_inertia[b] = mat3(I);
  }
}

// joint j moves body j + 1
void add_joints(const std::vector<urdf::JointConstSharedPtr>& body_joint, sim::Model& m) {
  m.njnt = m.nbody - 1;
  for (int b = 1; b < m.nbody; ++b) {
    const auto& j = *body_joint[b];
    Vector3d a = Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
    m.jnt_name.push_back(j.name);
    m.jnt_type.push_back(j.type == urdf::Joint::PRISMATIC ? sim::JointType::Prismatic : sim::JointType::Revolute);
    m.jnt_axis.push_back(vec3(a));
    const bool limited = j.type != urdf::Joint::CONTINUOUS;
    m.jnt_limited.push_back(limited);
    m.jnt_lower.push_back(limited && j.limits ? j.limits->lower : 0.0);
    m.jnt_upper.push_back(limited && j.limits ? j.limits->upper : 0.0);
    m.jnt_effort.push_back(j.limits ? j.limits->effort : 0.0);
    m.jnt_velocity.push_back(j.limits ? j.limits->velocity : 0.0);
    m.jnt_damping.push_back(j.dynamics ? j.dynamics->damping : 0.0);
  }
  m.nq = 7 + m.njnt;
  m.nv = 6 + m.njnt;
}

// one collision primitive of body b, named by the <collision> name or "<link>/<index>"
void add_geom(const Lumped& lp, size_t c, int b, sim::Model& m) {
  const auto& col = *lp.link->collision_array[c];
  Isometry3d xg = lp.x_body_link * to_iso(col.origin);
  m.geom_name.push_back(!col.name.empty() ? col.name : lp.link->name + "/" + std::to_string(c));
  m.geom_body.push_back(b);
  m.geom_pos.push_back(vec3(xg.translation()));
  m.geom_rot.push_back(mat3(xg.linear()));
  switch (col.geometry->type) {
    case urdf::Geometry::SPHERE:
      m.geom_type.push_back(sim::GeomType::Sphere);
      m.geom_size.push_back({static_cast<const urdf::Sphere&>(*col.geometry).radius, 0.0, 0.0});
      break;
    case urdf::Geometry::BOX: {
      const auto& d = static_cast<const urdf::Box&>(*col.geometry).dim;
      m.geom_type.push_back(sim::GeomType::Box);
      m.geom_size.push_back({0.5 * d.x, 0.5 * d.y, 0.5 * d.z});
      break;
    }
    default: {
      const auto& cy = static_cast<const urdf::Cylinder&>(*col.geometry);
      m.geom_type.push_back(sim::GeomType::Cylinder);
      m.geom_size.push_back({cy.radius, 0.5 * cy.length, 0.0});
      break;
    }
  }
}

// collision primitives, body by body, each body's links in visit order
void add_geoms(const std::vector<Lumped>& lumped, sim::Model& m) {
  for (int b = 0; b < m.nbody; ++b)
    for (const auto& lp : lumped)
      if (lp.body == b)
        for (size_t c = 0; c < lp.link->collision_array.size(); ++c) add_geom(lp, c, b, m);
  m.ngeom = static_cast<int>(m.geom_name.size());
}

}  // namespace

sim::Model load_urdf_string(const std::string& xml, const std::string& src, const std::vector<std::string>& freeze) {
  const Parsed p = parse(xml, src);
  const urdf::ModelInterface& u = *p.urdf;
  const Places places(src, p.scan);
  const std::set<std::string> frozen = frozen_joints(u, freeze, src);
  for (const auto& [name, j] : u.joints_) check_joint(name, *j, places);
  check_links(u, places);

  sim::Model m;
  m.name = u.getName();
  m.source = src;
  const Lumping t = lump_tree(u, p.scan, frozen, places, m);
  // mass properties per body, two passes: centre of mass, then rotated inertias about it
  lump_masses(t.lumped, places, m);
  lump_inertias(t.lumped, places, m);
  add_joints(t.body_joint, m);
  add_geoms(t.lumped, m);
  return m;
}

sim::Model load_urdf(const std::string& path, const std::vector<std::string>& freeze) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw UrdfError(path + ": cannot open the URDF file");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw UrdfError(path + ": cannot read the URDF file");
  return load_urdf_string(ss.str(), path, freeze);
}

}  // namespace robot
