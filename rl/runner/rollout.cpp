#include "rl/runner/rollout.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "robot/anymal_d.h"
#include "sim/collision.h"

namespace rl {

namespace {

double parse_number(const std::string& key, const std::string& value) {
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || !std::isfinite(x))
    throw std::invalid_argument("rollout: " + key + "=" + value + ": '" + value + "' is not a finite number");
  return x;
}

int parse_int(const std::string& key, const std::string& value) {
  const double x = parse_number(key, value);
  if (x != std::floor(x) || std::abs(x) > 1e9)
    throw std::invalid_argument("rollout: " + key + "=" + value + ": '" + value + "' is not an integer");
  return int(x);
}

template <class T>
bool finite_state(const std::vector<T>& x) {
  for (const T& v : x)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

RolloutAction parse_rollout_action(const std::string& name) {
  if (name == "zero") return RolloutAction::Zero;
  if (name == "random") return RolloutAction::Random;
  throw std::invalid_argument("rollout: action '" + name + "' is not one of zero, random");
}

void check_rollout_config(const RolloutConfig& c) {
  sim::check_sim_params(c.sim);
  auto need = [](bool ok, const char* key, double v, const char* what) {
    if (!ok) throw std::invalid_argument("rollout: " + std::string(key) + " = " + std::to_string(v) + " " + what);
  };
  need(std::isfinite(c.kp) && c.kp >= 0.0, "kp", c.kp, "must be >= 0");
  need(std::isfinite(c.kd) && c.kd >= 0.0, "kd", c.kd, "must be >= 0");
  need(std::isfinite(c.mu) && c.mu >= 0.0, "mu", c.mu, "must be >= 0");
  need(std::isfinite(c.added_base_mass), "added_base_mass", c.added_base_mass, "must be finite");
  need(c.decimation >= 1, "decimation", c.decimation, "must be >= 1");
  need(std::isfinite(c.action_scale), "action_scale", c.action_scale, "must be finite");
  need(std::isfinite(c.spawn_height) && c.spawn_height > 0.0, "spawn_height", c.spawn_height, "must be > 0");
  need(std::isfinite(c.fall_height) && c.fall_height >= 0.0, "fall_height", c.fall_height, "must be >= 0");
  need(std::isfinite(c.fall_tilt) && c.fall_tilt > 0.0 && c.fall_tilt <= M_PI, "fall_tilt", c.fall_tilt,
       "must be in (0, pi]");
}

void apply_override(RolloutConfig& c, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("rollout: '" + kv + "' is not key=value");
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  auto num = [&] { return parse_number(key, value); };
  if (key == "dt") c.sim.dt = num();
  else if (key == "solver.iterations") c.sim.solver.iterations = parse_int(key, value);
  else if (key == "solver.erp") c.sim.solver.erp = num();
  else if (key == "solver.slop") c.sim.solver.slop = num();
  else if (key == "contact.margin") c.sim.contact.margin = num();
  else if (key == "contact.speculative_time") c.sim.contact.speculative_time = num();
  else if (key == "contact.max_margin") c.sim.contact.max_margin = num();
  else if (key == "contact.body_slots") c.sim.contact.body_slots = parse_int(key, value);
  else if (key == "contact.sphere_contacts") c.sim.contact.sphere_contacts = parse_int(key, value);
  else if (key == "gravity.x") c.sim.gravity[0] = num();
  else if (key == "gravity.y") c.sim.gravity[1] = num();
  else if (key == "gravity.z") c.sim.gravity[2] = num();
  else if (key == "motor.saturation") c.sim.motor.saturation = num();
  else if (key == "motor.effort") c.sim.motor.effort = num();
  else if (key == "motor.vmax") c.sim.motor.vmax = num();
  else if (key == "kp") c.kp = num();
  else if (key == "kd") c.kd = num();
  else if (key == "mu") c.mu = num();
  else if (key == "added_base_mass") c.added_base_mass = num();
  else if (key == "decimation") c.decimation = parse_int(key, value);
  else if (key == "action_scale") c.action_scale = num();
  else if (key == "spawn_height") c.spawn_height = num();
  else if (key == "fall_height") c.fall_height = num();
  else if (key == "fall_tilt") c.fall_tilt = num();
  else
    throw std::invalid_argument("rollout: unknown key '" + key +
                                "' (keys: dt, solver.iterations, solver.erp, solver.slop, contact.margin, "
                                "contact.speculative_time, contact.max_margin, contact.body_slots, contact.sphere_contacts, gravity.x|y|z, motor.saturation, motor.effort, "
                                "motor.vmax, kp, kd, mu, added_base_mass, decimation, action_scale, "
                                "spawn_height, fall_height, fall_tilt)");
  check_rollout_config(c);
}

double RolloutEnvs::bytes_per_env(const sim::Model& m, const RolloutConfig& c) {
  const sim::ContactLayout lay(m, c.sim.contact);
  const sim::State<float> one(m, lay);
  // three heap blocks (about 16 bytes of allocator header each) and three flags
  return double(sizeof(one)) + sizeof(float) * double(one.q.size() + one.v.size() + one.impulse.size() + m.njnt) + 3 * 16.0 + 3.0;
}

RolloutEnvs::RolloutEnvs(const sim::Model& m, const RolloutConfig& c, const sim::Heightfield& hf, int n)
    : m_(m),
      c_(c),
      hf_(hf),
      lay_(m, c.sim.contact),
      ws_(m, lay_),
      cws_(m, lay_, c.sim.contact, hf.res()) {
  check_rollout_config(c);
  if (n < 1) throw std::invalid_argument("rollout: envs = " + std::to_string(n) + " must be >= 1");
  params_.kp = float(c.kp);
  params_.kd = float(c.kd);
  params_.mu = float(c.mu);
  params_.added_base_mass = float(c.added_base_mass);
  state_.assign(n, sim::State<float>(m, lay_));
  q_default_ = robot::anymal_d_default_joint_angles(m);
  for (int g : robot::anymal_d_foot_geoms(m))
    for (std::size_t k = 0; k < lay_.sphere_geoms.size(); ++k)
      if (lay_.sphere_geoms[k] == g)
        for (int j = 0; j < lay_.sphere_contacts; ++j) foot_slot_.push_back(lay_.sphere_slot(int(k), j));
  target_.resize(m.njnt);
  fallen_now_.assign(n, 0);
  fallen_ever_.assign(n, 0);
  dead_.assign(n, 0);
  for (int e = 0; e < n; ++e) reset(e, 0.0, 0.0, hf.height(0.0, 0.0) + c.spawn_height);
}

void RolloutEnvs::reset(int e, double x, double y, double z, const double quat[4]) {
  sim::State<float>& s = state_[e];
  std::fill(s.q.begin(), s.q.end(), 0.0f);
  std::fill(s.v.begin(), s.v.end(), 0.0f);
  std::fill(s.impulse.begin(), s.impulse.end(), 0.0f);
  s.q[0] = float(x);
  s.q[1] = float(y);
  s.q[2] = float(z);
  const double up[4] = {1.0, 0.0, 0.0, 0.0};
  const double* qb = quat ? quat : up;
  for (int i = 0; i < 4; ++i) s.q[3 + i] = float(qb[i]);
  for (int j = 0; j < m_.njnt; ++j) s.q[7 + j] = float(q_default_[j]);
  fallen_now_[e] = fallen_ever_[e] = dead_[e] = 0;
}

void RolloutEnvs::physics_step(sim::State<float>& s) {
  // sim::step's stages with detection (kinematics, detect_contacts, then the rest): the full
  // sim::step joins main with the solver's next merge and replaces these three calls
  sim::stage_kinematics(m_, c_.sim, params_, s, ws_);
  sim::detect_contacts(m_, lay_, c_.sim.contact, cws_, ws_.dyn.kin, hf_, ws_.contacts.data());
  sim::step_given_contacts(m_, c_.sim, params_, s, ws_, sim::Drive::JointTarget, target_.data());
}

double footprint_ground(const sim::Heightfield& hf, double x, double y) {
  // vertices of the footprint box grown by one cell: the surface's max over the box is at or below
  const double hx = 0.6 + hf.res(), hy = 0.4 + hf.res();
  const int i0 = std::max(0, int(std::floor((x - hx - hf.origin_x()) / hf.res())));
  const int i1 = std::min(hf.nx() - 1, int(std::ceil((x + hx - hf.origin_x()) / hf.res())));
  const int j0 = std::max(0, int(std::floor((y - hy - hf.origin_y()) / hf.res())));
  const int j1 = std::min(hf.ny() - 1, int(std::ceil((y + hy - hf.origin_y()) / hf.res())));
  double h = hf.height(x, y);
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) h = std::max(h, double(hf.at(i, j)));
  return h;
}

void RolloutEnvs::reset_all(const terrain::TerrainSet& set, terrain::TerrainKey key, std::mt19937_64& rng) {
  for (int e = 0; e < size(); ++e) {
    const terrain::Spawn sp = set.spawn(key, rng);
    reset(e, sp.x, sp.y, footprint_ground(hf_, sp.x, sp.y) + c_.spawn_height);
  }
  t_ = 0.0;
  physics_steps_ = 0;
}

double RolloutEnvs::base_height(int e) const {
  const sim::State<float>& s = state_[e];
  // the field's queries index cells from x, y: never hand them a non-finite coordinate
  if (!std::isfinite(s.q[0]) || !std::isfinite(s.q[1]) || !std::isfinite(s.q[2]))
    return std::numeric_limits<double>::quiet_NaN();
  return double(s.q[2]) - hf_.height(double(s.q[0]), double(s.q[1]));
}

StepStats RolloutEnvs::policy_step(const float* actions) {
  StepStats st;
  const int n = size(), nj = m_.njnt;
  const double cos_tilt = std::cos(c_.fall_tilt);
  double contacts = 0.0, force = 0.0;
  for (int e = 0; e < n; ++e) {
    sim::State<float>& s = state_[e];
    if (dead_[e]) continue;
    // the task's action: q* = q_default + scale a
    for (int j = 0; j < nj; ++j)
      target_[j] = float(q_default_[j] + c_.action_scale * double(actions[std::size_t(e) * nj + j]));
    for (int k = 0; k < c_.decimation; ++k) {
      physics_step(s);
      if (!finite_state(s.q) || !finite_state(s.v)) {
        dead_[e] = 1;  // a non-finite env is counted and no longer stepped
        break;
      }
      // deepest contacts, and base contact (the termination)
      bool base_touch = false;
      for (int slot = 0; slot < lay_.nslot; ++slot) {
        const sim::Contact<float>& ct = ws_.contacts[slot];
        if (!ct.active) continue;
        st.max_penetration = std::max(st.max_penetration, double(ct.depth));
        if (ct.body == 0 && (ws_.normal_force[slot] > 0.0f || ct.depth > 0.0f)) base_touch = true;
      }
      for (int slot : foot_slot_)
        if (ws_.contacts[slot].active)
          st.max_foot_penetration = std::max(st.max_foot_penetration, double(ws_.contacts[slot].depth));
      // base z axis in the world: R(q)[2][2] = 1 - 2 (qx^2 + qy^2)
      const double qx = s.q[4], qy = s.q[5];
      const double up_z = 1.0 - 2.0 * (qx * qx + qy * qy);
      const bool fell = base_touch || base_height(e) < c_.fall_height || up_z < cos_tilt;
      fallen_now_[e] = fell;
      fallen_ever_[e] |= char(fell);
    }
    if (dead_[e]) continue;
    // the last physics step's contacts and forces
    for (int slot = 0; slot < lay_.nslot; ++slot)
      if (ws_.contacts[slot].active && ws_.normal_force[slot] > 0.0f) {
        contacts += 1.0;
        force += ws_.normal_force[slot];
      }
  }
  physics_steps_ += c_.decimation;
  t_ = double(physics_steps_) * c_.sim.dt;
  st.t = t_;
  int live = 0;
  st.base_z_min = 0.0;
  for (int e = 0; e < n; ++e) {
    st.nan_count += dead_[e];
    if (dead_[e]) continue;
    const double h = base_height(e);
    st.base_z_mean += h;
    st.base_z_min = live == 0 ? h : std::min(st.base_z_min, h);
    ++live;
    st.fallen += fallen_now_[e];
  }
  for (int e = 0; e < n; ++e) st.fallen_ever += fallen_ever_[e] | dead_[e];
  if (live > 0) {
    st.base_z_mean /= live;
    st.contacts_mean = contacts / live;
    st.normal_force_mean = force / live;
  }
  return st;
}

}  // namespace rl
