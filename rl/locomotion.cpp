// The batched locomotion task: per-env resets, the policy step, observations, the saved state.
#include "rl/locomotion.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/finite.h"
#include "base/format.h"
#include "base/sections.h"
#include "base/thread_pool.h"
#include "robot/anymal_d.h"
#include "rl/locomotion_physics.h"
#include "terrain/height_scan.h"

namespace rl {

// ---- the batched task ----

namespace {

// splitmix64 (Steele et al. 2014): 8 bytes of state per env
struct EnvRng {
  uint64_t s = 0;
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

// per-env bookkeeping besides the physics state (plain data: saved byte for byte)
struct EnvBook {
  int task = 0;
  int length = 0;      // policy steps of the current episode
  int push_next = 0;   // episode step of the next push
  int32_t start = 0;   // the step counter at the episode's start (randomize_episode_lengths), in the padding before command
  double command[3] = {0, 0, 0};
  double last_action[12] = {};
  double last_joint_vel[12] = {};
  double sums[kNumRewardTerms] = {};
  double reward_sum = 0.0;   // the step rewards as handed to PPO
  double full_weight_sum = 0.0;  // the step rewards at penalty_scale 1 (the curricula's signal)
  int32_t partial = 0;       // 1: started mid-way by randomize_episode_lengths
  FeetAirTimeFiltered feet;  // legged_gym's air time (air_time_mode policy_step)
  EnvRng rng;
};

// the first entry that blew up in an env's step: kind 'q' or 'v' (state) or 'r' (reward term)
struct BlowUp {
  char kind = 0;
  int index = 0;
  double value = 0.0;
};

// the saved state's format; its versions before 6 were laid out before the sections
constexpr base::RetiredVersion kRetiredStates[] = {
    {3, "written by a Herd before the feet_slide reward term and four foot contact slots (17 Dec): start a new "
        "run, or resume with the Herd that wrote it", "HERDLOCO3"},
    {4, "written by a Herd before the curricula read the full-weight episode reward (21 Dec): start a new run, "
        "or resume with the Herd that wrote it", "HERDLOCO4"},
    {5, "written by a Herd before the saved states shared one section format (21 Dec): start a new run, or "
        "resume with the Herd that wrote it", "HERDLOCO5"}};
constexpr base::SectionFormat kStateFormat{"HERDLOC\n", 6, "a locomotion state", kRetiredStates};

}  // namespace

struct LocomotionImpl {
  LocomotionConfig cfg;
  const terrain::TerrainSet* terrain;
  TaskSource* source;
  int n, nobs;
  uint64_t seed;
  bool air_policy_step;  // cfg.air_time_mode == "policy_step", read once
  double penalty_k = 1.0;  // the cost terms' curriculum factor (set by the trainer)
  std::unique_ptr<base::ThreadPool> own_pool;  // without a given pool
  base::ThreadPool& pool;  // the physics, rewards, resets and observations per env
  const sim::Model* model;
  std::array<int, 4> foot_geoms;                // LF, RF, LH, RH sphere geoms (feet_slide)
  std::vector<sim::Kinematics<double>> kin;     // per pool part: the feet_slide term's kinematics
  Physics phys;
  terrain::HeightScan scan;
  std::vector<double> q_default;
  std::array<std::array<double, 2>, 4> foot_xy;  // the feet's x-y in the base frame at the default pose
  std::vector<EnvBook> book;
  std::vector<float> obs, rew, targets;
  std::vector<double> rew_full;  // the last step's rewards at penalty_scale 1
  std::vector<uint8_t> done, timeout, term, blown;
  std::vector<BlowUp> blow_ups;  // per env: the cause of its last blow-up
  std::vector<StepTrace> traces;
  std::vector<EpisodeRecord> finished;

