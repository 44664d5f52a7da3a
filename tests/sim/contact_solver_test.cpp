#include "sim/contact_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot/urdf.h"
#include "sim/integrate.h"
#include "sim/step.h"
#include "tests/sim/plane_contacts.h"

namespace {

// a free-floating box (one body, one box geom) of mass `mass` and full size sx, sy, sz
sim::Model box_model(double mass, double sx, double sy, double sz) {
  const double ixx = mass * (sy * sy + sz * sz) / 12, iyy = mass * (sx * sx + sz * sz) / 12,
               izz = mass * (sx * sx + sy * sy) / 12;
  const std::string xml = "<robot name='box'><link name='box'><inertial><origin xyz='0 0 0'/><mass value='" +
                          std::to_string(mass) + "'/><inertia ixx='" + std::to_string(ixx) + "' iyy='" +
                          std::to_string(iyy) + "' izz='" + std::to_string(izz) +
                          "' ixy='0' ixz='0' iyz='0'/></inertial><collision><geometry><box size='" +
                          std::to_string(sx) + " " + std::to_string(sy) + " " + std::to_string(sz) +
                          "'/></geometry></collision></link></robot>";
  return robot::load_urdf_string(xml, "box.urdf");
}

// set up the step up to the solve: actuation (none), kinematics, mass, bias
template <class S>
void prepare(const sim::Model& m, const sim::SimParams& sp, const sim::Params<S>& p, sim::State<S>& s,
             sim::StepWorkspace<S>& ws) {
  std::vector<S> u(m.njnt, S(0));
  sim::stage_actuation(m, sp, p, s, ws, sim::Drive::JointTorque, u.data());
  sim::stage_kinematics(m, sp, p, s, ws);
  sim::stage_mass(m, s, ws);
  sim::stage_bias(m, sp, s, ws);
}

// one slot, the contact point right below the CoM of a box falling at 1 m/s onto z = 0
struct PointContact : ::testing::Test {
  sim::Model m = box_model(2.0, 0.2, 0.2, 0.2);
  sim::SimParams sp;
  sim::ContactLayout lay{m, [] {
                           sim::ContactParams c;
                           c.body_slots = 1;
                           return c;
                         }()};
  sim::Params<double> p;
  sim::State<double> s{m, lay};
  sim::StepWorkspace<double> ws{m, lay};
  void SetUp() override {
    s.q[2] = 0.1;  // resting on the plane: bottom face at z = 0
    s.v[2] = -1.0;
    prepare(m, sp, p, s, ws);
    ws.contacts[0] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.0, 0, 0, true};
  }
};

}  // namespace

// the basis is orthonormal and right-handed for normals near every axis
TEST(ContactSolver, TangentBasis) {
  const sim::Vec3<double> ns[4] = {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}, {0.6, 0.0, 0.8}};
  for (const auto& n : ns) {
    sim::Vec3<double> t1, t2;
    sim::tangent_basis(n, t1, t2);
    EXPECT_NEAR(sim::dot(t1, t1), 1.0, 1e-14);
    EXPECT_NEAR(sim::dot(t2, t2), 1.0, 1e-14);
    EXPECT_NEAR(sim::dot(t1, n), 0.0, 1e-14);
    EXPECT_NEAR(sim::dot(t2, n), 0.0, 1e-14);
    sim::Vec3<double> c = sim::cross(t1, t2);
    EXPECT_NEAR(sim::dot(c, n), 1.0, 1e-14);
  }
}

