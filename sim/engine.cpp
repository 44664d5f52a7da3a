#include "sim/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "base/format.h"
#include "base/sections.h"
#include "base/thread_pool.h"
#include "sim/aosoa.h"
#include "sim/collision_lane.h"
#include "sim/contact_solver.h"
#include "sim/lane.h"

namespace sim {

namespace {

constexpr int W = kLaneWidth;
constexpr base::RetiredVersion kRetired[] = {
    {1, "the herd.engine.v1 layout, before the saved states shared one section format (21 Dec 2026)", "herd.engine.v1"}};
constexpr base::SectionFormat kFormat{"HERDENG\n", 2, "an engine blob", kRetired};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("engine config: " + what);
}

template <class T>
std::size_t heap_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

void check_engine_config(const EngineConfig& c) {
  check_sim_params(c.sim);
  require(c.decimation >= 1, "decimation = " + std::to_string(c.decimation) + " (must be >= 1)");
  require(c.threads >= 1, "threads = " + std::to_string(c.threads) + " (must be >= 1)");
  require(std::isfinite(c.foot_contact_threshold) && c.foot_contact_threshold >= 0.0,
          "foot_contact_threshold = " + base::num_float(c.foot_contact_threshold) + " (must be finite and >= 0)");
  for (std::size_t i = 0; i < c.scan_points.size(); ++i)
    for (int a = 0; a < 2; ++a)
      require(std::isfinite(c.scan_points[i][a]), "scan_points[" + std::to_string(i) + "][" + std::to_string(a) +
                                                      "] = " + base::num_float(c.scan_points[i][a]) + " (must be finite)");
}

// the scratch of one thread part: a block's step workspace and detection scratch
struct PartScratch {
  PartScratch(const Model& m, const ContactLayout& lay, const ContactParams& p, double res)
      : ws(m, lay), cws(m, lay, p, res), target(m.njnt), force_max(m.nbody) {}
  StepWorkspace<Lane> ws;
  LaneCollisionWorkspace cws;
  std::vector<Lane> target;     // njnt: the block's joint targets
  std::vector<Lane> force_max;  // nbody: body_force_max of the current step()
  const Heightfield* fields[W] = {};
  EngineProfile prof;
};

// stage timer: adds the wall time since the last mark to a profile entry (no-op when off). The
// steady clock is read through the vDSO (~20 ns a mark); a thread CPU clock is a system call (~1 us)
// and would dwarf the small stages. On a shared machine the wall time includes descheduled time,
// spread over the stages in proportion: read the profile as shares of the step.
struct StageClock {
  explicit StageClock(bool on) : on(on) {
    if (on) t = std::chrono::steady_clock::now();
  }
  void mark(double& acc) {
    if (!on) return;
    const auto x = std::chrono::steady_clock::now();
    acc += std::chrono::duration<double>(x - t).count();
    t = x;
  }
  bool on;
  std::chrono::steady_clock::time_point t;
};

struct EngineImpl {
  // given null: a pool of its own with c.threads threads
  EngineImpl(const Model& model, const EngineConfig& c, int num_envs, double field_res, base::ThreadPool* given)
      : m(model), cfg(c), lay(model, c.sim.contact), n(num_envs), nblock(block_count(num_envs)), res(field_res),
        own_pool(given ? nullptr : std::make_unique<base::ThreadPool>(c.threads)), pool(given ? *given : *own_pool) {
    nfoot = int(lay.sphere_geoms.size());
    nscan = int(cfg.scan_points.size());
    const std::size_t N = std::size_t(nblock) * W;  // padded
    state.assign(nblock, State<Lane>(m, lay));
    params.assign(nblock, Params<Lane>());
    field.assign(N, nullptr);
    q_out.assign(N * m.nq, 0.0f);
    v_out.assign(N * m.nv, 0.0f);
    tau_out.assign(N * m.njnt, 0.0f);
    bfm_out.assign(N * m.nbody, 0.0f);
    ff_out.assign(N * nfoot, 0.0f);
    fc_out.assign(N * nfoot, 0);
    air.assign(N * nfoot, 0.0f);
    prev_contact.assign(N * nfoot, 0);
    td_out.assign(N * nfoot, 0);
    tda_out.assign(N * nfoot, 0.0f);
    scan_out.assign(N * nscan, 0.0f);
    contacts_out.assign(N, 0);
    for (int p = 0; p < pool.size(); ++p) parts.emplace_back(m, lay, cfg.sim.contact, res);
    // the fresh State of every lane (identity orientation at the origin) as outputs
    for (std::size_t e = 0; e < N; ++e) mirror_out(int(e / W), int(e % W), int(e));
  }

