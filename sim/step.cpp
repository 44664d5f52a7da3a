#include "sim/step.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/integrate.h"
#include "sim/lane.h"

namespace sim {

namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok)
    throw std::invalid_argument(std::string("sim params: ") + field + " = " + std::to_string(value) + " (" +
                                rule + ")");
}

}  // namespace

void check_sim_params(const SimParams& sp) {
  static_assert(kMaxSolverIterations == 10000 && kMaxBodySlots == 256, "the rules below name the bounds");
  require(std::isfinite(sp.dt) && sp.dt > 0.0, "dt", sp.dt, "must be positive and finite");
  // upper bounds far above any use (defaults 30 and 8): 1e8 iterations ran until killed, 1e8 slots
  // exhausted the memory
  require(sp.solver.iterations >= 1 && sp.solver.iterations <= kMaxSolverIterations, "solver.iterations",
          sp.solver.iterations, "must be 1 to 10000");
  require(sp.solver.erp >= 0.0 && sp.solver.erp <= 1.0, "solver.erp", sp.solver.erp, "must be in [0, 1]");
  require(std::isfinite(sp.solver.slop) && sp.solver.slop >= 0.0, "solver.slop", sp.solver.slop, "must be >= 0");
  require(std::isfinite(sp.contact.margin) && sp.contact.margin >= 0.0, "contact.margin", sp.contact.margin,
          "must be >= 0");
  require(std::isfinite(sp.contact.speculative_time) && sp.contact.speculative_time >= 0.0, "contact.speculative_time",
          sp.contact.speculative_time, "must be >= 0");
  require(std::isfinite(sp.contact.max_margin) && sp.contact.max_margin >= sp.contact.margin, "contact.max_margin",
          sp.contact.max_margin, "must be >= contact.margin");
  require(sp.contact.body_slots >= 0 && sp.contact.body_slots <= kMaxBodySlots, "contact.body_slots",
          sp.contact.body_slots, "must be 0 to 256");
  static_assert(kMaxSphereContacts == 4, "the rule below names the bound");
  require(sp.contact.sphere_contacts >= 1 && sp.contact.sphere_contacts <= kMaxSphereContacts, "contact.sphere_contacts",
          sp.contact.sphere_contacts, "must be 1 to 4");
  const char* g[3] = {"gravity[0]", "gravity[1]", "gravity[2]"};
  for (int i = 0; i < 3; ++i) require(std::isfinite(sp.gravity[i]), g[i], sp.gravity[i], "must be finite");
  require(std::isfinite(sp.motor.saturation) && sp.motor.saturation > 0.0, "motor.saturation",
          sp.motor.saturation, "must be positive");
  require(std::isfinite(sp.motor.effort) && sp.motor.effort > 0.0, "motor.effort", sp.motor.effort,
          "must be positive");
  require(std::isfinite(sp.motor.vmax) && sp.motor.vmax > 0.0, "motor.vmax", sp.motor.vmax, "must be positive");
}

template <class S>
void stage_actuation(const Model& m, const SimParams& sp, const Params<S>& p, const State<S>& s,
                     StepWorkspace<S>& ws, Drive drive, const S* u) {
  for (int i = 0; i < 6; ++i) ws.tau[i] = S(0);
  // the DC motor (IsaacLab's DCMotor) or the torques as given
  if (drive == Drive::JointTarget)
    for (int j = 0; j < m.njnt; ++j)
      ws.tau[6 + j] = dc_motor_torque(sp.motor, p.kp, p.kd, u[j], s.q[7 + j], s.v[6 + j]);
  else
    for (int j = 0; j < m.njnt; ++j) ws.tau[6 + j] = u[j];
}

template <class S>
void stage_kinematics(const Model& m, const SimParams& sp, const Params<S>& p, const State<S>& s,
                      StepWorkspace<S>& ws) {
  Tree<S>& tree = ws.dyn.kin.tree;
  // added base mass: a point mass at the base CoM on top of the Model's base inertia
  const Vec3<S> com{S(m.body_com[0][0]), S(m.body_com[0][1]), S(m.body_com[0][2])};
  tree.inertia[0] = ws.base_inertia + inertia_from_com(p.added_base_mass, com, zeros3<S>());
  tree.gravity = Vec3<S>{S(sp.gravity[0]), S(sp.gravity[1]), S(sp.gravity[2])};
  forward_kinematics(m, ws.dyn.kin, s.q.data(), s.v.data());
}

template <class S>
void stage_mass(const Model& m, const State<S>& s, StepWorkspace<S>& ws) {
  crba(m, ws.dyn, s.q.data(), ws.M.data());
  ltdl_factor(m, ws.dyn, ws.M.data());
}