// J v is the velocity of the body point at p (finite difference of the point's world position)
TEST(ContactSolver, JacobianIsThePointVelocity) {
  sim::Model m = box_model(1.0, 0.3, 0.2, 0.1);
  sim::ContactLayout lay(m);
  sim::Kinematics<double> k(m);
  std::vector<double> q = {0.1, -0.2, 0.5, 0.9, 0.1, -0.3, 0.2}, v = {0.3, -0.1, 0.2, 1.0, -2.0, 0.5};
  double nq = std::sqrt(0.81 + 0.01 + 0.09 + 0.04);
  for (int i = 3; i < 7; ++i) q[i] /= nq;
  sim::forward_kinematics(m, k, q.data());
  std::vector<sim::Contact<double>> c(lay.nslot);
  const sim::Vec3<double> p{0.2, -0.1, 0.3}, n{0.0, 0.6, 0.8};
  c[0] = {p, n, 0.0, 0, 0, true};
  std::vector<sim::Vec3<double>> t1(lay.nslot), t2(lay.nslot);
  std::vector<double> J(3 * lay.nslot * m.nv);
  sim::contact_jacobian(m, k, c.data(), lay.nslot, t1.data(), t2.data(), J.data());
  // the material point in the body frame, moved with q (+) h v
  const sim::Pose<double> X = k.X_world[0];
  const sim::Vec3<double> local = sim::mul_t(X.R, p - X.p);
  const double h = 1e-7;
  std::vector<double> q2 = q;
  sim::integrate_position(m, q2.data(), v.data(), h);
  sim::forward_kinematics(m, k, q2.data());
  const sim::Vec3<double> pv = (1.0 / h) * (sim::transform_point(k.X_world[0], local) - p);
  const sim::Vec3<double> dirs[3] = {n, t1[0], t2[0]};
  for (int r = 0; r < 3; ++r) {
    double jv = 0.0;
    for (int i = 0; i < m.nv; ++i) jv += J[r * m.nv + i] * v[i];
    EXPECT_NEAR(jv, sim::dot(dirs[r], pv), 1e-5) << r;
  }
  // the other slots are inactive: zero rows
  for (size_t i = 3 * m.nv; i < J.size(); ++i) EXPECT_EQ(J[i], 0.0);
}

// a single point contact: the normal velocity goes to zero, the impulse takes out the momentum
// m v plus gravity's m g dt; no tangential impulse
TEST_F(PointContact, ResolvesToZeroNormalVelocity) {
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  EXPECT_NEAR(s.v[2], 0.0, 1e-12);
  const double expect = 2.0 * (1.0 + 9.81 * sp.dt);
  EXPECT_NEAR(ws.lambda[0], expect, 1e-10);
  EXPECT_NEAR(ws.lambda[1], 0.0, 1e-12);
  EXPECT_NEAR(ws.lambda[2], 0.0, 1e-12);
  EXPECT_NEAR(ws.normal_force[0], expect / sp.dt, 1e-8);
  EXPECT_NEAR(ws.body_force[0].z, expect / sp.dt, 1e-8);
  EXPECT_NEAR(s.impulse[2], expect, 1e-10);
  // no spin: the contact point is below the CoM
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(s.v[i], 0.0, 1e-12);
}

// sliding fast: the friction impulse sits on the cone, mu lambda_n, against the slip
TEST_F(PointContact, FrictionClampsAtMuLambdaN) {
  s.v[0] = 3.0;
  s.v[2] = 0.0;
  p.mu = 0.4;
  prepare(m, sp, p, s, ws);
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  const double ln = ws.lambda[0];
  EXPECT_NEAR(ln, 2.0 * 9.81 * sp.dt, 1e-9);
  const sim::Vec3<double> P{s.impulse[0], s.impulse[1], s.impulse[2]};
  EXPECT_NEAR(std::hypot(P.x, P.y), 0.4 * ln, 1e-9);
  EXPECT_NEAR(P.x, -0.4 * ln, 1e-9);
  EXPECT_GT(s.v[0], 2.9);  // still sliding
}

// slow slip: inside the cone the friction stops the point (stick)
TEST_F(PointContact, StickInsideTheCone) {
  s.v[0] = 0.01;
  s.v[2] = 0.0;
  prepare(m, sp, p, s, ws);
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  // the contact point's tangential velocity is zero
  std::vector<double> w(3, 0.0);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < m.nv; ++i) w[r] += ws.J[r * m.nv + i] * s.v[i];
  EXPECT_NEAR(w[0], 0.0, 1e-9);
  EXPECT_NEAR(w[1], 0.0, 1e-9);
  EXPECT_NEAR(w[2], 0.0, 1e-9);
  EXPECT_LT(std::hypot(ws.lambda[1], ws.lambda[2]), p.mu * ws.lambda[0]);
}

