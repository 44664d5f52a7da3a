// Physics checks of the whole step: ANYmal D standing and dropped on flat ground under the DC motor,
// a box on an incline (Coulomb's threshold and the sliding acceleration), float vs double, a robot on
// its back. Contacts come from terrain detection (sim::step with sim/collision.h on a heightfield)
// or, to check the solver apart from detection, from tests/sim/plane_contacts.h (an exact plane).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "sim/step.h"
#include "terrain/generators.h"
#include "tests/sim/plane_contacts.h"

namespace {

// one env on a heightfield (sim::step with detection) or, without one, on a plane (plane_contacts,
// then the step's other stages)
template <class S>
struct World {
  const sim::Model& m;
  sim::SimParams sp;
  sim::ContactLayout lay;
  sim::Params<S> p;
  sim::State<S> s;
  sim::StepWorkspace<S> ws;
  sim::test::Plane plane;
  const sim::Heightfield* hf = nullptr;
  std::unique_ptr<sim::CollisionWorkspace> cws;
  World(const sim::Model& model, const sim::Heightfield* field = nullptr, const sim::SimParams& params = {})
      : m(model), sp(params), lay(model, params.contact), s(model, lay), ws(model, lay), hf(field) {
    if (hf) cws = std::make_unique<sim::CollisionWorkspace>(m, lay, sp.contact, hf->res());
  }
  void step(sim::Drive drive, const S* u) {
    if (hf) {
      sim::step(m, sp, lay, *hf, p, s, ws, *cws, drive, u);
      return;
    }
    sim::stage_kinematics(m, sp, p, s, ws);
    sim::test::plane_contacts(m, lay, sp.contact.margin, ws.dyn.kin, plane, ws.contacts.data());
    sim::step_given_contacts(m, sp, p, s, ws, drive, u);
  }
  // deepest penetration of the foot (sphere) slots at the current contacts, m
  double max_foot_depth() const {
    double d = 0.0;
    for (int k = 0; k < lay.sphere_slots; ++k)
      if (ws.contacts[k].active) d = std::max(d, double(ws.contacts[k].depth));
    return d;
  }
  double normal_force_sum() const {
    double f = 0.0;
    for (int k = 0; k < lay.nslot; ++k) f += double(ws.normal_force[k]);
    return f;
  }
  // the vertical component of all contact forces (on sloped ground normals tilt)
  double vertical_force_sum() const {
    double f = 0.0;
    for (int k = 0; k < lay.nslot; ++k) f += double(ws.slot_force[k].z);
    return f;
  }
};

// a flat field z = 0 and a plane field z = x tan(theta) (exactly planar triangles), 8 m x 8 m
sim::Heightfield flat_field() {
  terrain::GeneratorParams gp;
  gp.half_size = 4.0;
  return terrain::flat_field(gp);
}
sim::Heightfield incline_field(double theta) {
  const int n = 81;
  const double res = 0.1, o = -4.0;
  std::vector<float> h(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) h[j * n + i] = float((o + i * res) * std::tan(theta));
  return sim::Heightfield(n, n, res, o, o, h);
}

// base height at which the default pose's feet touch z = 0
double standing_height(const sim::Model& m) {
  std::vector<double> q(m.nq, 0.0);
  q[3] = 1.0;
  const std::vector<double> qj = robot::anymal_d_default_joint_angles(m);
  for (int j = 0; j < m.njnt; ++j) q[7 + j] = qj[j];
  const auto X = sim::body_poses(m, q);
  double low = 1e9;
  for (int g : robot::anymal_d_foot_geoms(m)) {
    const auto& x = X[m.geom_body[g]];
    const sim::Vec3<double> c = sim::transform_point(x, {m.geom_pos[g][0], m.geom_pos[g][1], m.geom_pos[g][2]});
    low = std::min(low, c.z - m.geom_size[g][0]);
  }
  return -low;
}

template <class S>
void default_pose(const sim::Model& m, sim::State<S>& s, double height) {
  std::fill(s.q.begin(), s.q.end(), S(0));
  std::fill(s.v.begin(), s.v.end(), S(0));
  s.q[2] = S(height);
  s.q[3] = S(1);
  const std::vector<double> qj = robot::anymal_d_default_joint_angles(m);
  for (int j = 0; j < m.njnt; ++j) s.q[7 + j] = S(qj[j]);
}

// a free box (floating base only, one box geom), full size sx x sy x sz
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

// the box resting on the incline z = x tan(theta) for `seconds`; returns the displacement along the
// downhill direction (m) and the downhill velocity at the end and at half time
struct Slide {
  double distance, v_half, v_end, t_half, t_end;
};
Slide slide(double theta, double mu, double seconds, bool on_field) {
  static const sim::Model m = box_model(2.0, 0.3, 0.2, 0.1);
  const sim::Heightfield hf = incline_field(theta);
  World<double> w(m, on_field ? &hf : nullptr);
  w.plane = sim::test::incline(theta);
  w.p.mu = mu;
  // bottom face on the plane, box axes aligned with it (rotation about y by -theta)
  w.s.q[2] = 0.05 / std::cos(theta);
  w.s.q[3] = std::cos(-theta / 2), w.s.q[5] = std::sin(-theta / 2);
  const sim::Vec3<double> down{-std::cos(theta), 0.0, -std::sin(theta)};
  const int n = int(std::lround(seconds / w.sp.dt));
  Slide r{};
  for (int k = 1; k <= n; ++k) {
    w.step(sim::Drive::JointTorque, nullptr);
    if (k == n / 2) r.v_half = w.s.v[0] * down.x + w.s.v[2] * down.z, r.t_half = k * w.sp.dt;
  }
  r.v_end = w.s.v[0] * down.x + w.s.v[2] * down.z;
  r.t_end = n * w.sp.dt;
  r.distance = w.s.q[0] * down.x + (w.s.q[2] - 0.05 / std::cos(theta)) * down.z;
  return r;
}

}  // namespace

