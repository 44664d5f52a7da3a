// N ANYmal D envs on one terrain field stepped by Herd's physics step (sim/step.h, float), with the
// per-step aggregates `herd rollout` prints and the robustness tests check.
//
// The code path a training loop reuses: RolloutEnvs owns the per-env State and Params, one
// StepWorkspace and CollisionWorkspace per worker; policy_step() applies one action per env
// (q* = q_default + action_scale a, the task's action, SPEC 4) for `decimation` physics steps and
// fills StepStats from every physics step (the maxima) and the last one (the means).
//
// Fallen (documented here, used by the CLI and the tests): an env is fallen at a physics step when
//   - its base touches the terrain: a contact slot of the base body (body 0) with a positive normal
//     force or a penetration (depth > 0), the task's termination (SPEC 4), or
//   - its base is below fall_height above the terrain under it (0.2 m; standing is ~0.5 m), or
//   - its base is tilted beyond fall_tilt from upright (the base z axis's world z below cos 60 deg:
//     lying on its side or back).
// StepStats::fallen counts the envs fallen at the last physics step of the policy step;
// fallen_ever latches (an env that fell once stays counted; there are no resets in a rollout).
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sim/collision.h"
#include "sim/heightfield.h"
#include "sim/model.h"
#include "sim/step.h"
#include "terrain/layout.h"

namespace rl {

enum class RolloutAction { Zero, Random };
// "zero" | "random"; anything else throws std::invalid_argument naming the value
RolloutAction parse_rollout_action(const std::string& name);

struct RolloutConfig {
  sim::SimParams sim;          // dt, solver, contact, gravity, motor limits
  double kp = 80.0;            // DC motor gains of every env (sim::Params)
  double kd = 2.0;
  double mu = 1.0;             // friction of every env
  double added_base_mass = 0.0;  // kg
  int decimation = 4;          // physics steps per policy step (policy dt 0.02 s)
  double action_scale = 0.5;   // q* = q_default + action_scale a (SPEC 4)
  double spawn_height = 0.6;   // base height above the spawn point, m (SPEC 1)
  double fall_height = 0.2;    // m: base closer to the terrain than this = fallen
  double fall_tilt = 1.0471975511965976;  // rad (60 deg): base tilted beyond this = fallen
};

// key=value over RolloutConfig: dt, solver.iterations, solver.erp, solver.slop, contact.margin,
// contact.body_slots, contact.sphere_contacts, gravity.x|y|z, motor.saturation, motor.effort, motor.vmax, kp, kd, mu,
// added_base_mass, decimation, action_scale, spawn_height, fall_height, fall_tilt.
// Throws std::invalid_argument naming the key (unknown key, or not key=value) or the value
// (not a number, or out of range: checked with sim::check_sim_params and check_rollout_config).
void apply_override(RolloutConfig& c, const std::string& key_value);
void check_rollout_config(const RolloutConfig& c);

// aggregates over the envs of one policy step
struct StepStats {
  double t = 0.0;                  // s since the start
  double base_z_mean = 0.0;        // base height above the terrain under the base, m (finite envs)
  double base_z_min = 0.0;
  double contacts_mean = 0.0;      // slots with a positive normal force, per env (last physics step)
  double normal_force_mean = 0.0;  // sum of the normal forces per env, N (last physics step)
  double max_penetration = 0.0;    // deepest active contact over the policy step's physics steps, m
  double max_foot_penetration = 0.0;  // the same over the foot slots only
  int nan_count = 0;               // envs with a non-finite q or v
  int fallen = 0;                  // envs fallen at the last physics step (see above)
  int fallen_ever = 0;             // envs fallen at any physics step so far
};

class RolloutEnvs {
 public:
  // n envs on field hf (kept by reference: it must outlive this)
  RolloutEnvs(const sim::Model& m, const RolloutConfig& c, const sim::Heightfield& hf, int n);

  // the bytes one env of a rollout holds (its State, flags and action), to refuse a count that
  // cannot fit before anything is allocated
  static double bytes_per_env(const sim::Model& m, const RolloutConfig& c);

  int size() const { return int(state_.size()); }
  const sim::Model& model() const { return m_; }
  const RolloutConfig& config() const { return c_; }
  const std::vector<double>& default_angles() const { return q_default_; }

  // env e at rest at the default pose, base at (x, y, z) with quaternion (w, x, y, z)
  void reset(int e, double x, double y, double z, const double quat[4] = nullptr);
  // every env at a spawn of key (in env order from rng), upright, its base spawn_height above the
  // highest terrain under the robot's footprint (footprint_ground), so no foot starts inside the
  // ground (on rough ground or beside a step the spawn point's own height would bury a foot)
  void reset_all(const terrain::TerrainSet& set, terrain::TerrainKey key, std::mt19937_64& rng);

  // one policy step: actions (n x njnt, in [-1, 1] nominally) -> q* for `decimation` physics steps;
  // returns the aggregates (t advanced by decimation dt)
  StepStats policy_step(const float* actions);

  const sim::State<float>& state(int e) const { return state_[e]; }
  sim::State<float>& state(int e) { return state_[e]; }
  bool fallen(int e) const { return fallen_now_[e] != 0; }
  bool fallen_ever(int e) const { return fallen_ever_[e] != 0; }
  double time() const { return t_; }
  // base height of env e above the terrain under its base, m (NaN when its base position is not finite)
  double base_height(int e) const;

 private:
  void physics_step(sim::State<float>& s);  // one sim::step towards target_

  const sim::Model& m_;
  RolloutConfig c_;
  const sim::Heightfield& hf_;
  sim::ContactLayout lay_;
  sim::Params<float> params_;
  std::vector<sim::State<float>> state_;
  sim::StepWorkspace<float> ws_;
  sim::CollisionWorkspace cws_;
  std::vector<double> q_default_;
  std::vector<int> foot_slot_;          // every sphere slot of a foot (sphere_contacts per foot)
  std::vector<float> target_;           // njnt
  std::vector<char> fallen_now_, fallen_ever_, dead_;  // dead: non-finite, no longer stepped
  double t_ = 0.0;
  long physics_steps_ = 0;  // since the last reset_all (t = physics_steps dt)
};

// the highest terrain vertex within 0.7 x 0.5 m (half sizes) of (x, y): ANYmal D's footprint
double footprint_ground(const sim::Heightfield& hf, double x, double y);

// the whole rollout of `herd rollout`: n envs on (key) for `seconds`, actions zero or uniform
// random in [-1, 1] from seed; calls out(stats, envs) after every policy step
struct RolloutRun {
  terrain::TerrainKey key;
  int envs = 1;
  double seconds = 1.0;
  RolloutAction action = RolloutAction::Zero;
  std::uint64_t seed = 1;
};
template <class Out>
void run_rollout(const sim::Model& m, const RolloutConfig& c, const terrain::TerrainSet& set,
                 const RolloutRun& r, Out&& out) {
  RolloutEnvs envs(m, c, set.field(r.key), r.envs);
  std::mt19937_64 rng(r.seed);
  envs.reset_all(set, r.key, rng);
  std::vector<float> a(std::size_t(r.envs) * m.njnt, 0.0f);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const double policy_dt = c.decimation * c.sim.dt;
  const long steps = long(r.seconds / policy_dt + 0.5);
  for (long k = 0; k < steps; ++k) {
    if (r.action == RolloutAction::Random)
      for (float& x : a) x = u(rng);
    out(envs.policy_step(a.data()), envs);
  }
}

}  // namespace rl