  const Model& m;
  EngineConfig cfg;
  ContactLayout lay;
  int n, nblock, nfoot = 0, nscan = 0;
  double res;
  std::unique_ptr<base::ThreadPool> own_pool;
  base::ThreadPool& pool;
  std::vector<State<Lane>> state;
  std::vector<Params<Lane>> params;
  std::vector<const Heightfield*> field;  // per padded env
  std::vector<PartScratch> parts;
  // per padded env outputs and the foot air-time state
  std::vector<float> q_out, v_out, tau_out, bfm_out, ff_out, air, tda_out, scan_out;
  std::vector<std::uint8_t> fc_out, prev_contact, td_out;
  std::vector<int> contacts_out;
  const float* targets = nullptr;  // of the current step()

  void check_env(int e, const char* what) const {
    if (e < 0 || e >= n)
      throw std::out_of_range(std::string("engine: ") + what + ": env " + std::to_string(e) + " out of range [0, " +
                              std::to_string(n) + ")");
  }
  // the padded lanes of the last block copy its lane 0 (computed, never read)
  template <class F>
  void for_copies(int e, F&& f) {
    f(e);
    if (e % W == 0 && e / W == nblock - 1)
      for (int x = n; x < nblock * W; ++x) f(x);
  }

  void mirror_out(int b, int l, int e) {
    const State<Lane>& s = state[b];
    for (int i = 0; i < m.nq; ++i) q_out[std::size_t(e) * m.nq + i] = s.q[i][l];
    for (int i = 0; i < m.nv; ++i) v_out[std::size_t(e) * m.nv + i] = s.v[i][l];
  }

  // terrain heights under the yaw-aligned scan pattern at env e's base pose (double, as
  // terrain::HeightScan: x = bx + cos(yaw) px - sin(yaw) py, ...)
  void scan(int e) {
    if (nscan == 0 || field[e] == nullptr) return;
    const float* q = q_out.data() + std::size_t(e) * m.nq;
    const double w = q[3], x = q[4], y = q[5], z = q[6];
    const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
    const double s = std::sin(yaw), c = std::cos(yaw);
    float* out = scan_out.data() + std::size_t(e) * nscan;
    for (int p = 0; p < nscan; ++p) {
      const double px = cfg.scan_points[p][0], py = cfg.scan_points[p][1];
      out[p] = float(field[e]->height(double(q[0]) + c * px - s * py, double(q[1]) + s * px + c * py));
    }
  }

  void clear_outputs(int e) {
    std::fill_n(tau_out.begin() + std::size_t(e) * m.njnt, m.njnt, 0.0f);
    std::fill_n(bfm_out.begin() + std::size_t(e) * m.nbody, m.nbody, 0.0f);
    for (int f = 0; f < nfoot; ++f) {
      const std::size_t i = std::size_t(e) * nfoot + f;
      ff_out[i] = 0.0f, fc_out[i] = 0, air[i] = 0.0f, prev_contact[i] = 0, td_out[i] = 0, tda_out[i] = 0.0f;
    }
    contacts_out[e] = 0;
  }

  // ---- the saved state of one env: q, v, impulse, Params, foot air times ----
  std::array<std::int32_t, 5> sizes() const { return {n, m.nq, m.nv, lay.nslot, nfoot}; }
  int values_per_env() const { return m.nq + m.nv + 3 * lay.nslot + 4 + nfoot; }

