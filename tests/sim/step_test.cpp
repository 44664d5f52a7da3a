#include "sim/step.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "robot/anymal_d.h"
#include "sim/integrate.h"

// heap allocations counted while `counting` is set (the step must not allocate)
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

// ANYmal D in the air at the default pose, a little motion everywhere
template <class S>
void airborne(const sim::Model& m, sim::State<S>& s) {
  const std::vector<double> qj = robot::anymal_d_default_joint_angles(m);
  s.q[0] = 0.1, s.q[1] = -0.2, s.q[2] = 2.0;
  const double qn = std::sqrt(1.0 + 0.01 + 0.04 + 0.0009);
  s.q[3] = S(1.0 / qn), s.q[4] = S(0.1 / qn), s.q[5] = S(-0.2 / qn), s.q[6] = S(0.03 / qn);
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = S(qj[j]), s.v[6 + j] = S(0.3 * std::sin(j + 1.0));
  s.v[0] = 0.5, s.v[2] = -0.3, s.v[3] = 0.4, s.v[5] = -0.2;
}

}  // namespace

// SimParams' defaults are the documented ones; bad values are rejected with the field's name
TEST(Step, SimParamsDefaultsAndChecks) {
  sim::SimParams sp;
  EXPECT_EQ(sp.dt, 0.005);
  EXPECT_EQ(sp.solver.iterations, 30);
  EXPECT_EQ(sp.solver.erp, 0.2);
  EXPECT_EQ(sp.solver.slop, 0.001);
  EXPECT_EQ(sp.contact.margin, 0.01);
  EXPECT_EQ(sp.gravity[2], -9.81);
  EXPECT_NO_THROW(sim::check_sim_params(sp));
  auto bad = [](auto edit, const char* field) {
    sim::SimParams p;
    edit(p);
    try {
      sim::check_sim_params(p);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](sim::SimParams& p) { p.dt = 0.0; }, "dt");
  bad([](sim::SimParams& p) { p.dt = std::nan(""); }, "dt");
  bad([](sim::SimParams& p) { p.solver.iterations = 0; }, "solver.iterations");
  bad([](sim::SimParams& p) { p.solver.iterations = 100000000; }, "solver.iterations = 100000000.000000 (must be 1 to 10000)");
  bad([](sim::SimParams& p) { p.contact.body_slots = 100000000; }, "contact.body_slots = 100000000.000000 (must be 0 to 256)");
  bad([](sim::SimParams& p) { p.solver.erp = 1.5; }, "solver.erp");
  bad([](sim::SimParams& p) { p.solver.slop = -1e-3; }, "solver.slop");
  bad([](sim::SimParams& p) { p.contact.margin = -0.1; }, "contact.margin");
  bad([](sim::SimParams& p) { p.contact.speculative_time = -0.01; }, "contact.speculative_time");
  bad([](sim::SimParams& p) { p.contact.max_margin = 0.005; }, "contact.max_margin");
  bad([](sim::SimParams& p) { p.gravity[1] = INFINITY; }, "gravity[1]");
  bad([](sim::SimParams& p) { p.motor.effort = 0.0; }, "motor.effort");
}

// without contacts the step is the semi-implicit Euler step of the contact-free dynamics (ABA)
TEST(Step, NoContactsIsSemiImplicitEuler) {
  const sim::Model m = robot::load_anymal_d();
  sim::SimParams sp;
  const sim::ContactLayout lay(m, sp.contact);
  sim::Params<double> p;
  sim::State<double> s(m, lay);
  sim::StepWorkspace<double> ws(m, lay);
  airborne(m, s);
  std::vector<double> q = s.q, v = s.v, u(m.njnt), tau(m.nv, 0.0);
  for (int j = 0; j < m.njnt; ++j) u[j] = tau[6 + j] = 5.0 * std::cos(j);
  sim::Workspace<double> ref(m);
  for (int k = 0; k < 20; ++k) {
    sim::stage_kinematics(m, sp, p, s, ws);  // the caller's detection would run here: all slots empty
    sim::step_given_contacts(m, sp, p, s, ws, sim::Drive::JointTorque, u.data());
    sim::semi_implicit_euler(m, q.data(), v.data(), ref, tau.data(), sp.dt);
  }
  for (int i = 0; i < m.nq; ++i) EXPECT_NEAR(s.q[i], q[i], 1e-10) << i;
  for (int i = 0; i < m.nv; ++i) EXPECT_NEAR(s.v[i], v[i], 1e-9) << i;
  for (double x : s.impulse) EXPECT_EQ(x, 0.0);
  for (const auto& f : ws.body_force) EXPECT_EQ(f.z, 0.0);
}