// drift correction and speculative gaps set the normal velocity target
TEST_F(PointContact, BaumgarteAndSpeculativeTargets) {
  // 1.1 cm deep: target erp (depth - slop) / dt = 0.2 * 0.01 / 0.005 = 0.4 m/s
  ws.contacts[0].depth = 0.011;
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  EXPECT_NEAR(s.v[2], 0.4, 1e-9);
  // a 5 mm gap closing at 0.5 m/s: allowed (-gap / dt = -1 m/s) -> untouched
  s.v[2] = -0.5;
  prepare(m, sp, p, s, ws);
  std::fill(s.impulse.begin(), s.impulse.end(), 0.0);
  ws.contacts[0].depth = -0.005;
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  EXPECT_NEAR(s.v[2], ws.vstar[2], 1e-12);
  EXPECT_EQ(ws.lambda[0], 0.0);
  // closing at 3 m/s: the contact lets it approach at gap / dt = 1 m/s
  s.v[2] = -3.0;
  prepare(m, sp, p, s, ws);
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  EXPECT_NEAR(s.v[2], -1.0, 1e-9);
  // an inactive slot does nothing
  s.v[2] = -3.0;
  prepare(m, sp, p, s, ws);
  ws.contacts[0].active = false;
  sim::solve_contacts(m, sp.solver, sp.dt, p, s, ws);
  EXPECT_EQ(s.v[2], ws.vstar[2]);
  EXPECT_EQ(ws.normal_force[0], 0.0);
  for (double x : s.impulse) EXPECT_EQ(x, 0.0);
}

// warm start: starting from the converged impulses, one sweep changes (almost) nothing, while a cold
// start is far from the solution after one sweep; a tilted box on 4 corners, sticking
TEST(ContactSolver, WarmStartConvergesFaster) {
  sim::Model m = box_model(3.0, 0.4, 0.3, 0.2);
  sim::SimParams sp;
  sim::ContactLayout lay(m, sp.contact);
  sim::Params<double> p;
  sim::State<double> s(m, lay);
  sim::StepWorkspace<double> ws(m, lay);
  const double th = 0.2;
  s.q[2] = 0.1 / std::cos(th) - 0.0005;  // slightly penetrating the incline
  s.q[3] = std::cos(-th / 2), s.q[5] = std::sin(-th / 2);
  s.v[0] = 0.02, s.v[1] = -0.01, s.v[2] = -0.05;
  prepare(m, sp, p, s, ws);
  sim::test::plane_contacts(m, lay, sp.contact.margin, ws.dyn.kin, sim::test::incline(th), ws.contacts.data());
  int active = 0;
  for (const auto& c : ws.contacts) active += c.active;
  ASSERT_EQ(active, 4);
  // the converged solution (many sweeps)
  sim::contact_jacobian(m, ws.dyn.kin, ws.contacts.data(), ws.nslot, ws.t1.data(), ws.t2.data(), ws.J.data());
  sim::delassus(m, ws.dyn, ws.M.data(), ws.contacts.data(), ws.nslot, ws.J.data(), ws.MinvJt.data(), ws.A.data());
  for (int r = 0; r < ws.nrow; ++r) {
    ws.b[r] = 0.0;
    for (int i = 0; i < m.nv; ++i) ws.b[r] += ws.J[r * m.nv + i] * ws.vstar[i];
  }
  for (int k = 0; k < ws.nslot; ++k) ws.target[k] = 0.0;
  std::vector<double> conv(ws.nrow, 0.0);
  double res = sim::pgs(ws.contacts.data(), ws.nslot, ws.A.data(), ws.b.data(), ws.target.data(), p.mu, 500,
                        conv.data());
  EXPECT_LT(res, 1e-10);
  // the normal impulses hold the box: their sum along the incline normal ~ m g cos(th) dt + m v_n
  double sum = 0.0;
  for (int k = 0; k < ws.nslot; ++k) sum += conv[3 * k];
  EXPECT_GT(sum, 3.0 * 9.81 * std::cos(th) * sp.dt);
  auto error = [&](const std::vector<double>& l) {
    double e = 0.0;
    for (int r = 0; r < ws.nrow; ++r) e += (l[r] - conv[r]) * (l[r] - conv[r]);
    return std::sqrt(e);
  };
  std::vector<double> cold(ws.nrow, 0.0), warm = conv;
  double res_cold = sim::pgs(ws.contacts.data(), ws.nslot, ws.A.data(), ws.b.data(), ws.target.data(), p.mu, 1,
                             cold.data());
  double res_warm = sim::pgs(ws.contacts.data(), ws.nslot, ws.A.data(), ws.b.data(), ws.target.data(), p.mu, 1,
                             warm.data());
  EXPECT_LT(res_warm, 1e-3 * res_cold);
  EXPECT_LT(error(warm), 1e-3 * error(cold));
  // a warm start from a perturbed solution (the previous step's) also beats the cold start
  std::vector<double> near = conv;
  for (double& x : near) x *= 1.1;
  sim::pgs(ws.contacts.data(), ws.nslot, ws.A.data(), ws.b.data(), ws.target.data(), p.mu, 1, near.data());
  EXPECT_LT(error(near), error(cold));
}