// ANYmal D on flat ground under the DC motor (kp 80, kd 2) at the default pose: once settled the
// normal forces carry m g within 1% and no foot sinks 1 cm; with +5 kg on the base they carry (m + 5) g
TEST(Physics, AnymalStandsOnFlatGround) {
  const sim::Model m = robot::load_anymal_d();
  const std::vector<double> target = robot::anymal_d_default_joint_angles(m);
  const sim::Heightfield hf = flat_field();
  for (double added : {0.0, 5.0}) {
    World<double> w(m, &hf);
    w.p.kp = robot::anymal_d_kp, w.p.kd = robot::anymal_d_kd;
    w.p.added_base_mass = added;
    default_pose(m, w.s, standing_height(m));
    double deepest = 0.0;
    for (int k = 0; k < 600; ++k) {  // 3 s
      w.step(sim::Drive::JointTarget, target.data());
      deepest = std::max(deepest, w.max_foot_depth());
    }
    const double mg = (m.total_mass() + added) * 9.81;
    EXPECT_NEAR(w.normal_force_sum() / mg, 1.0, 0.01) << "added " << added;
    EXPECT_LT(deepest, 0.01);
    // the feet carry it all (4 foot slots active, no body contact)
    for (size_t k = 0; k < w.lay.sphere_geoms.size(); ++k)
      EXPECT_TRUE(w.ws.contacts[w.lay.sphere_slot(int(k))].active) << k;
    for (int k = w.lay.sphere_slots; k < w.lay.nslot; ++k) EXPECT_EQ(w.ws.normal_force[k], 0.0);
    // at rest: small base velocity, base well above the ground
    EXPECT_LT(std::abs(w.s.v[2]), 1e-3);
    EXPECT_GT(w.s.q[2], 0.3);
    // the per-body force of the shanks (which own the feet) sums to the normal load
    double fz = 0.0;
    for (const auto& f : w.ws.body_force) fz += f.z;
    EXPECT_NEAR(fz, w.normal_force_sum(), 1e-6 * mg);
    std::printf("[ measure ] added %.1f kg: sum Fn / m g = %.5f, base height %.4f m, deepest foot %.5f m\n",
                added, w.normal_force_sum() / mg, w.s.q[2], deepest);
  }
}

