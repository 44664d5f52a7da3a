// Herd's reference rigid-body dynamics over a scalar S: RNEA, CRBA with the tree-sparse LTDL
// factorization, ABA, energy. Written once over S, instantiated for double and float.
//
// Coordinates (MuJoCo's free joint, everywhere in this API):
//   q    (nq = 7 + njnt): base position (world), base quaternion w x y z (world <- base), joints
//   v    (nv = 6 + njnt): base linear velocity of the base origin (world frame), base angular velocity
//                         (base frame), joint velocities
//   qacc (nv): d/dt of v; for the base, qacc[0:3] = d/dt of the world-frame linear velocity
//   tau  (nv): generalized force in v's coordinates (MuJoCo's qfrc_applied): tau[0:3] a force on
//              the base origin in the world frame, tau[3:6] a moment in the base frame
//   M    (nv x nv, row-major): mass matrix in v's coordinates (MuJoCo's mj_fullM)
// Internally the base uses its body-frame spatial velocity nu = (omega_B, v_B), v_B = R^T v_world.
// The map nu = T v (T = R^T on the linear block) gives, with omega = omega_B:
//   body-frame spatial acceleration a_B.lin = R^T qacc[0:3] - omega x v_B  (d/dt R^T = -[omega]x R^T)
//   qacc[0:3] = R (a_B.lin + omega x v_B)
//   tau[0:3]  = R f_B.lin, tau[3:6] = n_B (power tau . v = f_B . nu)
//   M = T^T M_nu T: the base linear rows and columns are rotated by R.
#pragma once
#include <span>
#include <vector>

#include "sim/kinematics.h"
#include "sim/model.h"
#include "sim/spatial.h"

namespace sim {

// ---- double convenience API (allocates a Workspace per call; for tools and tests) ----
// Every input is checked (size and finiteness) and a std::invalid_argument names it.

// forward dynamics by ABA: qacc = M(q)^-1 (tau - C(q, v) v - g(q)) (nv); MuJoCo: qacc, qfrc_applied = tau
std::vector<double> forward_dynamics(const Model& m, std::span<const double> q, std::span<const double> v,
                                     std::span<const double> tau);
// inverse dynamics by RNEA: tau = M(q) qacc + C(q, v) v + g(q) (nv); MuJoCo: qfrc_inverse
std::vector<double> inverse_dynamics(const Model& m, std::span<const double> q, std::span<const double> v,
                                     std::span<const double> qacc);
// mass matrix by CRBA, row-major nv x nv, full (both triangles); MuJoCo: mj_fullM(qM)
std::vector<double> mass_matrix(const Model& m, std::span<const double> q);
// bias forces C(q, v) v + g(q) (nv) = inverse_dynamics(q, v, 0); MuJoCo: qfrc_bias
std::vector<double> bias_forces(const Model& m, std::span<const double> q, std::span<const double> v);

// kinetic energy 1/2 v^T M v and potential energy -sum_i m_i g . com_i (MuJoCo: energy[1], energy[0])
template <class S>
struct Energy {
  S kinetic, potential;
};
Energy<double> energy(const Model& m, std::span<const double> q, std::span<const double> v);

// ---- the algorithms over S ----

// scratch of the algorithms, sized once from the Model; no allocation in the calls below
template <class S>
struct Workspace {
  explicit Workspace(const Model& m);
  Kinematics<S> kin;               // poses and body velocities of the last call
  std::vector<int> dof_parent;     // lambda (nv): parent dof, -1 for dof 0; base dofs are a chain
  std::vector<Motion<S>> a, c;     // body accelerations, velocity-product accelerations (nbody)
  std::vector<Force<S>> f, pA, U;  // body forces, articulated bias forces, U = I^A S (nbody)
  std::vector<Inertia<S>> Ic;      // composite rigid-body inertias (nbody)
  std::vector<SpatialMat<S>> IA;   // articulated-body inertias (nbody)
  std::vector<S> D, u;             // ABA's S^T U and tau - S^T p^A (nbody)
  std::vector<S> qacc;             // nv scratch for the integrators
};

// RNEA (Featherstone 2008, Table 5.1; floating base as in ch. 9): tau (nv) from q, v, qacc;
// gravity enters as the base acceleration offset -a_g
template <class S>
void rnea(const Model& m, Workspace<S>& ws, const S* q, const S* v, const S* qacc, S* tau);

// CRBA (Featherstone 2008, Table 6.2): M (nv x nv row-major, both triangles) in v's coordinates
template <class S>
void crba(const Model& m, Workspace<S>& ws, const S* q, S* M);

// tree-sparse factorization M = L^T D L in place (Featherstone 2008, sec. 6.5): L's
// strict lower part and D on the diagonal overwrite M's lower triangle; uses ws.dof_parent
template <class S>
void ltdl_factor(const Model& m, const Workspace<S>& ws, S* M);

// solve M x = b with the factor of ltdl_factor; b (nv) is overwritten by x (Featherstone 2008, sec. 6.5)
template <class S>
void ltdl_solve(const Model& m, const Workspace<S>& ws, const S* LD, S* b);

// ABA (Featherstone 2008, Table 7.1; floating base as in ch. 9): qacc (nv) from q, v, tau
template <class S>
void aba(const Model& m, Workspace<S>& ws, const S* q, const S* v, const S* tau, S* qacc);

// kinetic energy sum_i 1/2 v_i . I_i v_i and potential energy -sum_i m_i g . com_i
template <class S>
Energy<S> energy(const Model& m, Workspace<S>& ws, const S* q, const S* v);

// the dof parent array lambda of the Model (nv): 0 <- 1 <- ... <- 5 for the base, then each joint's
// parent is the last dof of its parent body
std::vector<int> dof_parents(const Model& m);

}  // namespace sim