  // given null: a pool of its own with `threads` threads
  LocomotionImpl(const LocomotionConfig& c, const sim::Model& m, const terrain::TerrainSet& t, int num_envs,
                 uint64_t sd, TaskSource& src, base::ThreadPool* given, int threads, int first_env = 0)
      : cfg(c), terrain(&t), source(&src), n(num_envs), nobs(num_observations(c)), seed(sd),
        air_policy_step(c.air_time_mode == "policy_step"),
        own_pool(given ? nullptr : std::make_unique<base::ThreadPool>(std::max(1, threads))),
        pool(given ? *given : *own_pool), model(&m), foot_geoms(robot::anymal_d_foot_geoms(m)),
        kin(size_t(pool.size()), sim::Kinematics<double>(m)), phys(m, c, num_envs, pool, first_field(t).res()),
        q_default(robot::anymal_d_default_joint_angles(m)), book(num_envs), obs(size_t(nobs) * num_envs),
        rew(num_envs), targets(size_t(num_envs) * kNumActions), rew_full(num_envs), done(num_envs), timeout(num_envs),
        term(num_envs), blown(num_envs), blow_ups(num_envs), traces(num_envs) {
    finished.reserve(n);
    {
      std::vector<double> q(size_t(m.nq), 0.0), v(size_t(m.nv), 0.0);
      q[3] = 1.0;
      std::copy(q_default.begin(), q_default.end(), q.begin() + 7);
      const FootMotion fm = foot_motion(m, foot_geoms, kin[0], q.data(), v.data());
      for (int f = 0; f < 4; ++f) foot_xy[f] = {fm.centre[f].x, fm.centre[f].y};
    }
    for (int e = 0; e < n; ++e) {
      book[e].rng.s = seed * 0x2545f4914f6cdd1dULL + uint64_t(first_env + e) * 0x9e3779b97f4a7c15ULL + 1;
      // start-up randomization: friction, added base mass
      const Randomization& r = cfg.randomization;
      const double mu = book[e].rng.uniform(r.friction_lo, r.friction_hi);
      const double mass = book[e].rng.uniform(r.added_mass_lo, r.added_mass_hi);
      phys.set_params(e, float(mu), float(mass));
    }
  }

  static const sim::Heightfield& first_field(const terrain::TerrainSet& t) {
    if (t.keys().empty()) throw std::invalid_argument("rl::Locomotion: the terrain set has no field");
    return t.field(t.keys()[0]);
  }

  std::array<int32_t, 4> sizes() const { return {n, nobs, kNumRewardTerms, int32_t(sizeof(EnvBook))}; }
  static_assert(offsetof(EnvBook, command) == 16, "EnvBook's start fills the padding: saved states keep their layout");
  double dt() const { return cfg.physics_dt * cfg.decimation; }
  int max_len() const { return int(std::lround(cfg.episode_length_s / dt())); }

  // f(lo, hi) over the pool's fixed partition of the envs
  template <class F>
  void parallel(F&& f) {
    auto fn = [&f](int, int lo, int hi) { f(lo, hi); };
    pool.run(n, fn);
  }

  // a new episode of env e on its (already chosen) task
  void reset_env(int e) {
    EnvBook& b = book[e];
    const TaskInfo info = source->task_info(b.task);
    for (int a = 0; a < 3; ++a) {
      const double mag = b.rng.uniform(info.command[a].lo, info.command[a].hi);
      const bool flip = info.command[a].random_sign && b.rng.uniform() < 0.5;
      b.command[a] = flip ? -mag : mag;
    }
    b.length = 0;
    b.start = 0;
    const Randomization& r = cfg.randomization;
    b.push_next = int(std::lround(b.rng.uniform(r.push_interval_lo, r.push_interval_hi) / dt()));
    std::fill(std::begin(b.last_action), std::end(b.last_action), 0.0);
    std::fill(std::begin(b.last_joint_vel), std::end(b.last_joint_vel), 0.0);
    std::fill(std::begin(b.sums), std::end(b.sums), 0.0);
    b.reward_sum = 0.0;
    b.full_weight_sum = 0.0;
    b.partial = 0;
    b.feet = FeetAirTimeFiltered{};
    // spawn: uniform in the terrain's spawn square, base at spawn height above the surface
    const double half = terrain->spawn_half_extent(info.terrain);
    const double x = b.rng.uniform(-half, half), y = b.rng.uniform(-half, half);
    const sim::Heightfield& hf = terrain->field(info.terrain);
    const double yaw = cfg.random_yaw ? b.rng.uniform(-M_PI, M_PI) : 0.0;
    // the spawn height above the highest ground under the base and the feet (rough ground would
    // otherwise hold a foot inside a bump)
    double ground = hf.height(x, y);
    const double cy = std::cos(yaw), sy = std::sin(yaw), fr = robot::anymal_d_foot_radius;
    for (const auto& [fx, fy] : foot_xy) {
      const double wx = x + cy * fx - sy * fy, wy = y + sy * fx + cy * fy;
      ground = std::max(ground, double(hf.height_range(wx - fr, wy - fr, wx + fr, wy + fr).hi));
    }
    const double z = ground + robot::anymal_d_spawn_height;
    float q[7 + kNumActions] = {float(x), float(y), float(z), float(std::cos(0.5 * yaw)), 0.0f, 0.0f,
                                float(std::sin(0.5 * yaw))};
    for (int j = 0; j < kNumActions; ++j) q[7 + j] = float(q_default[j]);
    phys.set_field(e, &hf);
    phys.reset(e, q);
  }