// dropped from 0.3 m above the standing height: no foot ever 1 cm deep
TEST(Physics, AnymalDropNeverSinks) {
  const sim::Model m = robot::load_anymal_d();
  const std::vector<double> target = robot::anymal_d_default_joint_angles(m);
  const sim::Heightfield hf = flat_field();
  World<double> w(m, &hf);
  default_pose(m, w.s, standing_height(m) + 0.3);
  double deepest = 0.0;
  bool landed = false;
  for (int k = 0; k < 800; ++k) {  // 4 s: it bounces on its kp 80 legs, then settles
    w.step(sim::Drive::JointTarget, target.data());
    deepest = std::max(deepest, w.max_foot_depth());
    landed = landed || w.normal_force_sum() > 0.0;
  }
  EXPECT_TRUE(landed);
  EXPECT_LT(deepest, 0.01);
  const double mg = m.total_mass() * 9.81;
  EXPECT_NEAR(w.normal_force_sum() / mg, 1.0, 0.01);
  std::printf("[ measure ] drop 0.3 m: deepest foot %.5f m, final sum Fn / m g = %.4f\n", deepest,
              w.normal_force_sum() / mg);
}

// float and double agree on the standing robot
TEST(Physics, FloatAgreesWithDouble) {
  const sim::Model m = robot::load_anymal_d();
  const std::vector<double> target = robot::anymal_d_default_joint_angles(m);
  const std::vector<float> target_f(target.begin(), target.end());
  const sim::Heightfield hf = flat_field();
  World<double> wd(m, &hf);
  World<float> wf(m, &hf);
  default_pose(m, wd.s, standing_height(m) + 0.02);
  default_pose(m, wf.s, standing_height(m) + 0.02);
  double max_dz = 0.0, max_dq = 0.0;
  for (int k = 0; k < 300; ++k) {
    wd.step(sim::Drive::JointTarget, target.data());
    wf.step(sim::Drive::JointTarget, target_f.data());
    max_dz = std::max(max_dz, std::abs(wd.s.q[2] - double(wf.s.q[2])));
    for (int j = 0; j < m.njnt; ++j) max_dq = std::max(max_dq, std::abs(wd.s.q[7 + j] - double(wf.s.q[7 + j])));
  }
  EXPECT_LT(max_dz, 1e-3);
  EXPECT_LT(max_dq, 1e-2);
  EXPECT_NEAR(wf.normal_force_sum(), wd.normal_force_sum(), 0.01 * m.total_mass() * 9.81);
  std::printf("[ measure ] float vs double over 1.5 s: max |dz| %.2e m, max |dq_joint| %.2e rad\n", max_dz, max_dq);
}

// upside down on the ground (base box and leg cylinders in contact): finite, and it comes to rest
TEST(Physics, RobotOnItsBackStaysFinite) {
  const sim::Model m = robot::load_anymal_d();
  const std::vector<double> target = robot::anymal_d_default_joint_angles(m);
  const sim::Heightfield hf = flat_field();
  World<double> w(m, &hf);
  default_pose(m, w.s, 0.6);
  w.s.q[3] = 0.0, w.s.q[4] = 1.0;  // 180 degrees about x, dropped from 0.6 m
  for (int k = 0; k < 400; ++k) {
    w.step(sim::Drive::JointTarget, target.data());
    for (double x : w.s.q) ASSERT_TRUE(std::isfinite(x)) << "step " << k;
    for (double x : w.s.v) ASSERT_TRUE(std::isfinite(x)) << "step " << k;
  }
  // it lies on its back: the base carries load and is near the ground, nothing deep
  EXPECT_GT(w.ws.body_force[0].z, 0.0);
  EXPECT_LT(w.s.q[2], 0.4);
  EXPECT_LT(std::abs(w.s.v[2]), 0.05);
  for (int k = 0; k < w.lay.nslot; ++k)
    if (w.ws.contacts[k].active) EXPECT_LT(w.ws.contacts[k].depth, 0.01) << k;
}

