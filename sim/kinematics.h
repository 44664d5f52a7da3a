// Forward kinematics of the Model's tree over a scalar S: body poses in the world and body velocities.
#pragma once
#include <span>
#include <vector>

#include "sim/model.h"
#include "sim/spatial.h"

namespace sim {

// the Model's constants converted to S once (a lane type broadcasts them to every lane)
template <class S>
struct Tree {
  explicit Tree(const Model& m);
  std::vector<Pose<S>> X_tree;      // parent <- body at q = 0 (nbody); body_pos, body_rot
  std::vector<Vec3<S>> axis;        // joint axis in the body frame (nbody; zero for the base)
  std::vector<JointType> type;      // joint of each body (nbody; Free for the base)
  std::vector<Inertia<S>> inertia;  // spatial inertia about the body origin, body frame (nbody)
  Vec3<S> gravity;                  // world frame
};

// outputs of forward kinematics (sized once from the Model)
template <class S>
struct Kinematics {
  explicit Kinematics(const Model& m);
  Tree<S> tree;
  std::vector<Pose<S>> X_parent;  // parent <- body at q (nbody); for the base: world <- base
  std::vector<Pose<S>> X_world;   // world <- body (nbody)
  std::vector<Motion<S>> v;       // spatial velocity of each body in its own frame (nbody)
};

// X_parent and X_world of every body from q (nq: MuJoCo free-joint convention, quaternion w x y z,
// normalized here before use)
template <class S>
void forward_kinematics(const Model& m, Kinematics<S>& k, const S* q);

// as above, plus the body velocities k.v from v (nv: base linear velocity in the world frame, base
// angular velocity in the base frame, joint velocities): v_0 = (omega_B, R^T v_world),
// v_i = X_i^-1 v_parent + S_i qd_i (Featherstone 2008, Table 5.1, first loop)
template <class S>
void forward_kinematics(const Model& m, Kinematics<S>& k, const S* q, const S* v);

// the joint's motion subspace S_i in the body frame: (axis, 0) revolute, (0, axis) prismatic
template <class S>
inline Motion<S> motion_subspace(JointType t, const Vec3<S>& axis) {
  Vec3<S> z = zero3<S>();
  return t == JointType::Prismatic ? Motion<S>{z, axis} : Motion<S>{axis, z};
}

// double convenience (allocates): world <- body pose of every body (nbody)
std::vector<Pose<double>> body_poses(const Model& m, std::span<const double> q);

// throws std::invalid_argument naming `what` when x.size() != n or an entry is not finite
void check_input(std::span<const double> x, int n, const char* what);

}  // namespace sim
