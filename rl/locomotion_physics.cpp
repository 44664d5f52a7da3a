// The scalar float path per env behind rl::Physics (see the header: the engine replaces this file).
#include "rl/locomotion_physics.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/state.h"
#include "sim/step.h"

namespace rl {

struct PhysicsImpl {
  const sim::Model* m;
  LocomotionConfig cfg;
  sim::SimParams sp;
  sim::ContactLayout layout;
  int n;
  std::vector<sim::State<float>> state;
  std::vector<sim::Params<float>> prm;
  std::vector<Physics::EnvParams> eprm;
  std::vector<const sim::Heightfield*> fields;
  std::vector<sim::StepWorkspace<float>> ws;       // per thread
  std::vector<sim::CollisionWorkspace> cws;        // per thread
  std::vector<double> qd, vd, tau;                 // n x nq, n x nv, n x 12 (double copies)
  std::array<int, 4> foot_slot{};                  // sphere slot of LF, RF, LH, RH
  std::vector<char> leg_body;                      // per body: 1 for thighs and shanks
  double res = 0.0;

  PhysicsImpl(const sim::Model& model, const LocomotionConfig& c, int num_envs, int threads)
      : m(&model), cfg(c), layout(model, sim::ContactParams{}), n(num_envs) {
    sp.dt = c.physics_dt;
    sim::check_sim_params(sp);
    const int nt = std::max(1, threads);
    state.reserve(n);
    for (int e = 0; e < n; ++e) state.emplace_back(model, layout);
    prm.resize(n);
    eprm.resize(n);
    fields.assign(n, nullptr);
    for (int t = 0; t < nt; ++t) ws.emplace_back(model, layout);
    qd.assign(size_t(n) * model.nq, 0.0);
    vd.assign(size_t(n) * model.nv, 0.0);
    tau.assign(size_t(n) * 12, 0.0);
    // the feet: the sphere slot of each leg's foot geom
    const std::array<int, 4> feet = robot::anymal_d_foot_geoms(model);
    for (int f = 0; f < 4; ++f) {
      foot_slot[f] = -1;
      for (size_t k = 0; k < layout.sphere_geoms.size(); ++k)
        if (layout.sphere_geoms[k] == feet[f]) foot_slot[f] = int(k);
      if (foot_slot[f] < 0) throw std::invalid_argument("rl::Physics: foot geom " + model.geom_name[feet[f]] + " has no sphere slot");
    }
    leg_body.assign(model.nbody, 0);
    for (int b = 0; b < model.nbody; ++b) {
      const std::string& name = model.body_name[b];
      leg_body[b] = name.find("THIGH") != std::string::npos || name.find("SHANK") != std::string::npos;
    }
  }


