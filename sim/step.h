// One physics step of one env over S, as a list of named stages (read it like MuJoCo's mj_step):
//
//   actuation   tau = DC motor(q*, q, qdot) on the joints (or raw joint torques)    sim/actuator.h
//   kinematics  body poses and velocities; the added base mass folded into the tree  sim/kinematics.h
//   contacts    detection fills the contact slots (sphere feet, shared body slots)  sim/collision.h
//   mass        M(q) by CRBA, factored M = L^T D L                                   sim/dynamics.h
//   bias        C(q, v) v + g(q) by RNEA with qacc = 0; v* = v + dt M^-1 (tau - bias)
//   solve       contact impulses by PGS; v = v* + M^-1 J^T lambda; contact forces   sim/contact_solver.h
//   integrate   q <- q (+) dt v with the new v (semi-implicit Euler)                 sim/integrate.h
//
// Everything is written over the scalar S (double, float; later a SIMD lane type, one lane = one
// env) without branches on S values; no heap allocation inside a step (StepWorkspace is sized once).
#pragma once
#include "sim/actuator.h"
#include "sim/collision.h"
#include "sim/contact.h"
#include "sim/contact_solver.h"
#include "sim/heightfield.h"
#include "sim/model.h"
#include "sim/state.h"

namespace sim {

// settings of the simulation shared by all envs (config), with the SPEC §2 defaults
struct SimParams {
  double dt = 0.005;                  // physics step, s (policy decimation 4 -> 50 Hz)
  ContactSolverParams solver;         // PGS iterations 30, erp 0.2, slop 0.001 m
  ContactParams contact;              // detection: margin 0.01 m (speculative), 8 shared body slots
  Vec3d gravity{0.0, 0.0, -9.81};     // world frame, m/s^2; replaces the Model's gravity in the step
  DcMotorParams motor;                // ANYdrive limits (saturation 120, effort 80, vmax 7.5); the
                                      // gains kp, kd come from Params (per env), not from here
};

// the largest solver.iterations and contact.body_slots check_sim_params accepts
inline constexpr int kMaxSolverIterations = 10000;
inline constexpr int kMaxBodySlots = 256;

// throws std::invalid_argument naming the field and value when a SimParams entry is out of range
void check_sim_params(const SimParams& sp);

// what the step's input u means
enum class Drive {
  JointTarget,  // u (njnt): joint position targets q*, through the DC motor with Params' kp, kd
  JointTorque,  // u (njnt): joint torques, applied as given (no limits)
};

// ---- the stages (in order) ----

// tau (ws.tau, nv): zero on the base, the joints' torque from u
template <class S>
void stage_actuation(const Model& m, const SimParams& sp, const Params<S>& p, const State<S>& s,
                     StepWorkspace<S>& ws, Drive drive, const S* u);

// the base inertia with Params' added mass, gravity from SimParams, and the forward kinematics of
// (q, v) into ws.dyn.kin
template <class S>
void stage_kinematics(const Model& m, const SimParams& sp, const Params<S>& p, const State<S>& s,
                      StepWorkspace<S>& ws);

// detection (sim/collision.h): ws.contacts from the poses in ws.dyn.kin against the terrain
template <class S>
void stage_contacts(const Model& m, const SimParams& sp, const ContactLayout& lay, const Heightfield& hf,
                    StepWorkspace<S>& ws, CollisionWorkspace& cws);

// M (ws.M) by CRBA, then its LTDL factor in place
template <class S>
void stage_mass(const Model& m, const State<S>& s, StepWorkspace<S>& ws);

// ws.bias = RNEA(q, v, 0); ws.vstar = v + dt M^-1 (tau - bias)
template <class S>
void stage_bias(const Model& m, const SimParams& sp, const State<S>& s, StepWorkspace<S>& ws);

// the contact solve (sim/contact_solver.h: solve_contacts) writes the new s.v and s.impulse

// q <- q (+) dt v (MuJoCo's mj_integratePos with the new velocity)
template <class S>
void stage_integrate(const Model& m, const SimParams& sp, State<S>& s);

// ---- the step ----

// one physics step: every stage above in order. lay and cws are built from (m, sp.contact) (and
// the field's resolution for cws); u has njnt entries (see Drive). Herd's code allocates nothing in
// the step; FCL's EPA allocates inside detection when a box or cylinder penetrates the terrain.
template <class S>
void step(const Model& m, const SimParams& sp, const ContactLayout& lay, const Heightfield& hf, const Params<S>& p,
          State<S>& s, StepWorkspace<S>& ws, CollisionWorkspace& cws, Drive drive, const S* u);

// the step with the contacts already in ws.contacts: every stage but detection. The caller runs
// stage_kinematics (or its own forward kinematics) on s.q, fills ws.contacts for that q (e.g. a test's
// own plane contacts), then calls this.
template <class S>
void step_given_contacts(const Model& m, const SimParams& sp, const Params<S>& p, State<S>& s,
                         StepWorkspace<S>& ws, Drive drive, const S* u);

}  // namespace sim