template <class S>
void stage_bias(const Model& m, const SimParams& sp, const State<S>& s, StepWorkspace<S>& ws) {
  // bias = RNEA(q, v, qacc = 0)
  for (int i = 0; i < m.nv; ++i) ws.dyn.qacc[i] = S(0);
  rnea(m, ws.dyn, s.q.data(), s.v.data(), ws.dyn.qacc.data(), ws.bias.data());
  // v* = v + dt M^-1 (tau - bias)
  const S dt(sp.dt);
  for (int i = 0; i < m.nv; ++i) ws.vstar[i] = ws.tau[i] - ws.bias[i];
  ltdl_solve(m, ws.dyn, ws.M.data(), ws.vstar.data());
  for (int i = 0; i < m.nv; ++i) ws.vstar[i] = s.v[i] + dt * ws.vstar[i];
}

template <class S>
void stage_integrate(const Model& m, const SimParams& sp, State<S>& s) {
  integrate_position(m, s.q.data(), s.v.data(), S(sp.dt));
}

template <class S>
void stage_contacts(const Model& m, const SimParams& sp, const ContactLayout& lay, const Heightfield& hf,
                    StepWorkspace<S>& ws, CollisionWorkspace& cws) {
  detect_contacts(m, lay, sp.contact, cws, ws.dyn.kin, hf, ws.contacts.data());
}

template <class S>
void step(const Model& m, const SimParams& sp, const ContactLayout& lay, const Heightfield& hf, const Params<S>& p,
          State<S>& s, StepWorkspace<S>& ws, CollisionWorkspace& cws, Drive drive, const S* u) {
  stage_actuation(m, sp, p, s, ws, drive, u);
  stage_kinematics(m, sp, p, s, ws);
  stage_contacts(m, sp, lay, hf, ws, cws);
  stage_mass(m, s, ws);
  stage_bias(m, sp, s, ws);
  solve_contacts(m, sp.solver, S(sp.dt), p, s, ws);
  stage_integrate(m, sp, s);
}

template <class S>
void step_given_contacts(const Model& m, const SimParams& sp, const Params<S>& p, State<S>& s,
                         StepWorkspace<S>& ws, Drive drive, const S* u) {
  stage_actuation(m, sp, p, s, ws, drive, u);
  stage_kinematics(m, sp, p, s, ws);
  // (contacts: given in ws.contacts)
  stage_mass(m, s, ws);
  stage_bias(m, sp, s, ws);
  solve_contacts(m, sp.solver, S(sp.dt), p, s, ws);
  stage_integrate(m, sp, s);
}

#define HERD_STEP_INSTANTIATE(S)                                                                          \
  template void stage_actuation<S>(const Model&, const SimParams&, const Params<S>&, const State<S>&,      \
                                   StepWorkspace<S>&, Drive, const S*);                                   \
  template void stage_kinematics<S>(const Model&, const SimParams&, const Params<S>&, const State<S>&,     \
                                    StepWorkspace<S>&);                                                   \
  template void stage_mass<S>(const Model&, const State<S>&, StepWorkspace<S>&);                           \
  template void stage_bias<S>(const Model&, const SimParams&, const State<S>&, StepWorkspace<S>&);         \
  template void stage_integrate<S>(const Model&, const SimParams&, State<S>&);                             \
  template void step_given_contacts<S>(const Model&, const SimParams&, const Params<S>&, State<S>&,        \
                                       StepWorkspace<S>&, Drive, const S*);
HERD_STEP_INSTANTIATE(double)
HERD_STEP_INSTANTIATE(float)
#undef HERD_STEP_INSTANTIATE
// lanes: every stage but detection (detect_contacts has no Lane instantiation yet)
template void stage_actuation<Lane>(const Model&, const SimParams&, const Params<Lane>&, const State<Lane>&,
                                    StepWorkspace<Lane>&, Drive, const Lane*);
template void stage_kinematics<Lane>(const Model&, const SimParams&, const Params<Lane>&, const State<Lane>&,
                                     StepWorkspace<Lane>&);
template void stage_mass<Lane>(const Model&, const State<Lane>&, StepWorkspace<Lane>&);
template void stage_bias<Lane>(const Model&, const SimParams&, const State<Lane>&, StepWorkspace<Lane>&);
template void stage_integrate<Lane>(const Model&, const SimParams&, State<Lane>&);
template void step_given_contacts<Lane>(const Model&, const SimParams&, const Params<Lane>&, State<Lane>&,
                                        StepWorkspace<Lane>&, Drive, const Lane*);

// the stages with detection: double and float (detect_contacts has no Lane instantiation yet)
#define HERD_STEP_DETECT_INSTANTIATE(S)                                                                   \
  template void stage_contacts<S>(const Model&, const SimParams&, const ContactLayout&, const Heightfield&, \
                                  StepWorkspace<S>&, CollisionWorkspace&);                                \
  template void step<S>(const Model&, const SimParams&, const ContactLayout&, const Heightfield&,          \
                        const Params<S>&, State<S>&, StepWorkspace<S>&, CollisionWorkspace&, Drive, const S*);
HERD_STEP_DETECT_INSTANTIATE(double)
HERD_STEP_DETECT_INSTANTIATE(float)
#undef HERD_STEP_DETECT_INSTANTIATE

}  // namespace sim
