// Per-env data of the physics step over a scalar S: Params (what domain randomization changes),
// State (the minimum a resume needs) and StepWorkspace (derived scratch, sized once from the Model).
//
// The split follows STYLE.md: the Model is immutable and shared by every env; Params and State are
// per env; the StepWorkspace holds everything derived (kinematics, contacts, Jacobians, the Delassus
// matrix, PGS scratch) and the step's outputs (contact forces), allocated once in its constructor:
// no heap allocation inside sim::step.
#pragma once
#include <vector>

#include "sim/contact.h"
#include "sim/dynamics.h"
#include "sim/model.h"
#include "sim/spatial.h"

namespace sim {

// per-env physical parameters randomized by domain randomization (SPEC §4); a lane type holds one
// value per env. Added base mass: a point mass at the Model's base centre of mass, folded into the
// base's spatial inertia in the StepWorkspace's Tree<S> at the start of every step (the Model is not
// copied): I_0 = I_0(Model) + (dm, dm c, dm [c]x [c]x^T) (Featherstone 2008, eq. 2.63 with Ic = 0).
template <class S>
struct Params {
  S mu = S(1.0);               // Coulomb friction coefficient of every contact (SPEC §2 default 1.0)
  S added_base_mass = S(0.0);  // kg at the base CoM (IsaacLab randomizes it in [-5, 5])
  S kp = S(80.0);              // DC motor stiffness, N m / rad (SPEC §1, legged_gym's ANYmal gains)
  S kd = S(2.0);               // DC motor damping, N m s / rad
};

// what a resume needs, nothing derived: the generalized coordinates and the previous step's contact
// impulses (the PGS warm start)
template <class S>
struct State {
  State(const Model& m, const ContactLayout& lay);
  std::vector<S> q;        // nq: base position (world), base quaternion w x y z, joint angles
  std::vector<S> v;        // nv: base linear velocity (world), base angular velocity (base frame), joints
  std::vector<S> impulse;  // 3 nslot: the last step's contact impulse of each slot as a world-frame
                           // vector (N s), slot k at [3k, 3k+3); zero for inactive slots. Stored in
                           // the world frame so that it projects onto the next step's contact basis.
};

// scratch and outputs of one env's physics step (sized once; contents valid after sim::step)
template <class S>
struct StepWorkspace {
  StepWorkspace(const Model& m, const ContactLayout& lay);

  Workspace<S> dyn;             // kinematics, RNEA/CRBA scratch; dyn.kin.tree.inertia[0] carries the
                                // added base mass of the last step's Params
  Inertia<S> base_inertia;      // the Model's base spatial inertia (before the added mass)
  int nslot = 0;                // slots of the ContactLayout
  int nrow = 0;                 // 3 nslot constraint rows: (normal, tangent 1, tangent 2) per slot

  // stage outputs, in step order
  std::vector<S> tau;           // nv: applied generalized force (actuators on the joints, 0 on the base)
  std::vector<Contact<S>> contacts;  // nslot: detection's contacts (inactive slots masked)
  std::vector<S> M;             // nv x nv: mass matrix, then its LTDL factor (in place)
  std::vector<S> bias;          // nv: C(q, v) v + g(q) (RNEA with qacc = 0)
  std::vector<S> vstar;         // nv: unconstrained velocity v + dt M^-1 (tau - bias)
  std::vector<Vec3<S>> t1, t2;  // nslot: contact tangents (n, t1, t2 right-handed)
  std::vector<S> J;             // nrow x nv row-major: contact Jacobian rows (normal, t1, t2 per slot)
  std::vector<S> MinvJt;        // nrow x nv row-major: row r = M^-1 J_r^T
  std::vector<S> A;             // nrow x nrow: Delassus matrix J M^-1 J^T
  std::vector<S> b;             // nrow: J v*, the contact-space velocity without impulses
  std::vector<S> target;        // nslot: normal velocity target (drift correction / speculative gap)
  std::vector<S> lambda;        // nrow: impulses in the contact bases (normal >= 0, tangent in the cone)
  S residual = S(0);            // |delta lambda| of the last PGS sweep (N s): the solve's convergence

  // contact forces of the step (impulse / dt), world frame
  std::vector<Vec3<S>> slot_force;  // nslot: force of the terrain on the body at each slot
  std::vector<Vec3<S>> body_force;  // nbody: sum over the body's slots (base, thighs, shanks, feet)
  std::vector<S> normal_force;      // nslot: normal component (N), >= 0
};

}  // namespace sim
