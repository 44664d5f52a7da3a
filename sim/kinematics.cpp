#include "sim/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/lane.h"

namespace sim {

namespace {

template <class S>
Vec3<S> to_vec(const Vec3d& a) {
  return {S(a[0]), S(a[1]), S(a[2])};
}

template <class S>
Mat3<S> to_mat(const Mat3d& a) {
  Mat3<S> r;
  for (int i = 0; i < 9; ++i) r.m[i] = S(a[i]);
  return r;
}

}  // namespace

template <class S>
Tree<S>::Tree(const Model& m)
    : X_tree(m.nbody), axis(m.nbody, zero3<S>()), type(m.nbody, JointType::Free), inertia(m.nbody) {
  for (int i = 0; i < m.nbody; ++i) {
    X_tree[i] = {to_mat<S>(m.body_rot[i]), to_vec<S>(m.body_pos[i])};
    inertia[i] = inertia_from_com(S(m.body_mass[i]), to_vec<S>(m.body_com[i]), to_mat<S>(m.body_inertia[i]));
  }
  for (int j = 0; j < m.njnt; ++j) {
    axis[j + 1] = to_vec<S>(m.jnt_axis[j]);
    type[j + 1] = m.jnt_type[j];
  }
  gravity = to_vec<S>(m.gravity);
}

template <class S>
Kinematics<S>::Kinematics(const Model& m) : tree(m), X_parent(m.nbody), X_world(m.nbody), v(m.nbody) {}

template <class S>
void forward_kinematics(const Model& m, Kinematics<S>& k, const S* q) {
  // the base: world <- base from the position and the normalized quaternion
  Quat<S> quat = normalized(Quat<S>{q[3], q[4], q[5], q[6]});
  k.X_parent[0] = {quat_to_mat(quat), Vec3<S>{q[0], q[1], q[2]}};
  k.X_world[0] = k.X_parent[0];
  // each joint at its body's origin: X_parent = X_tree * X_J(q) (revolute: rotation about the axis,
  // prismatic: translation along it, both in the body frame)
  for (int i = 1; i < m.nbody; ++i) {
    const Pose<S>& xt = k.tree.X_tree[i];
    const Vec3<S>& a = k.tree.axis[i];
    S qi = q[6 + i];
    if (k.tree.type[i] == JointType::Prismatic)
      k.X_parent[i] = {xt.R, xt.p + xt.R * (qi * a)};
    else
      k.X_parent[i] = {xt.R * axis_angle(a, qi), xt.p};
    k.X_world[i] = k.X_world[m.body_parent[i]] * k.X_parent[i];
  }
}

template <class S>
void forward_kinematics(const Model& m, Kinematics<S>& k, const S* q, const S* v) {
  forward_kinematics(m, k, q);
  // base: nu = (omega_B, R^T v_world)
  k.v[0] = {Vec3<S>{v[3], v[4], v[5]}, mul_t(k.X_parent[0].R, Vec3<S>{v[0], v[1], v[2]})};
  for (int i = 1; i < m.nbody; ++i)
    k.v[i] = motion_to_child(k.X_parent[i], k.v[m.body_parent[i]]) +
             v[5 + i] * motion_subspace(k.tree.type[i], k.tree.axis[i]);
}

void check_input(std::span<const double> x, int n, const char* what) {
  if (static_cast<int>(x.size()) != n)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(n) + " values, got " +
                                std::to_string(x.size()));
  for (size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] is not finite (" +
                                  std::to_string(x[i]) + ")");
}

std::vector<Pose<double>> body_poses(const Model& m, std::span<const double> q) {
  check_input(q, m.nq, "q");
  Kinematics<double> k(m);
  forward_kinematics(m, k, q.data());
  return k.X_world;
}

template struct Tree<double>;
template struct Tree<float>;
template struct Kinematics<double>;
template struct Kinematics<float>;
template void forward_kinematics<double>(const Model&, Kinematics<double>&, const double*);
template void forward_kinematics<float>(const Model&, Kinematics<float>&, const float*);
template void forward_kinematics<double>(const Model&, Kinematics<double>&, const double*, const double*);
template void forward_kinematics<float>(const Model&, Kinematics<float>&, const float*, const float*);

template struct Tree<Lane>;
template struct Kinematics<Lane>;
template void forward_kinematics<Lane>(const Model&, Kinematics<Lane>&, const Lane*);
template void forward_kinematics<Lane>(const Model&, Kinematics<Lane>&, const Lane*, const Lane*);

}  // namespace sim