// the actuation stage is the DC motor with the per-env gains of Params, or the raw torque
TEST(Step, ActuationStage) {
  const sim::Model m = robot::load_anymal_d();
  sim::SimParams sp;
  const sim::ContactLayout lay(m, sp.contact);
  sim::Params<double> p;
  p.kp = 300.0, p.kd = 5.0;
  sim::State<double> s(m, lay);
  sim::StepWorkspace<double> ws(m, lay);
  airborne(m, s);
  std::vector<double> target(m.njnt);
  for (int j = 0; j < m.njnt; ++j) target[j] = s.q[7 + j] + 0.1 * (j - 6);
  sim::stage_actuation(m, sp, p, s, ws, sim::Drive::JointTarget, target.data());
  for (int i = 0; i < 6; ++i) EXPECT_EQ(ws.tau[i], 0.0);
  for (int j = 0; j < m.njnt; ++j) {
    const double expect = sim::dc_motor_torque(sim::DcMotorParams{300.0, 5.0}, target[j], s.q[7 + j], s.v[6 + j]);
    EXPECT_DOUBLE_EQ(ws.tau[6 + j], expect) << j;
  }
  EXPECT_EQ(ws.tau[6], -80.0);  // 300 * -0.6 clipped to the effort limit
  sim::stage_actuation(m, sp, p, s, ws, sim::Drive::JointTorque, target.data());
  for (int j = 0; j < m.njnt; ++j) EXPECT_EQ(ws.tau[6 + j], target[j]);
}

// the added base mass is a point mass at the base CoM: M's base block gains dm, the base CoM stays
TEST(Step, AddedBaseMass) {
  const sim::Model m = robot::load_anymal_d();
  sim::SimParams sp;
  const sim::ContactLayout lay(m, sp.contact);
  sim::Params<double> p;
  sim::State<double> s(m, lay);
  sim::StepWorkspace<double> ws(m, lay);
  airborne(m, s);
  sim::stage_kinematics(m, sp, p, s, ws);
  sim::crba(m, ws.dyn, s.q.data(), ws.M.data());
  const std::vector<double> M0 = ws.M;
  p.added_base_mass = 4.5;
  sim::stage_kinematics(m, sp, p, s, ws);
  sim::crba(m, ws.dyn, s.q.data(), ws.M.data());
  EXPECT_NEAR(M0[0], m.total_mass(), 1e-9);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ws.M[i * m.nv + i], m.total_mass() + 4.5, 1e-9);
  // rows of the joints do not see a mass on the base; the base's rotational block does
  for (int i = 6; i < m.nv; ++i)
    for (int j = 6; j < m.nv; ++j) EXPECT_NEAR(ws.M[i * m.nv + j], M0[i * m.nv + j], 1e-12);
  // the Model's own base inertia is untouched and the next Params restore it
  EXPECT_NEAR(ws.base_inertia.m, m.body_mass[0], 1e-12);
  p.added_base_mass = 0.0;
  sim::stage_kinematics(m, sp, p, s, ws);
  sim::crba(m, ws.dyn, s.q.data(), ws.M.data());
  for (size_t i = 0; i < M0.size(); ++i) EXPECT_NEAR(ws.M[i], M0[i], 1e-12);
}

// SimParams' gravity drives the step (the free-fall acceleration of the whole robot)
TEST(Step, GravityFromSimParams) {
  const sim::Model m = robot::load_anymal_d();
  sim::SimParams sp;
  sp.gravity = {0.0, 0.0, -1.62};
  const sim::ContactLayout lay(m, sp.contact);
  sim::Params<double> p;
  sim::State<double> s(m, lay);
  sim::StepWorkspace<double> ws(m, lay);
  airborne(m, s);
  for (int i = 0; i < m.nv; ++i) s.v[i] = 0.0;
  std::vector<double> u(m.njnt, 0.0);
  sim::step_given_contacts(m, sp, p, s, ws, sim::Drive::JointTorque, u.data());
  EXPECT_NEAR(s.v[2], -1.62 * sp.dt, 1e-12);
}

// no heap allocation inside a step (double and float)
TEST(Step, NoAllocationInTheStep) {
  const sim::Model m = robot::load_anymal_d();
  sim::SimParams sp;
  const sim::ContactLayout lay(m, sp.contact);
  sim::Params<double> p;
  sim::State<double> s(m, lay);
  sim::StepWorkspace<double> ws(m, lay);
  sim::Params<float> pf;
  sim::State<float> sf(m, lay);
  sim::StepWorkspace<float> wsf(m, lay);
  airborne(m, s);
  airborne(m, sf);
  std::vector<double> u = robot::anymal_d_default_joint_angles(m);
  std::vector<float> uf(u.begin(), u.end());
  allocations = 0;
  counting = true;
  for (int k = 0; k < 3; ++k) {
    sim::step_given_contacts(m, sp, p, s, ws, sim::Drive::JointTarget, u.data());
    sim::step_given_contacts(m, sp, pf, sf, wsf, sim::Drive::JointTarget, uf.data());
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
}
