// rl::Physics on one of two steppers (LocomotionConfig::physics):
//   engine  sim::Engine: SIMD blocks of envs (one lane = one env), decimation and threads inside;
//   scalar  sim::step<float>'s stages per env over a base::ThreadPool by its fixed partition, per-part
//           scratch, per-env State, Params and outputs: the reference the engine equals bit for bit.
#include "rl/locomotion_physics.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "base/finite.h"
#include "base/sections.h"
#include "base/thread_pool.h"
#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/engine.h"
#include "sim/state.h"
#include "sim/step.h"

namespace rl {

namespace {

// per-env outputs and foot bookkeeping (plain data: saved byte for byte with the state)
struct EnvOut {
  float tau[12] = {};
  FeetAirTime feet;
  float base_force = 0.0f;
  int collisions = 0;
};

float norm(const sim::Vec3<float>& f) { return std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z); }

// the scalar stepper's saved state (the engine's is sim::Engine's own)
constexpr base::SectionFormat kScalarFormat{"HERDPHY\n", 1, "a locomotion physics blob"};

}  // namespace

struct PhysicsImpl {
  const sim::Model* m;
  LocomotionConfig cfg;
  sim::SimParams sp;
  sim::ContactLayout layout;
  int n;
  double res;
  base::ThreadPool& pool;
  std::vector<sim::State<float>> state;
  std::vector<sim::Params<float>> prm;
  std::vector<const sim::Heightfield*> fields;
  std::vector<EnvOut> out;
  std::vector<sim::StepWorkspace<float>> ws;  // per pool part
  std::vector<sim::CollisionWorkspace> cws;   // per pool part
  std::array<int, 4> foot_slot{};             // first sphere slot of LF, RF, LH, RH
  std::vector<uint8_t> is_foot_slot;          // per slot
  std::vector<uint8_t> leg_body;              // per body: 1 for thighs and shanks
  std::vector<uint8_t> touched;               // per part x nbody: scratch of collisions()
  const float* targets = nullptr;
  std::unique_ptr<sim::Engine> eng;           // the engine stepper (null: the scalar one)

  static bool use_engine(const LocomotionConfig& c) { return c.physics == "engine"; }
  std::array<int32_t, 6> sizes() const {
    return {n, m->nq, m->nv, int32_t(layout.nslot * 3), int32_t(sizeof(sim::Params<float>)), int32_t(sizeof(EnvOut))};
  }

  PhysicsImpl(const sim::Model& model, const LocomotionConfig& c, int num_envs, base::ThreadPool& p, double field_res)
      : m(&model), cfg(c), layout(model, sim::ContactParams{}), n(num_envs), res(field_res), pool(p) {
    sp.dt = c.physics_dt;
    sim::check_sim_params(sp);
    leg_body.assign(model.nbody, 0);
    for (int b = 0; b < model.nbody; ++b) {
      const std::string& name = model.body_name[b];
      leg_body[b] = name.find("THIGH") != std::string::npos || name.find("SHANK") != std::string::npos;
    }
    if (use_engine(c)) {
      sim::EngineConfig ec;
      ec.sim = sp;
      ec.decimation = c.decimation;
      ec.foot_contact_threshold = c.foot_contact_threshold;
      eng = std::make_unique<sim::Engine>(model, ec, num_envs, field_res, pool);
      if (eng->num_feet() != 4)
        throw std::invalid_argument("rl::Physics: the engine has " + std::to_string(eng->num_feet()) + " feet, not 4");
      fields.assign(n, nullptr);
      sim::Params<float> p;
      p.kp = float(c.kp), p.kd = float(c.kd);
      for (int e = 0; e < n; ++e) eng->set_params(e, p);
      return;
    }
    state.reserve(n);
    for (int e = 0; e < n; ++e) state.emplace_back(model, layout);
    prm.resize(n);
    for (auto& p : prm) p.kp = float(c.kp), p.kd = float(c.kd);
    fields.assign(n, nullptr);
    out.resize(n);
    for (int t = 0; t < pool.size(); ++t) {
      ws.emplace_back(model, layout);
      cws.emplace_back(model, layout, sp.contact, field_res);
    }
    // the feet: the sphere slot of each leg's foot geom
    const std::array<int, 4> feet = robot::anymal_d_foot_geoms(model);
    is_foot_slot.assign(layout.nslot, 0);
    for (int f = 0; f < 4; ++f) {
      foot_slot[f] = -1;
      for (size_t k = 0; k < layout.sphere_geoms.size(); ++k)
        if (layout.sphere_geoms[k] == feet[f]) foot_slot[f] = layout.sphere_slot(int(k));
      if (foot_slot[f] < 0) throw std::invalid_argument("rl::Physics: foot geom " + model.geom_name[feet[f]] + " has no sphere slot");
      for (int j = 0; j < layout.sphere_contacts; ++j) is_foot_slot[foot_slot[f] + j] = 1;
    }
    touched.assign(size_t(pool.size()) * model.nbody, 0);
  }