  void observe(int e) {
    EnvBook& b = book[e];
    const float* q = phys.q(e);
    const float* v = phys.v(e);
    const double quat[4] = {q[3], q[4], q[5], q[6]};
    ObsInput in;
    in.lin_vel_b = rotate_to_base(quat, {v[0], v[1], v[2]});
    in.ang_vel_b = {v[3], v[4], v[5]};
    in.gravity_b = rotate_to_base(quat, {0.0, 0.0, -1.0});
    in.command = {b.command[0], b.command[1], b.command[2]};
    for (int j = 0; j < 12; ++j) {
      in.joint_pos_rel[j] = q[7 + j] - q_default[j];
      in.joint_vel[j] = v[6 + j];
      in.last_action[j] = b.last_action[j];
    }
    float hs[275];
    if (cfg.height_scan) {
      const double yaw = terrain::yaw_of_quat(q[3], q[4], q[5], q[6]);
      scan.scan(*phys.field(e), double(q[0]), double(q[1]), double(q[2]), yaw, hs);
      in.height = hs;
    }
    float* o = obs.data() + size_t(e) * nobs;
    write_observation(cfg, in, o);
    add_observation_noise(cfg, o, [&] { return b.rng.uniform(); });
  }

  // the first state entry not finite or beyond kBlowUpSpeed, else the first reward term not finite
  BlowUp find_blow_up(const float* q, const float* v, const std::array<double, kNumRewardTerms>& r) const {
    for (int i = 0; i < phys.nq(); ++i)
      if (!std::isfinite(q[i])) return {'q', i, q[i]};
    for (int i = 0; i < phys.nv(); ++i)
      if (!(std::abs(v[i]) <= kBlowUpSpeed)) return {'v', i, v[i]};
    for (int k = 0; k < kNumRewardTerms; ++k)
      if (!std::isfinite(r[k])) return {'r', k, r[k]};
    return {};
  }