  void env_values(int e, std::vector<float>& buf) const {
    const State<Lane>& s = state[e / W];
    const int l = e % W;
    buf.clear();
    for (const Lane& x : s.q) buf.push_back(x[l]);
    for (const Lane& x : s.v) buf.push_back(x[l]);
    for (const Lane& x : s.impulse) buf.push_back(x[l]);
    Params<float> p;
    get_lane(params[e / W], l, p);
    buf.insert(buf.end(), {p.mu, p.added_base_mass, p.kp, p.kd});
    for (int f = 0; f < nfoot; ++f) buf.push_back(air[std::size_t(e) * nfoot + f]);
  }

  // the name of value k of an env's saved values
  std::string value_name(int k) const {
    if (k < m.nq) return "q[" + std::to_string(k) + "]";
    if ((k -= m.nq) < m.nv) return "v[" + std::to_string(k) + "]";
    if ((k -= m.nv) < 3 * lay.nslot) return "impulse[" + std::to_string(k) + "]";
    if ((k -= 3 * lay.nslot) < 4) return std::string("params.") + (k == 0 ? "mu" : k == 1 ? "added_base_mass" : k == 2 ? "kp" : "kd");
    return "foot_air_time[" + std::to_string(k - 4) + "]";
  }

  // env e (and its padding copies) from its saved values x and foot contacts; clears its outputs
  void set_env(int e, const float* x, const std::uint8_t* contact) {
    const int pk = m.nq + m.nv + 3 * lay.nslot;
    const Params<float> p{x[pk], x[pk + 1], x[pk + 2], x[pk + 3]};
    for_copies(e, [&](int y) {
      State<Lane>& s = state[y / W];
      const int l = y % W;
      for (int i = 0; i < m.nq; ++i) s.q[i].set(l, x[i]);
      for (int i = 0; i < m.nv; ++i) s.v[i].set(l, x[m.nq + i]);
      for (int i = 0; i < 3 * lay.nslot; ++i) s.impulse[i].set(l, x[m.nq + m.nv + i]);
      set_lane(params[y / W], l, p);
      mirror_out(y / W, l, y);
      clear_outputs(y);
      for (int f = 0; f < nfoot; ++f) {
        air[std::size_t(y) * nfoot + f] = x[pk + 4 + f];
        prev_contact[std::size_t(y) * nfoot + f] = contact[f] != 0;
      }
    });
    scan(e);
  }