  // one policy step of env e with the scratch of part t
  void step_env(int t, int e) {
    sim::State<float>& s = state[e];
    sim::StepWorkspace<float>& w = ws[t];
    EnvOut& o = out[e];
    const float* u = targets + size_t(e) * 12;
    uint8_t* hit = touched.data() + size_t(t) * m->nbody;
    std::fill(hit, hit + m->nbody, 0);
    o.base_force = 0.0f;
    o.feet.clear_touchdowns();
    for (int d = 0; d < cfg.decimation; ++d) {
      // kinematics for detection, detection, then the remaining stages
      sim::stage_kinematics(*m, sp, prm[e], s, w);
      sim::detect_contacts(*m, layout, sp.contact, cws[t], w.dyn.kin, *fields[e], w.contacts.data());
      sim::step_given_contacts(*m, sp, prm[e], s, w, sim::Drive::JointTarget, u);
      // contacts: base force, thigh/shank bodies touched by non-foot slots, foot touchdowns
      for (int k = 0; k < layout.nslot; ++k) {
        const int b = w.contacts[k].body;
        if (b < 0 || is_foot_slot[k]) continue;
        const float f = norm(w.slot_force[k]);
        if (b == 0) o.base_force = std::max(o.base_force, f);
        if (leg_body[b] && f > cfg.collision_threshold) hit[b] = 1;
      }
      // IsaacLab's ContactSensor air time at physics rate: a touchdown ends the air phase
      std::array<bool, 4> in_contact;
      for (int f = 0; f < 4; ++f) {
        // the foot's force: the sum over its sphere slots (as sim::Engine)
        sim::Vec3<float> fsum = w.slot_force[foot_slot[f]];
        for (int j = 1; j < layout.sphere_contacts; ++j) fsum = fsum + w.slot_force[foot_slot[f] + j];
        in_contact[f] = norm(fsum) > cfg.foot_contact_threshold;
      }
      o.feet.update(in_contact, float(cfg.physics_dt));
    }
    for (int j = 0; j < 12; ++j) o.tau[j] = w.tau[6 + j];
    o.collisions = 0;
    for (int b = 0; b < m->nbody; ++b) o.collisions += hit[b];
  }
};

Physics::Physics(const sim::Model& m, const LocomotionConfig& c, int num_envs, base::ThreadPool& pool, double field_res) {
  if (m.njnt != 12) throw std::invalid_argument("rl::Physics: the model has " + std::to_string(m.njnt) + " joints, not 12");
  impl_ = std::make_unique<PhysicsImpl>(m, c, num_envs, pool, field_res);
}
Physics::~Physics() = default;

int Physics::num_envs() const { return impl_->n; }
int Physics::nq() const { return impl_->m->nq; }
int Physics::nv() const { return impl_->m->nv; }

void Physics::set_field(int e, const sim::Heightfield* hf) {
  PhysicsImpl& I = *impl_;
  // one resolution for every field: the collision scratch is sized for it
  if (hf->res() != I.res)
    throw std::invalid_argument("rl::Physics: a field of resolution " + std::to_string(hf->res()) +
                                " m, the collision scratch was sized for " + std::to_string(I.res));
  I.fields.at(e) = hf;
  if (I.eng) I.eng->set_field(e, hf);
}
const sim::Heightfield* Physics::field(int e) const { return impl_->fields.at(e); }

void Physics::set_params(int e, float mu, float added_base_mass) {
  if (impl_->eng) {
    sim::Params<float> p = impl_->eng->params(e);
    p.mu = mu, p.added_base_mass = added_base_mass;
    impl_->eng->set_params(e, p);
    return;
  }
  impl_->prm.at(e).mu = mu;
  impl_->prm.at(e).added_base_mass = added_base_mass;
}

std::array<float, 2> Physics::params(int e) const {
  const sim::Params<float> p = impl_->eng ? impl_->eng->params(e) : impl_->prm.at(e);
  return {p.mu, p.added_base_mass};
}

void Physics::reset(int e, const float* q) {
  if (impl_->eng) {
    float v[6 + 12] = {};
    impl_->eng->reset(e, q, v);
    return;
  }
  sim::State<float>& s = impl_->state.at(e);
  std::copy(q, q + s.q.size(), s.q.begin());
  std::fill(s.v.begin(), s.v.end(), 0.0f);
  std::fill(s.impulse.begin(), s.impulse.end(), 0.0f);
  impl_->out[e] = EnvOut{};
}

void Physics::set_base_velocity(int e, const std::array<float, 3>& lin_world) {
  if (impl_->eng) {
    const float* v = impl_->eng->v(e);
    impl_->eng->set_base_velocity(e, lin_world, {v[3], v[4], v[5]});
    return;
  }
  sim::State<float>& s = impl_->state.at(e);
  for (int i = 0; i < 3; ++i) s.v[i] = lin_world[i];
}

void Physics::step(const float* targets) {
  PhysicsImpl& I = *impl_;
  if (I.eng) {
    I.eng->step(targets);
    return;
  }
  I.targets = targets;
  auto fn = [&I](int part, int lo, int hi) {
    for (int e = lo; e < hi; ++e) I.step_env(part, e);
  };
  I.pool.run(I.n, fn);
}