  // env e after the physics step: rewards, flags, trace
  void score_env(int part, int e, const float* a) {
    EnvBook& b = book[e];
    b.length += 1;
    const float* q = phys.q(e);
    const float* v = phys.v(e);
    const double quat[4] = {q[3], q[4], q[5], q[6]};
    RewardInput in;
    in.command = {b.command[0], b.command[1], b.command[2]};
    in.lin_vel_b = rotate_to_base(quat, {v[0], v[1], v[2]});
    in.ang_vel_b = {v[3], v[4], v[5]};
    in.gravity_b = rotate_to_base(quat, {0.0, 0.0, -1.0});
    const float* tau = phys.joint_torque(e);
    for (int j = 0; j < 12; ++j) {
      in.joint_vel[j] = v[6 + j];
      in.joint_acc[j] = (v[6 + j] - b.last_joint_vel[j]) / dt();
      in.joint_torque[j] = tau[j];
      in.action[j] = a[j];
      in.last_action[j] = b.last_action[j];
    }
    in.collisions = phys.collisions(e);
    const std::array<bool, 4> contact = phys.foot_contact(e);
    if (cfg.rewards.feet_slide != 0.0 || cfg.rewards.foot_clearance != 0.0) {
      double qd[7 + kNumActions], vd[6 + kNumActions];
      std::copy(q, q + 7 + kNumActions, qd);
      std::copy(v, v + 6 + kNumActions, vd);
      const FootMotion fm = foot_motion(*model, foot_geoms, kin[size_t(part)], qd, vd);
      const sim::Heightfield& hf = *phys.field(e);
      for (int f = 0; f < 4; ++f) {
        in.feet_slide += contact[f] ? fm.speed_xy[f] : 0.0;
        // height above the ground under the centre; off the field (NaN) the foot adds nothing
        const double h = fm.centre[f].z - double(hf.height(fm.centre[f].x, fm.centre[f].y));
        const double err = h - cfg.foot_clearance_target;
        if (!std::isfinite(h)) continue;
        const double moving = std::tanh(cfg.foot_clearance_tanh * fm.speed_xy[f]);
        // only the configured form's sum: the other one is never read
        if (cfg.foot_clearance_swing)
          in.foot_swing += 0.25 * moving * std::exp(-err * err / cfg.foot_clearance_std);
        else
          in.foot_clearance += err * err * moving;
      }
    }
    in.penalty_scale = penalty_k;
    if (air_policy_step)
      in.air_time_sum = b.feet.update(contact, float(dt()), cfg.air_time_target);
    else
      in.air_time_sum = double(phys.touchdown_air(e)) - phys.touchdowns(e) * cfg.air_time_target;
    std::array<double, kNumRewardTerms> r;
    double full = 0.0;
    reward_terms(cfg, in, dt(), r, &full);
    double total = 0;
    for (int k = 0; k < kNumRewardTerms; ++k) total += r[k];
    for (int j = 0; j < 12; ++j) b.last_action[j] = a[j], b.last_joint_vel[j] = v[6 + j];
    // a blown-up step ends the episode as a fall (reported through the trace) and adds nothing to its sums
    const BlowUp bad = find_blow_up(q, v, r);
    const bool finite = bad.kind == 0;
    blown[e] = !finite;
    if (!finite) blow_ups[e] = bad;
    if (finite)
      for (int k = 0; k < kNumRewardTerms; ++k) b.sums[k] += r[k];
    const bool terminated = phys.base_force(e) > cfg.base_contact_threshold || !finite;
    // the reward as handed out: 0 for a non-finite step, clipped at 0 under only_positive_rewards
    auto handed = [&](double x) { return finite ? (cfg.only_positive_rewards ? std::max(x, 0.0) : x) : 0.0; };
    const double given = handed(total);
    rew[e] = float(given);
    b.reward_sum += given;
    const double given_full = handed(full);
    rew_full[e] = given_full;
    b.full_weight_sum += given_full;
    term[e] = terminated;
    timeout[e] = !terminated && b.length >= max_len();
    done[e] = terminated || timeout[e];
    StepTrace& tr = traces[e];
    tr.task = b.task;
    tr.command = in.command;
    tr.lin_vel_b = in.lin_vel_b;
    tr.ang_vel_b = in.ang_vel_b;
    tr.done = done[e];
    tr.terminated = terminated;
  }

