// Velocity-level contact solve of one physics step over S: contact Jacobians, the Delassus matrix
// and projected Gauss-Seidel with Coulomb friction (the solver stage of sim/step.h).
//
// Model: velocity-level time stepping (Stewart & Trinkle 1996; Anitescu & Potra 1997) solved by
// projected Gauss-Seidel (Catto's sequential impulses, Box2D; MuJoCo's PGS); the equations and
// sources are written out at the top of contact_solver.cpp. Per step, with the unconstrained velocity
//   v* = v + dt M^-1 (tau - bias)
// find the contact impulses lambda (3 per slot: normal, two tangents) with
//   v+ = v* + M^-1 J^T lambda,   lambda_n >= 0,  v+_n >= target,  lambda_n (v+_n - target) = 0,
//   |lambda_t| <= mu lambda_n (the Coulomb cone), lambda_t opposing the slip (maximal dissipation),
// no restitution. target = erp max(depth - slop, 0) / dt for a penetrating contact (drift
// correction, a Baumgarte bias) and depth / dt for a gap within the margin (speculative: the body
// may approach by the gap in one step, no more). Inactive slots are masked: their rows are zero and
// their impulses stay 0.
#pragma once
#include "sim/contact.h"
#include "sim/dynamics.h"
#include "sim/model.h"
#include "sim/state.h"

namespace sim {

// settings of the contact solve (part of SimParams)
struct ContactSolverParams {
  int iterations = 30;  // PGS sweeps over the slots per step (fixed: no early exit on S values)
  double erp = 0.2;     // fraction of the penetration beyond the slop removed per step
  double slop = 0.001;  // m: penetration left alone (keeps a resting contact from jittering)
};

// an orthonormal tangent basis of the unit normal n: (n, t1, t2) right-handed; branch-free (the
// helper axis is ex unless n is close to it, then ey)
template <class S>
void tangent_basis(const Vec3<S>& n, Vec3<S>& t1, Vec3<S>& t2);

// the contact Jacobian rows of the slots (nslot x 3 rows of nv, row-major): row 3k + {0,1,2} =
// {n, t1, t2}^T J_p, J_p the point Jacobian (in v's coordinates) of the body's material point at the
// contact point; masked to zero for inactive slots. Needs the poses in k (forward_kinematics).
template <class S>
void contact_jacobian(const Model& m, const Kinematics<S>& k, const Contact<S>* c, int nslot, Vec3<S>* t1,
                      Vec3<S>* t2, S* J);

// Delassus matrix A = J M^-1 J^T (3 nslot x 3 nslot) through the LTDL solves: MinvJt row r = M^-1 J_r^T.
// Empty slots (body < 0: no primitive in the slot) are skipped here and in pgs (an int test, not a
// value of S): their rows of MinvJt and A are not written and never read.
template <class S>
void delassus(const Model& m, const Workspace<S>& ws, const S* LD, const Contact<S>* c, int nslot, const S* J,
              S* MinvJt, S* A);

// the most slots pgs takes (its per-slot sweep constants live on the stack: no allocation)
inline constexpr int kMaxPgsSlots = 32;

// projected Gauss-Seidel over the slots (nslot <= kMaxPgsSlots, std::invalid_argument otherwise),
// `iterations` sweeps, starting from lambda (the warm start): per slot the normal row, then the two tangent rows as one 2x2 block, then the radial projection
// onto the cone |lambda_t| <= mu lambda_n. b = J v*, target = normal velocity targets (nslot).
// Returns the norm of the impulse change of the last sweep (N s).
template <class S>
S pgs(const Contact<S>* c, int nslot, const S* A, const S* b, const S* target, const S& mu, int iterations,
      S* lambda);

// the whole solve stage: from ws.contacts, ws.M (LTDL factor), ws.vstar and the kinematics in ws.dyn
// -> J, A, the targets, the warm start from s.impulse, PGS, the new velocity s.v = v* + M^-1 J^T lambda,
// the contact forces (ws.slot_force, ws.body_force, ws.normal_force) and s.impulse for the next step
template <class S>
void solve_contacts(const Model& m, const ContactSolverParams& sp, const S& dt, const Params<S>& p, State<S>& s,
                    StepWorkspace<S>& ws);

}  // namespace sim