const float* Physics::q(int e) const { return impl_->eng ? impl_->eng->q(e) : impl_->state[e].q.data(); }
const float* Physics::v(int e) const { return impl_->eng ? impl_->eng->v(e) : impl_->state[e].v.data(); }
const float* Physics::joint_torque(int e) const { return impl_->eng ? impl_->eng->joint_torque(e) : impl_->out[e].tau; }
float Physics::base_force(int e) const { return impl_->eng ? impl_->eng->body_force_max(e)[0] : impl_->out[e].base_force; }

int Physics::collisions(int e) const {
  const PhysicsImpl& I = *impl_;
  if (!I.eng) return I.out[e].collisions;
  // thigh/shank bodies whose largest non-foot contact force over the substeps exceeds the threshold
  const float* f = I.eng->body_force_max(e);
  int count = 0;
  for (int b = 0; b < I.m->nbody; ++b) count += I.leg_body[b] && f[b] > I.cfg.collision_threshold;
  return count;
}

int Physics::touchdowns(int e) const {
  if (!impl_->eng) {
    const auto& t = impl_->out[e].feet.touchdowns;
    return t[0] + t[1] + t[2] + t[3];
  }
  const uint8_t* t = impl_->eng->foot_touchdowns(e);
  return t[0] + t[1] + t[2] + t[3];
}

float Physics::touchdown_air(int e) const {
  const float* a = impl_->eng ? impl_->eng->foot_touchdown_air(e) : impl_->out[e].feet.touchdown_air.data();
  return a[0] + a[1] + a[2] + a[3];
}

// the scalar stepper's blob: "sizes" (envs, q, v and impulse lengths, Params and EnvOut bytes), then
// per env e a section "env <e>": q, v, impulse, Params, EnvOut (plain data)
std::string Physics::save_state() const {
  const PhysicsImpl& I = *impl_;
  if (I.eng) return I.eng->save_state();
  base::SectionWriter w(kScalarFormat);
  w.begin("sizes");
  w.put(I.sizes());
  for (int e = 0; e < I.n; ++e) {
    const sim::State<float>& s = I.state[e];
    w.begin("env " + std::to_string(e));
    w.put_array(s.q.data(), s.q.size());
    w.put_array(s.v.data(), s.v.size());
    w.put_array(s.impulse.data(), s.impulse.size());
    w.put(I.prm[e]);
    w.put(I.out[e]);
  }
  return w.finish();
}

void Physics::load_state(std::string_view blob) {
  PhysicsImpl& I = *impl_;
  if (I.eng) {
    I.eng->load_state(blob);
    return;
  }
  base::SectionReader r(blob, kScalarFormat, "locomotion physics state");
  base::Section sizes = r.next("sizes");
  if (sizes.get<std::array<int32_t, 6>>() != I.sizes())
    sizes.fail("saved for other sizes (envs, q, v, impulse, parameter and output records) than this physics");
  sizes.finish();
  // read and check everything before changing the physics
  std::vector<sim::State<float>> state = I.state;
  std::vector<sim::Params<float>> prm(I.n);
  std::vector<EnvOut> out(I.n);
  for (int e = 0; e < I.n; ++e) {
    sim::State<float>& s = state[e];
    base::Section env = r.next("env " + std::to_string(e));
    env.get_array(s.q.data(), s.q.size());
    env.get_array(s.v.data(), s.v.size());
    env.get_array(s.impulse.data(), s.impulse.size());
    prm[e] = env.get<sim::Params<float>>();
    out[e] = env.get<EnvOut>();
    env.finish();
    const sim::Params<float>& p = prm[e];
    const float params[4] = {p.mu, p.added_base_mass, p.kp, p.kd};
    std::string bad = base::first_non_finite(s.q.data(), s.q.size(), "q");
    if (bad.empty()) bad = base::first_non_finite(s.v.data(), s.v.size(), "v");
    if (bad.empty()) bad = base::first_non_finite(s.impulse.data(), s.impulse.size(), "contact impulse");
    if (bad.empty()) bad = base::first_non_finite(params, 4, "parameter (mu, added mass, kp, kd)");
    if (bad.empty()) bad = base::first_non_finite(out[e].tau, 12, "joint torque");
    if (bad.empty()) bad = base::first_non_finite(out[e].feet.air.data(), 4, "foot air time");
    if (bad.empty()) bad = base::first_non_finite(out[e].feet.touchdown_air.data(), 4, "touchdown air time");
    if (bad.empty()) bad = base::first_non_finite(&out[e].base_force, 1, "base force");
    if (!bad.empty()) env.fail(bad + " is not finite");
  }
  r.finish();
  I.state = std::move(state);
  I.prm = std::move(prm);
  I.out = std::move(out);
}

std::array<bool, 4> Physics::foot_contact(int e) const {
  std::array<bool, 4> c{};
  if (!impl_->eng) return impl_->out[e].feet.contact;
  const uint8_t* k = impl_->eng->foot_contact(e);
  for (int f = 0; f < 4; ++f) c[f] = k[f] != 0;
  return c;
}

}  // namespace rl