  // decimation physics steps of block b on part p's scratch
  void step_block(int part, int b) {
    PartScratch& P = parts[part];
    StepWorkspace<Lane>& ws = P.ws;
    State<Lane>& s = state[b];
    const Params<Lane>& prm = params[b];
    const SimParams& sp = cfg.sim;
    const int e0 = b * W;
    // the block's targets (padded lanes: lane 0's) and fields
    for (int l = 0; l < W; ++l) {
      const int e = e0 + l < n ? e0 + l : e0;
      const float* t = targets + std::size_t(e) * m.njnt;
      for (int j = 0; j < m.njnt; ++j) P.target[j].set(l, t[j]);
      P.fields[l] = field[e0 + l];
    }
    for (int k = 0; k < m.nbody; ++k) P.force_max[k] = Lane(0.0f);
    for (int l = 0; l < W; ++l)
      for (int f = 0; f < nfoot; ++f) td_out[std::size_t(e0 + l) * nfoot + f] = 0, tda_out[std::size_t(e0 + l) * nfoot + f] = 0.0f;
    const int ns = lay.sphere_slots;
    const float dt = float(sp.dt);
    const Lane threshold(cfg.foot_contact_threshold);
    EngineProfile& pr = P.prof;
    StageClock clock(cfg.profile);
    clock.mark(pr.outputs);
    for (int it = 0; it < cfg.decimation; ++it) {
      // the stages of sim::step<float> (sim/step.h), in its order
      stage_actuation(m, sp, prm, s, ws, Drive::JointTarget, P.target.data());
      clock.mark(pr.actuation);
      stage_kinematics(m, sp, prm, s, ws);
      clock.mark(pr.kinematics);
      if (cfg.contacts) {
        detect_contacts_lanes(m, lay, sp.contact, P.cws, ws.dyn.kin, P.fields, ws.contacts.data());
        pr.fcl_calls += P.cws.fcl_calls;
        clock.mark(pr.contacts);
      }
      stage_mass(m, s, ws);
      clock.mark(pr.mass);
      stage_bias(m, sp, s, ws);
      clock.mark(pr.bias);
      if (cfg.contacts)
        solve_contacts(m, sp.solver, Lane(sp.dt), prm, s, ws);
      else
        for (int i = 0; i < m.nv; ++i) s.v[i] = ws.vstar[i];
      clock.mark(pr.solve);
      stage_integrate(m, sp, s);
      clock.mark(pr.integrate);
      ++pr.block_steps;
      if (!cfg.contacts) continue;
      // the largest |force| of each body's non-sphere slots
      for (int k = ns; k < lay.nslot; ++k) {
        const Lane f = sqrt(dot(ws.slot_force[k], ws.slot_force[k]));
        for_each_body(ws.contacts[k].body, [&](int body, const LaneMask& lanes) {
          P.force_max[body] = select(lanes, max(P.force_max[body], f), P.force_max[body]);
        });
      }
      // foot contact and air time (the task's FeetAirTime: a touchdown ends the air phase with
      // t_air = air + dt), per lane; a foot's force is |sum of its sphere slots' forces|
      for (int f = 0; f < nfoot; ++f) {
        Vec3<Lane> fsum = ws.slot_force[lay.sphere_slot(f)];
        for (int j = 1; j < lay.sphere_contacts; ++j) fsum = fsum + ws.slot_force[lay.sphere_slot(f, j)];
        const Lane ff = sqrt(dot(fsum, fsum));
        const LaneMask on = ff > threshold;
        for (int l = 0; l < W; ++l) {
          const std::size_t i = std::size_t(e0 + l) * nfoot + f;
          const bool c = on[l];
          if (c && !prev_contact[i]) {
            td_out[i] = std::uint8_t(std::min(255, td_out[i] + 1));
            tda_out[i] += air[i] + dt;
          }
          air[i] = c ? 0.0f : air[i] + dt;
          prev_contact[i] = c;
          ff_out[i] = ff[l];
          fc_out[i] = c;
        }
      }
      clock.mark(pr.outputs);
    }
    // outputs
    for (int l = 0; l < W; ++l) {
      const int e = e0 + l;
      mirror_out(b, l, e);
      for (int j = 0; j < m.njnt; ++j) tau_out[std::size_t(e) * m.njnt + j] = ws.tau[6 + j][l];
      for (int k = 0; k < m.nbody; ++k) bfm_out[std::size_t(e) * m.nbody + k] = P.force_max[k][l];
      int count = 0;
      if (cfg.contacts)
        for (int k = 0; k < lay.nslot; ++k) count += ws.contacts[k].active[l];
      contacts_out[e] = count;
      if (e < n) scan(e);
    }
    clock.mark(pr.outputs);
  }