// a sliding contact whose friction lifts its point (A_nt.e > A_nn): the block of a leg sliding on a
// stair riser under random actions (A_nn 1.357, A_nt (-0.54, 1.82), mu 1). Dividing the normal step
// by A_nn alone, the normal and tangent steps undo each other (lambda_n back to 0 every other sweep);
// with the sliding diagonal the step's 30 sweeps meet Coulomb's conditions
TEST(ContactSolver, CoupledSlidingContactConverges) {
  sim::Contact<double> c;
  c.body = 0, c.geom = 0, c.active = true;
  const double A[9] = {1.357, -0.54, 1.82, -0.54, 1.5, 0.0, 1.82, 0.0, 3.5};
  const double b[3] = {-1.0, 2.0, -4.0}, target = 0.6, mu = 1.0;
  double lambda[3] = {0, 0, 0};
  sim::pgs(&c, 1, A, b, &target, mu, 30, lambda);
  double w[3];
  for (int r = 0; r < 3; ++r) w[r] = b[r] + A[3 * r] * lambda[0] + A[3 * r + 1] * lambda[1] + A[3 * r + 2] * lambda[2];
  const double lt = std::hypot(lambda[1], lambda[2]), wt = std::hypot(w[1], w[2]);
  EXPECT_GT(lambda[0], 0.1);
  EXPECT_NEAR(w[0], target, 1e-6);          // the normal row holds its target
  EXPECT_NEAR(lt, mu * lambda[0], 1e-6);    // sliding: on the cone's rim
  ASSERT_GT(wt, 0.1);
  EXPECT_NEAR((lambda[1] * w[1] + lambda[2] * w[2]) / (lt * wt), -1.0, 1e-6);  // opposing the slip
}

// float gives the double answer on the point contact
TEST(ContactSolver, FloatMatchesDouble) {
  sim::Model m = box_model(2.0, 0.2, 0.2, 0.2);
  sim::SimParams sp;
  sim::ContactParams cp;
  cp.body_slots = 1;
  sim::ContactLayout lay(m, cp);
  sim::Params<float> p;
  sim::State<float> s(m, lay);
  sim::StepWorkspace<float> ws(m, lay);
  s.q[2] = 0.1f;
  s.v[0] = 0.5f, s.v[2] = -1.0f;
  prepare(m, sp, p, s, ws);
  ws.contacts[0] = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}, 0.0f, 0, 0, true};
  sim::solve_contacts(m, sp.solver, float(sp.dt), p, s, ws);
  EXPECT_NEAR(s.v[2], 0.0f, 1e-6f);
  EXPECT_NEAR(ws.lambda[0], 2.0 * (1.0 + 9.81 * sp.dt), 1e-5);
}
