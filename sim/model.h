// The immutable robot model: a floating base and a tree of 1-DoF joints, MuJoCo-style flat arrays.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace sim {

using Vec3d = std::array<double, 3>;
using Mat3d = std::array<double, 9>;  // row-major 3x3

// joint of a moving body; the base (body 0) is always Free
enum class JointType { Free, Revolute, Prismatic };

// collision primitive; the order is the index of the collision dispatch table
enum class GeomType { Sphere, Box, Cylinder };

// Generalized coordinates follow MuJoCo's free joint, everywhere in Herd's public API:
//   q (nq = 7 + njnt): base position (world), base quaternion w x y z (world <- base), joint angles
//   v (nv = 6 + njnt): base linear velocity (world frame), base angular velocity (base frame),
//                      joint velocities; generalized forces and accelerations use v's coordinates.
struct Model {
  std::string name;    // robot name from the description
  std::string source;  // file the model was loaded from ("" when built in code)

  int nbody = 0;  // moving bodies, base included (body 0)
  int njnt = 0;   // 1-DoF joints (= nbody - 1); joint i moves body i + 1
  int nq = 0;     // 7 + njnt
  int nv = 0;     // 6 + njnt
  int ngeom = 0;  // collision primitives

  Vec3d gravity{0.0, 0.0, -9.81};  // world frame, m/s^2

  // bodies (nbody); body frames are the URDF link frames of the moving links
  std::vector<std::string> body_name;  // link name
  std::vector<int> body_parent;        // parent body id, -1 for the base; parent < child
  std::vector<Vec3d> body_pos;         // body origin in parent frame at q = 0 (nbody x 3)
  std::vector<Mat3d> body_rot;         // rotation parent <- body at q = 0 (nbody x 9)
  std::vector<double> body_mass;       // lumped mass, kg
  std::vector<Vec3d> body_com;         // lumped centre of mass in body frame
  std::vector<Mat3d> body_inertia;     // lumped inertia about the CoM, body-frame axes

  // joints (njnt); joint j sits at the origin of body j + 1
  std::vector<std::string> jnt_name;
  std::vector<JointType> jnt_type;     // Revolute or Prismatic (URDF continuous -> Revolute, unlimited)
  std::vector<Vec3d> jnt_axis;         // unit axis in the child body frame
  std::vector<bool> jnt_limited;       // false for continuous joints
  std::vector<double> jnt_lower;       // position limits (rad or m)
  std::vector<double> jnt_upper;
  std::vector<double> jnt_effort;      // URDF effort limit (N m or N)
  std::vector<double> jnt_velocity;    // URDF velocity limit (rad/s or m/s)
  std::vector<double> jnt_damping;     // URDF dynamics damping (not applied by the dynamics)

  // collision primitives (ngeom), moved into their moving body's frame
  std::vector<std::string> geom_name;  // "<urdf link>/<index in link>"
  std::vector<GeomType> geom_type;
  std::vector<int> geom_body;          // owning moving body
  std::vector<Vec3d> geom_pos;         // centre in body frame
  std::vector<Mat3d> geom_rot;         // rotation body <- geom
  std::vector<Vec3d> geom_size;        // sphere {r,0,0}; box half-extents {hx,hy,hz};
                                       // cylinder {r, half-length, 0} along the geom's z axis

  double total_mass() const {
    double m = 0.0;
    for (double b : body_mass) m += b;
    return m;
  }
  int body_id(const std::string& n) const;   // -1 if absent
  int joint_id(const std::string& n) const;  // -1 if absent
};

}  // namespace sim