  // a push when env e's interval is due: +- push_vel on the world x-y base velocity
  void push_env(int e) {
    EnvBook& b = book[e];
    const Randomization& r = cfg.randomization;
    if (!r.push || b.length < b.push_next) return;
    const float* v = phys.v(e);
    const double dvx = b.rng.uniform(-r.push_vel, r.push_vel), dvy = b.rng.uniform(-r.push_vel, r.push_vel);
    phys.set_base_velocity(e, {float(v[0] + dvx), float(v[1] + dvy), v[2]});
    b.push_next = b.length + int(std::lround(b.rng.uniform(r.push_interval_lo, r.push_interval_hi) / dt()));
  }
};

Locomotion::Locomotion(const LocomotionConfig& c, const sim::Model& m, const terrain::TerrainSet& terrain,
                       int num_envs, uint64_t seed, TaskSource& source, base::ThreadPool& pool, int first_env) {
  validate(c);
  if (num_envs < 1) throw std::invalid_argument("num_envs = " + std::to_string(num_envs) + ": must be >= 1");
  if (first_env < 0) throw std::invalid_argument("rl::Locomotion: first env " + std::to_string(first_env) + " < 0");
  impl_ = std::make_unique<LocomotionImpl>(c, m, terrain, num_envs, seed, source, &pool, 1, first_env);
}

Locomotion::Locomotion(const LocomotionConfig& c, const sim::Model& m, const terrain::TerrainSet& terrain,
                       int num_envs, uint64_t seed, TaskSource& source, int num_threads) {
  validate(c);
  if (num_envs < 1) throw std::invalid_argument("num_envs = " + std::to_string(num_envs) + ": must be >= 1");
  impl_ = std::make_unique<LocomotionImpl>(c, m, terrain, num_envs, seed, source, nullptr, num_threads);
}
Locomotion::~Locomotion() = default;

int Locomotion::num_envs() const { return impl_->n; }
int Locomotion::num_obs() const { return impl_->nobs; }
double Locomotion::policy_dt() const { return impl_->dt(); }
int Locomotion::max_episode_length() const { return impl_->max_len(); }
const LocomotionConfig& Locomotion::config() const { return impl_->cfg; }
const float* Locomotion::observations() const { return impl_->obs.data(); }
const float* Locomotion::rewards() const { return impl_->rew.data(); }
const double* Locomotion::full_weight_rewards() const { return impl_->rew_full.data(); }
const uint8_t* Locomotion::dones() const { return impl_->done.data(); }
const uint8_t* Locomotion::time_outs() const { return impl_->timeout.data(); }
const std::vector<EpisodeRecord>& Locomotion::finished() const { return impl_->finished; }
const StepTrace& Locomotion::trace(int env) const { return impl_->traces.at(env); }
const uint8_t* Locomotion::blown_up() const { return impl_->blown.data(); }

std::string Locomotion::blow_up_cause(int env) const {
  const BlowUp& b = impl_->blow_ups.at(env);
  if (!impl_->blown.at(env)) return "";
  const std::string what = b.kind == 'r' ? std::string("reward term ") + reward_term_name(b.index)
                                         : std::string(1, b.kind) + "[" + std::to_string(b.index) + "]";
  return what + " = " + base::num(b.value);
}
int Locomotion::task(int env) const { return impl_->book.at(env).task; }
int Locomotion::episode_length(int env) const { return impl_->book.at(env).length; }
double Locomotion::base_height(int env) const { return q(env)[2]; }

const float* Locomotion::q(int env) const {
  if (env < 0 || env >= impl_->n) throw std::out_of_range("Locomotion::q: env " + std::to_string(env));
  return impl_->phys.q(env);
}
const float* Locomotion::v(int env) const {
  if (env < 0 || env >= impl_->n) throw std::out_of_range("Locomotion::v: env " + std::to_string(env));
  return impl_->phys.v(env);
}
double Locomotion::friction(int env) const { return impl_->phys.params(env)[0]; }
double Locomotion::added_base_mass(int env) const { return impl_->phys.params(env)[1]; }
const sim::Heightfield& Locomotion::field(int env) const { return *impl_->phys.field(env); }

void Locomotion::set_base_velocity(int env, const std::array<double, 3>& v) {
  if (env < 0 || env >= impl_->n) throw std::out_of_range("set_base_velocity: env " + std::to_string(env));
  impl_->phys.set_base_velocity(env, {float(v[0]), float(v[1]), float(v[2])});
}

void Locomotion::set_penalty_scale(double k) {
  if (!(std::isfinite(k) && k > 0 && k <= 1))
    throw std::invalid_argument("set_penalty_scale: " + std::to_string(k) + " outside (0, 1]");
  impl_->penalty_k = k;
}
double Locomotion::penalty_scale() const { return impl_->penalty_k; }

void Locomotion::reset() {
  LocomotionImpl& I = *impl_;
  I.source->begin_draws(I.n);
  for (int e = 0; e < I.n; ++e) I.book[e].task = I.source->next_task(e);
  I.source->end_draws();
  for (int e = 0; e < I.n; ++e) I.reset_env(e);
  I.parallel([&](int lo, int hi) {
    for (int e = lo; e < hi; ++e) I.observe(e);
  });
  I.finished.clear();
}

void Locomotion::randomize_episode_lengths() {
  LocomotionImpl& I = *impl_;
  for (EnvBook& b : I.book) {
    const int k = std::min(I.max_len() - 1, int(b.rng.uniform() * I.max_len()));
    b.push_next += k - b.length;
    b.length = k;
    b.start = k;
    b.partial = 1;
  }
}

void Locomotion::step(const float* actions) {
  LocomotionImpl& I = *impl_;
  // q* = q_default + action_scale a, then one physics step of every env
  I.parallel([&](int lo, int hi) {
    for (int e = lo; e < hi; ++e)
      for (int j = 0; j < kNumActions; ++j)
        I.targets[size_t(e) * kNumActions + j] =
            float(I.q_default[j] + I.cfg.action_scale * double(actions[size_t(e) * kNumActions + j]));
  });
  I.phys.step(I.targets.data());
  auto score = [&](int part, int lo, int hi) {
    for (int e = lo; e < hi; ++e) I.score_env(part, e, actions + size_t(e) * kNumActions);
  };
  I.pool.run(I.n, score);
  // serial: record the finished episodes, draw their next tasks (the TaskSource is not thread-safe),
  // reset them (the physics' per-env set-up is not thread-safe), push the others when due
  I.finished.clear();
  I.source->begin_draws(int(std::count_if(I.done.begin(), I.done.end(), [](uint8_t d) { return d != 0; })));
  for (int e = 0; e < I.n; ++e) {
    if (!I.done[e]) {
      I.push_env(e);
      continue;
    }
    EnvBook& b = I.book[e];
    EpisodeRecord r;
    r.env = e;
    r.task = b.task;
    r.length = b.length - b.start;  // the steps lived, as rsl_rl counts them
    r.terminated = I.term[e];
    r.time_out = I.timeout[e];
    for (int k = 0; k < kNumRewardTerms; ++k) r.terms[k] = b.sums[k];
    r.reward = b.reward_sum;
    r.full_weight_reward = b.full_weight_sum;
    r.partial = b.partial != 0;
    r.blown_up = I.blown[e] != 0;
    r.command = {b.command[0], b.command[1], b.command[2]};
    I.finished.push_back(r);
    b.task = I.source->next_task(e);
    I.reset_env(e);
  }
  I.source->end_draws();
  I.parallel([&](int lo, int hi) {
    for (int e = lo; e < hi; ++e) I.observe(e);
  });
}

// blob (base/sections.h): "sizes" (envs, observations, reward terms, env record bytes as int32),
// "book" (the EnvBook records), "obs" (the observations), "physics" (rl::Physics's own blob)
std::string Locomotion::save_state() const {
  const LocomotionImpl& I = *impl_;
  base::SectionWriter w(kStateFormat);
  w.begin("sizes");
  w.put(I.sizes());
  w.begin("book");
  w.put_array(I.book.data(), I.book.size());
  w.begin("obs");
  w.put_array(I.obs.data(), I.obs.size());
  w.begin("physics");
  w.put_string(I.phys.save_state());
  return w.finish();
}

void Locomotion::load_state(const std::string& blob) {
  LocomotionImpl& I = *impl_;
  base::SectionReader r(blob, kStateFormat, "locomotion state");
  base::Section sizes = r.next("sizes");
  const std::array<int32_t, 4> hdr = sizes.get<std::array<int32_t, 4>>();
  sizes.finish();
  if (hdr[0] != I.n || hdr[1] != I.nobs)
    sizes.fail("saved for " + std::to_string(hdr[0]) + " envs x " + std::to_string(hdr[1]) +
               " observations, this task has " + std::to_string(I.n) + " x " + std::to_string(I.nobs));
  if (hdr != I.sizes())
    sizes.fail("saved with " + std::to_string(hdr[2]) + " reward terms and " + std::to_string(hdr[3]) +
               "-byte env records, this build has " + std::to_string(kNumRewardTerms) + " and " +
               std::to_string(sizeof(EnvBook)));
  std::vector<EnvBook> book(I.n);
  std::vector<float> obs(I.obs.size());
  base::Section b = r.next("book");
  b.get_array(book.data(), book.size());
  b.finish();
  for (size_t e = 0; e < book.size(); ++e) {
    const EnvBook& k = book[e];
    const std::string env = "env " + std::to_string(e) + " ";
    std::string bad = base::first_non_finite(k.command, 3, env + "command");
    if (bad.empty()) bad = base::first_non_finite(k.last_action, 12, env + "last action");
    if (bad.empty()) bad = base::first_non_finite(k.last_joint_vel, 12, env + "last joint velocity");
    if (bad.empty()) bad = base::first_non_finite(k.sums, kNumRewardTerms, env + "reward term sum");
    if (bad.empty()) bad = base::first_non_finite(&k.reward_sum, 1, env + "reward sum");
    if (bad.empty()) bad = base::first_non_finite(&k.full_weight_sum, 1, env + "full-weight reward sum");
    if (bad.empty()) bad = base::first_non_finite(k.feet.air.data(), 4, env + "foot air time");
    if (!bad.empty()) b.fail(bad + " is not finite");
  }
  for (const EnvBook& e : book) I.source->task_info(e.task);  // throws on a task id the source lacks
  base::Section o = r.next("obs");
  o.get_array(obs.data(), obs.size());
  o.finish();
  if (const std::string bad = base::first_non_finite(obs.data(), obs.size(), "observation"); !bad.empty())
    o.fail(bad + " is not finite");
  base::Section p = r.next("physics");
  const std::string physics = p.get_string();
  p.finish();
  r.finish();
  I.phys.load_state(physics);
  for (int e = 0; e < I.n; ++e) I.phys.set_field(e, &I.terrain->field(I.source->task_info(book[e].task).terrain));
  I.book = std::move(book);
  I.obs = std::move(obs);
}

}  // namespace rl