  void mirror(int e) {
    const sim::State<float>& s = state[e];
    for (int i = 0; i < m->nq; ++i) qd[size_t(e) * m->nq + i] = s.q[i];
    for (int i = 0; i < m->nv; ++i) vd[size_t(e) * m->nv + i] = s.v[i];
  }
};

Physics::Physics(const sim::Model& m, const LocomotionConfig& c, int num_envs, int num_threads)
    : impl_(std::make_unique<PhysicsImpl>(m, c, num_envs, num_threads)) {
  if (m.njnt != 12) throw std::invalid_argument("rl::Physics: the model has " + std::to_string(m.njnt) + " joints, not 12");
}
Physics::~Physics() = default;

void Physics::prepare(double field_res) {
  PhysicsImpl& I = *impl_;
  I.cws.clear();
  for (size_t t = 0; t < I.ws.size(); ++t) I.cws.emplace_back(*I.m, I.layout, I.sp.contact, field_res);
  I.res = field_res;
}

Physics::EnvParams& Physics::params(int e) { return impl_->eprm.at(e); }

void Physics::reset(int e, double x, double y, double z, double yaw, const double* q_joint, const sim::Heightfield* hf) {
  PhysicsImpl& I = *impl_;
  // one resolution for every field: the collision scratch is sized for it (prepare)
  if (hf->res() != I.res)
    throw std::invalid_argument("rl::Physics: a field of resolution " + std::to_string(hf->res()) +
                                " m, the collision scratch was prepared for " + std::to_string(I.res));
  sim::State<float>& s = I.state[e];
  std::fill(s.q.begin(), s.q.end(), 0.0f);
  std::fill(s.v.begin(), s.v.end(), 0.0f);
  std::fill(s.impulse.begin(), s.impulse.end(), 0.0f);
  s.q[0] = float(x), s.q[1] = float(y), s.q[2] = float(z);
  s.q[3] = float(std::cos(0.5 * yaw)), s.q[6] = float(std::sin(0.5 * yaw));
  for (int j = 0; j < 12; ++j) s.q[7 + j] = float(q_joint[j]);
  I.fields[e] = hf;
  sim::Params<float>& p = I.prm[e];
  p.mu = I.eprm[e].mu;
  p.added_base_mass = I.eprm[e].added_base_mass;
  p.kp = float(I.cfg.kp);
  p.kd = float(I.cfg.kd);
  std::fill(I.tau.begin() + size_t(e) * 12, I.tau.begin() + size_t(e + 1) * 12, 0.0);
  I.mirror(e);
}

ContactSummary Physics::substep(int t, int e, const double* target) {
  PhysicsImpl& I = *impl_;
  const sim::Model& m = *I.m;
  sim::State<float>& s = I.state[e];
  sim::StepWorkspace<float>& ws = I.ws[t];
  float u[12];
  for (int j = 0; j < 12; ++j) u[j] = float(target[j]);
  // kinematics for detection, detection, then the remaining stages
  sim::stage_kinematics(m, I.sp, I.prm[e], s, ws);
  sim::detect_contacts(m, I.layout, I.sp.contact, I.cws[t], ws.dyn.kin, *I.fields[e], ws.contacts.data());
  sim::step_given_contacts(m, I.sp, I.prm[e], s, ws, sim::Drive::JointTarget, u);
  for (int j = 0; j < 12; ++j) I.tau[size_t(e) * 12 + j] = ws.tau[6 + j];
  I.mirror(e);
  // contact summary: base force, foot contacts, thigh/shank bodies touched by non-foot slots
  ContactSummary cs;
  auto norm = [](const sim::Vec3<float>& f) { return std::sqrt(double(f.x) * f.x + double(f.y) * f.y + double(f.z) * f.z); };
  for (int f = 0; f < 4; ++f) cs.foot_contact[f] = norm(ws.slot_force[I.foot_slot[f]]) > I.cfg.foot_contact_threshold;
  bool touched[64] = {};
  const int nsphere = int(I.layout.sphere_geoms.size());
  for (int k = 0; k < I.layout.nslot; ++k) {
    const int b = ws.contacts[k].body;
    if (b < 0) continue;
    const double f = norm(ws.slot_force[k]);
    if (b == 0) cs.base_force = std::max(cs.base_force, f);
    const bool foot = k < nsphere && (k == I.foot_slot[0] || k == I.foot_slot[1] || k == I.foot_slot[2] || k == I.foot_slot[3]);
    if (!foot && b < 64 && I.leg_body[b] && f > I.cfg.collision_threshold) touched[b] = true;
  }
  for (int b = 0; b < std::min(m.nbody, 64); ++b) cs.collisions += touched[b];
  return cs;
}

const double* Physics::q(int e) const { return impl_->qd.data() + size_t(e) * impl_->m->nq; }
const double* Physics::v(int e) const { return impl_->vd.data() + size_t(e) * impl_->m->nv; }
const double* Physics::joint_torque(int e) const { return impl_->tau.data() + size_t(e) * 12; }
const sim::Heightfield* Physics::field(int e) const { return impl_->fields.at(e); }

void Physics::add_base_velocity(int e, double dvx, double dvy) {
  sim::State<float>& s = impl_->state[e];
  s.v[0] = float(s.v[0] + dvx);
  s.v[1] = float(s.v[1] + dvy);
  impl_->mirror(e);
}

void Physics::set_base_velocity(int e, const std::array<double, 3>& v) {
  sim::State<float>& s = impl_->state.at(e);
  for (int i = 0; i < 3; ++i) s.v[i] = float(v[i]);
  impl_->mirror(e);
}

void Physics::set_base_position(int e, const std::array<double, 3>& p) {
  sim::State<float>& s = impl_->state.at(e);
  for (int i = 0; i < 3; ++i) s.q[i] = float(p[i]);
  impl_->mirror(e);
}

void Physics::save(std::string& out) const {
  const PhysicsImpl& I = *impl_;
  auto put = [&](const void* p, size_t bytes) { out.append(static_cast<const char*>(p), bytes); };
  for (int e = 0; e < I.n; ++e) {
    const sim::State<float>& s = I.state[e];
    put(s.q.data(), s.q.size() * sizeof(float));
    put(s.v.data(), s.v.size() * sizeof(float));
    put(s.impulse.data(), s.impulse.size() * sizeof(float));
    put(&I.eprm[e], sizeof(Physics::EnvParams));
    put(I.tau.data() + size_t(e) * 12, 12 * sizeof(double));
  }
}

void Physics::load(const std::string& blob, size_t& at, const std::vector<const sim::Heightfield*>& fields) {
  PhysicsImpl& I = *impl_;
  auto get = [&](void* p, size_t bytes) {
    if (at + bytes > blob.size()) throw std::runtime_error("locomotion state: truncated physics section");
    std::memcpy(p, blob.data() + at, bytes);
    at += bytes;
  };
  for (int e = 0; e < I.n; ++e) {
    sim::State<float>& s = I.state[e];
    get(s.q.data(), s.q.size() * sizeof(float));
    get(s.v.data(), s.v.size() * sizeof(float));
    get(s.impulse.data(), s.impulse.size() * sizeof(float));
    get(&I.eprm[e], sizeof(Physics::EnvParams));
    get(I.tau.data() + size_t(e) * 12, 12 * sizeof(double));
    for (size_t i = 0; i < s.q.size(); ++i)
      if (!std::isfinite(s.q[i])) throw std::runtime_error("locomotion state: env " + std::to_string(e) + " has a non-finite q");
    if (fields[e]->res() != I.res) throw std::runtime_error("locomotion state: a field of another resolution");
    I.fields[e] = fields[e];
    sim::Params<float>& p = I.prm[e];
    p.mu = I.eprm[e].mu;
    p.added_base_mass = I.eprm[e].added_base_mass;
    p.kp = float(I.cfg.kp);
    p.kd = float(I.cfg.kd);
    I.mirror(e);
  }
}

}  // namespace rl