// Coulomb on an incline: the box sticks below atan(mu) and slides above it (threshold within 1 degree);
// sliding, it accelerates at g (sin t - mu cos t) within 2%
TEST(Physics, BoxOnInclineThresholdAndSlide) {
  const double mu = 0.5, deg = M_PI / 180.0, crit = std::atan(mu);
  // on the exact plane (the solver alone) and on a sloped heightfield (with detection)
  for (bool field : {false, true}) {
    const char* what = field ? "heightfield" : "plane";
    // sticks 1 degree below (on the field, detection's contact points leave a creep of ~0.2 mm/s),
    // slides 1 degree above
    EXPECT_LT(std::abs(slide(crit - deg, mu, 1.0, field).distance), field ? 1e-3 : 1e-4) << what;
    EXPECT_GT(slide(crit + deg, mu, 1.0, field).distance, 0.01) << what;
    // the threshold by bisection on "moved more than 1 mm in 1 s"
    double lo = crit - 3 * deg, hi = crit + 3 * deg;
    for (int i = 0; i < 8; ++i) {
      const double mid = 0.5 * (lo + hi);
      (slide(mid, mu, 1.0, field).distance > 1e-3 ? hi : lo) = mid;
    }
    const double measured = 0.5 * (lo + hi);
    EXPECT_NEAR(measured / deg, crit / deg, 1.0) << what;
    // the sliding acceleration from the velocity between half time and the end
    double worst = 0.0;
    for (double t_deg : {35.0, 45.0}) {
      const double t = t_deg * deg;
      const Slide r = slide(t, mu, 1.0, field);
      const double a = (r.v_end - r.v_half) / (r.t_end - r.t_half);
      const double expect = 9.81 * (std::sin(t) - mu * std::cos(t));
      EXPECT_NEAR(a / expect, 1.0, 0.02) << what << " " << t_deg;
      worst = std::max(worst, std::abs(a / expect - 1.0));
    }
    std::printf("[ measure ] incline (%s) mu %.2f: threshold %.3f deg (atan(mu) %.3f), slide accel error %.3f%%\n",
                what, mu, measured / deg, crit / deg, 100 * worst);
  }
}

// standing on rough ground (random uniform heights up to 0.10 m, SPEC §3 level 3): the feet carry
// m g within 1% once settled, none sinks 1 cm
TEST(Physics, AnymalStandsOnRoughGround) {
  const sim::Model m = robot::load_anymal_d();
  const std::vector<double> target = robot::anymal_d_default_joint_angles(m);
  terrain::GeneratorParams gp;
  gp.half_size = 4.0;
  std::mt19937_64 rng(3);
  const sim::Heightfield hf = terrain::random_uniform_field(gp, 0.10, rng);
  World<double> w(m, &hf);
  default_pose(m, w.s, standing_height(m) + 0.12);
  double deepest = 0.0;
  for (int k = 0; k < 800; ++k) {
    w.step(sim::Drive::JointTarget, target.data());
    deepest = std::max(deepest, w.max_foot_depth());
  }
  const double mg = m.total_mass() * 9.81;
  EXPECT_NEAR(w.vertical_force_sum() / mg, 1.0, 0.01);
  EXPECT_LT(deepest, 0.01);
  EXPECT_LT(std::abs(w.s.v[2]), 1e-2);
  std::printf("[ measure ] rough 0.10 m: sum Fz / m g = %.4f, deepest foot %.5f m\n", w.vertical_force_sum() / mg,
              deepest);
}

// a box thrown sideways on flat ground, yawed 30 degrees against its velocity: friction decelerates
// it at mu g exactly against the velocity (isotropic cone, maximal dissipation), then it stops
TEST(Physics, BoxSlidesToRestAlongItsVelocity) {
  const sim::Model m = box_model(2.0, 0.3, 0.2, 0.1);
  World<double> w(m);
  w.p.mu = 0.5;
  w.s.q[2] = 0.05;
  w.s.q[3] = std::cos(M_PI / 12), w.s.q[6] = std::sin(M_PI / 12);
  w.s.v[0] = 2.0, w.s.v[1] = 1.0;
  const double v0 = std::hypot(2.0, 1.0), dir0 = std::atan2(1.0, 2.0);
  for (int k = 0; k < 40; ++k) w.step(sim::Drive::JointTorque, nullptr);  // 0.2 s
  const double speed = std::hypot(w.s.v[0], w.s.v[1]);
  EXPECT_NEAR(speed, v0 - 0.5 * 9.81 * 0.2, 0.02 * (0.5 * 9.81 * 0.2));
  EXPECT_NEAR(std::atan2(w.s.v[1], w.s.v[0]), dir0, M_PI / 180);
  for (int k = 0; k < 200; ++k) w.step(sim::Drive::JointTorque, nullptr);  // 1 s more: at rest
  EXPECT_LT(std::hypot(w.s.v[0], w.s.v[1]), 1e-6);
  // stopping distance v0^2 / (2 mu g)
  EXPECT_NEAR(std::hypot(w.s.q[0], w.s.q[1]), v0 * v0 / (2 * 0.5 * 9.81), 0.01);
}