  void step(const float* t) {
    targets = t;
    for (int e = 0; e < n; ++e)
      if (field[e] == nullptr && (cfg.contacts || nscan > 0))
        throw std::invalid_argument("engine step: env " + std::to_string(e) + " has no field (set_field first)");
    auto fn = [this](int part, int b0, int b1) {
      for (int b = b0; b < b1; ++b) step_block(part, b);
    };
    pool.run(nblock, fn);
  }
};

Engine::Engine(const Model& m, const EngineConfig& c, int num_envs, double field_res)
    : Engine(m, c, num_envs, field_res, nullptr) {}

Engine::Engine(const Model& m, const EngineConfig& c, int num_envs, double field_res, base::ThreadPool& pool)
    : Engine(m, c, num_envs, field_res, &pool) {}

Engine::Engine(const Model& m, const EngineConfig& c, int num_envs, double field_res, base::ThreadPool* pool) {
  check_engine_config(c);
  if (num_envs < 1) throw std::invalid_argument("engine: num_envs = " + std::to_string(num_envs) + " (must be >= 1)");
  if (!(field_res > 0.0) || !std::isfinite(field_res))
    throw std::invalid_argument("engine: field_res = " + base::num_float(field_res) + " (must be positive)");
  if (m.nbody > 32)
    throw std::invalid_argument("engine: the model has " + std::to_string(m.nbody) +
                                " bodies; the lane solver's path masks hold at most 32");
  impl_ = std::make_unique<EngineImpl>(m, c, num_envs, field_res, pool);
}
Engine::~Engine() = default;

int Engine::num_envs() const { return impl_->n; }
int Engine::num_blocks() const { return impl_->nblock; }
int Engine::num_feet() const { return impl_->nfoot; }
const Model& Engine::model() const { return impl_->m; }
const EngineConfig& Engine::config() const { return impl_->cfg; }

void Engine::set_field(int e, const Heightfield* hf) {
  EngineImpl& I = *impl_;
  I.check_env(e, "set_field");
  if (hf == nullptr) throw std::invalid_argument("engine set_field: env " + std::to_string(e) + ": null field");
  if (std::fabs(hf->res() - I.res) > 1e-12 * I.res)
    throw std::invalid_argument("engine set_field: env " + std::to_string(e) + ": field resolution " +
                                base::num_float(hf->res()) + " m, the engine was built for " +
                                base::num_float(I.res) + " m");
  I.for_copies(e, [&](int x) { I.field[x] = hf; });
}

void Engine::set_params(int e, const Params<float>& p) {
  EngineImpl& I = *impl_;
  I.check_env(e, "set_params");
  const std::string env = "engine set_params: env " + std::to_string(e) + ": ";
  if (!(std::isfinite(p.mu) && p.mu >= 0.0f))
    throw std::invalid_argument(env + "mu = " + base::num_float(p.mu) + " (must be >= 0)");
  if (!std::isfinite(p.added_base_mass))
    throw std::invalid_argument(env + "added_base_mass = " + base::num_float(p.added_base_mass) + " (must be finite)");
  if (!(p.added_base_mass > -float(I.m.body_mass[0])))
    throw std::invalid_argument(env + "added_base_mass = " + base::num_float(p.added_base_mass) + " (the base mass " +
                                base::num_float(I.m.body_mass[0]) + " kg plus it must stay positive)");
  if (!(std::isfinite(p.kp) && p.kp >= 0.0f))
    throw std::invalid_argument(env + "kp = " + base::num_float(p.kp) + " (must be >= 0)");
  if (!(std::isfinite(p.kd) && p.kd >= 0.0f))
    throw std::invalid_argument(env + "kd = " + base::num_float(p.kd) + " (must be >= 0)");
  I.for_copies(e, [&](int x) { set_lane(I.params[x / W], x % W, p); });
}

Params<float> Engine::params(int e) const {
  impl_->check_env(e, "params");
  Params<float> p;
  get_lane(impl_->params[e / W], e % W, p);
  return p;
}

void Engine::reset(int e, const float* q, const float* v) {
  EngineImpl& I = *impl_;
  I.check_env(e, "reset");
  const Model& m = I.m;
  for (int i = 0; i < m.nq; ++i)
    if (!std::isfinite(q[i]))
      throw std::invalid_argument("engine reset: env " + std::to_string(e) + ": q[" + std::to_string(i) +
                                  "] = " + base::num_float(q[i]) + " (must be finite)");
  for (int i = 0; i < m.nv; ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument("engine reset: env " + std::to_string(e) + ": v[" + std::to_string(i) +
                                  "] = " + base::num_float(v[i]) + " (must be finite)");
  const double qn = std::sqrt(double(q[3]) * q[3] + double(q[4]) * q[4] + double(q[5]) * q[5] + double(q[6]) * q[6]);
  if (!(qn > 1e-6))
    throw std::invalid_argument("engine reset: env " + std::to_string(e) + ": the base quaternion q[3:7] is zero");
  I.for_copies(e, [&](int x) {
    State<Lane>& s = I.state[x / W];
    const int l = x % W;
    for (int i = 0; i < m.nq; ++i) s.q[i].set(l, q[i]);
    for (int i = 0; i < m.nv; ++i) s.v[i].set(l, v[i]);
    for (Lane& y : s.impulse) y.set(l, 0.0f);
    I.mirror_out(x / W, l, x);
    I.clear_outputs(x);
  });
  I.scan(e);
}

void Engine::set_base_velocity(int e, const std::array<float, 3>& lin_world, const std::array<float, 3>& ang_base) {
  EngineImpl& I = *impl_;
  I.check_env(e, "set_base_velocity");
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(lin_world[i]) || !std::isfinite(ang_base[i]))
      throw std::invalid_argument("engine set_base_velocity: env " + std::to_string(e) + ": a non-finite velocity");
  I.for_copies(e, [&](int x) {
    State<Lane>& s = I.state[x / W];
    for (int i = 0; i < 3; ++i) s.v[i].set(x % W, lin_world[i]), s.v[3 + i].set(x % W, ang_base[i]);
    I.mirror_out(x / W, x % W, x);
  });
}

void Engine::step(const float* targets) { impl_->step(targets); }

const float* Engine::q(int e) const {
  impl_->check_env(e, "q");
  return impl_->q_out.data() + std::size_t(e) * impl_->m.nq;
}
const float* Engine::v(int e) const {
  impl_->check_env(e, "v");
  return impl_->v_out.data() + std::size_t(e) * impl_->m.nv;
}
const float* Engine::joint_torque(int e) const {
  impl_->check_env(e, "joint_torque");
  return impl_->tau_out.data() + std::size_t(e) * impl_->m.njnt;
}
const float* Engine::body_force_max(int e) const {
  impl_->check_env(e, "body_force_max");
  return impl_->bfm_out.data() + std::size_t(e) * impl_->m.nbody;
}
const float* Engine::foot_force(int e) const {
  impl_->check_env(e, "foot_force");
  return impl_->ff_out.data() + std::size_t(e) * impl_->nfoot;
}
const std::uint8_t* Engine::foot_contact(int e) const {
  impl_->check_env(e, "foot_contact");
  return impl_->fc_out.data() + std::size_t(e) * impl_->nfoot;
}
const float* Engine::foot_air_time(int e) const {
  impl_->check_env(e, "foot_air_time");
  return impl_->air.data() + std::size_t(e) * impl_->nfoot;
}
const std::uint8_t* Engine::foot_touchdowns(int e) const {
  impl_->check_env(e, "foot_touchdowns");
  return impl_->td_out.data() + std::size_t(e) * impl_->nfoot;
}
const float* Engine::foot_touchdown_air(int e) const {
  impl_->check_env(e, "foot_touchdown_air");
  return impl_->tda_out.data() + std::size_t(e) * impl_->nfoot;
}
const float* Engine::scan_heights(int e) const {
  impl_->check_env(e, "scan_heights");
  return impl_->scan_out.data() + std::size_t(e) * impl_->nscan;
}
int Engine::contacts(int e) const {
  impl_->check_env(e, "contacts");
  return impl_->contacts_out[e];
}

// blob (base/sections.h): "sizes" (envs, nq, nv, contact slots, feet as int32), then per env e a
// section "env <e>": q, v, impulse, Params (mu, added_base_mass, kp, kd), foot air times as floats,
// then foot contact as bytes
std::string Engine::save_state() const {
  const EngineImpl& I = *impl_;
  base::SectionWriter w(kFormat);
  w.begin("sizes");
  w.put(I.sizes());
  std::vector<float> buf;
  for (int e = 0; e < I.n; ++e) {
    I.env_values(e, buf);
    w.begin("env " + std::to_string(e));
    w.put_array(buf.data(), buf.size());
    w.put_array(I.prev_contact.data() + std::size_t(e) * I.nfoot, std::size_t(I.nfoot));
  }
  return w.finish();
}

void Engine::load_state(std::string_view blob) {
  EngineImpl& I = *impl_;
  base::SectionReader r(blob, kFormat, "engine state");
  base::Section sizes = r.next("sizes");
  const auto saved = sizes.get<std::array<std::int32_t, 5>>();
  sizes.finish();
  const std::array<std::int32_t, 5> want = I.sizes();
  const char* names[5] = {"envs", "nq", "nv", "contact slots", "feet"};
  for (int i = 0; i < 5; ++i)
    if (saved[i] != want[i])
      sizes.fail("the blob has " + std::to_string(saved[i]) + " " + names[i] + ", this engine " + std::to_string(want[i]));
  // read and check everything before changing the engine
  const int per = I.values_per_env();
  std::vector<float> vals(std::size_t(I.n) * per);
  std::vector<std::uint8_t> contact(std::size_t(I.n) * I.nfoot);
  for (int e = 0; e < I.n; ++e) {
    base::Section env = r.next("env " + std::to_string(e));
    float* x = vals.data() + std::size_t(e) * per;
    env.get_array(x, std::size_t(per));
    env.get_array(contact.data() + std::size_t(e) * I.nfoot, std::size_t(I.nfoot));
    env.finish();
    for (int i = 0; i < per; ++i)
      if (!std::isfinite(x[i])) env.fail(I.value_name(i) + " = " + base::num_float(x[i]) + " (not finite)");
  }
  r.finish();
  for (int e = 0; e < I.n; ++e) I.set_env(e, vals.data() + std::size_t(e) * per, contact.data() + std::size_t(e) * I.nfoot);
}

EngineProfile Engine::profile() const {
  EngineProfile t;
  for (const PartScratch& p : impl_->parts) {
    const EngineProfile& a = p.prof;
    t.actuation += a.actuation, t.kinematics += a.kinematics, t.contacts += a.contacts, t.mass += a.mass;
    t.bias += a.bias, t.solve += a.solve, t.integrate += a.integrate, t.outputs += a.outputs;
    t.block_steps += a.block_steps, t.fcl_calls += a.fcl_calls;
  }
  return t;
}

void Engine::clear_profile() {
  for (PartScratch& p : impl_->parts) p.prof = EngineProfile();
}

std::size_t Engine::bytes_per_env() const {
  const EngineImpl& I = *impl_;
  std::size_t blocks = 0;
  for (const State<Lane>& s : I.state)
    blocks += sizeof(State<Lane>) + heap_bytes(s.q) + heap_bytes(s.v) + heap_bytes(s.impulse) + sizeof(Params<Lane>);
  std::size_t scratch = 0;
  for (const PartScratch& p : I.parts) {
    const StepWorkspace<Lane>& w = p.ws;
    const Workspace<Lane>& d = w.dyn;
    const Kinematics<Lane>& k = d.kin;
    scratch += sizeof(PartScratch) + heap_bytes(k.tree.X_tree) + heap_bytes(k.tree.axis) + heap_bytes(k.tree.type) +
               heap_bytes(k.tree.inertia) + heap_bytes(k.X_parent) + heap_bytes(k.X_world) + heap_bytes(k.v) +
               heap_bytes(d.dof_parent) + heap_bytes(d.a) + heap_bytes(d.c) + heap_bytes(d.f) + heap_bytes(d.pA) +
               heap_bytes(d.U) + heap_bytes(d.Ic) + heap_bytes(d.IA) + heap_bytes(d.D) + heap_bytes(d.u) +
               heap_bytes(d.qacc) + heap_bytes(w.tau) + heap_bytes(w.contacts) + heap_bytes(w.M) + heap_bytes(w.bias) +
               heap_bytes(w.vstar) + heap_bytes(w.t1) + heap_bytes(w.t2) + heap_bytes(w.J) + heap_bytes(w.MinvJt) +
               heap_bytes(w.A) + heap_bytes(w.b) + heap_bytes(w.target) + heap_bytes(w.lambda) +
               heap_bytes(w.slot_force) + heap_bytes(w.body_force) + heap_bytes(w.normal_force) +
               heap_bytes(p.target) + heap_bytes(p.force_max);
  }
  const std::size_t outputs = heap_bytes(I.q_out) + heap_bytes(I.v_out) + heap_bytes(I.tau_out) + heap_bytes(I.bfm_out) +
                              heap_bytes(I.ff_out) + heap_bytes(I.air) + heap_bytes(I.tda_out) + heap_bytes(I.scan_out) +
                              heap_bytes(I.fc_out) + heap_bytes(I.prev_contact) + heap_bytes(I.td_out) +
                              heap_bytes(I.contacts_out) + heap_bytes(I.field);
  return (blocks + scratch + outputs) / std::size_t(I.n);
}

}  // namespace sim
