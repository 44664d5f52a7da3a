// The velocity-tracking locomotion task of LP-ACRL (SPEC §4) for N ANYmal D envs.
//
// One policy step (Locomotion::step), per env:
//   action     q* = q_default + action_scale a (a = the raw policy output, also "last action")
//   physics    one rl::Physics step of every env: `decimation` physics steps through the DC motor
//              with contact bookkeeping per physics step (foot air time, base contact, thigh/shank
//              contacts); then per env, in parallel:
//   reward     each SPEC §4 term times its weight times the policy dt; per-term episode sums
//   done       terminated (base contact) or time-out (episode_length_s); the time-out flag is set
//              only when the episode was not terminated at the same step (time-outs bootstrap)
//   reset      finished envs take a new task from the TaskSource, a command drawn uniformly inside
//              the task's |cmd| intervals with a uniform random sign, a spawn of the task's terrain
//   pushes     (IsaacLab's interval event, after the reward) every push interval (uniform in
//              [10, 15] s, per env) the base's world x-y velocity gets +- push_vel (uniform)
//   observe    SPEC §4's order, IsaacLab's uniform noise; the height scan when enabled
// Randomness is per env (a splitmix64 stream seeded from (seed, global env index)), so results do not
// depend on the number of threads or of ranks. The rl module knows no curriculum: task ids and command intervals come
// from the TaskSource the caller (tools/) implements.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "rl/ppo/symmetry.h"
#include "sim/kinematics.h"
#include "sim/model.h"
#include "terrain/layout.h"

namespace base {
class ThreadPool;
}

namespace rl {

// weights of SPEC §4's reward terms (the paper's); each term = weight * definition * policy dt
struct RewardWeights {
  double track_lin_vel_xy = 1.0;     // phi(v*_xy - v_xy)
  double track_ang_vel_z = 0.5;      // phi(w*_z - w_z)
  double lin_vel_z = 4.0;            // -v_z^2
  double ang_vel_xy = 0.05;          // -|w_xy|^2
  // the paper's "joint motion" -|qddot|^2 - |qdot|^2 at 0.001 is split in two weights: with qddot in
  // rad/s^2 (finite difference over the policy dt) 0.001 |qddot|^2 is ~1e4 x the tracking reward under
  // the initial policy and PPO cannot learn (measured: -25 vs +0.01 per second of episode). The
  // acceleration takes legged_gym / IsaacLab's dof_acc_l2 weight, the velocity keeps the paper's.
  double joint_acc = 2.5e-7;         // -|qddot|^2 (IsaacLab's dof_acc_l2)
  double joint_vel = 0.001;          // -|qdot|^2 (the paper's weight)
  double joint_torque = 0.00002;     // -|tau|^2
  // the paper's 0.25 on |a_t - a_{t-1}|^2 is 25 x legged_gym / IsaacLab's action_rate_l2 (0.01): with
  // the initial std 1.0 it was -0.6 to -1.1 per second of episode against +0.005 to +0.06 of tracking
  // over iterations 5-10 (1024 envs) and the summed reward fell with every step lived; 0.01 here.
  double action_rate = 0.01;         // -|a_t - a_{t-1}|^2 (IsaacLab's action_rate_l2)
  double collisions = 0.001;         // -(thigh and shank bodies in contact)
  double feet_air_time = 2.0;        // sum over touchdowns of (t_air - air_time_target)
  // not in the paper's table: legged_gym's ANYmal flat "orientation" (-5) / IsaacLab's
  // flat_orientation_l2; 0 (off) by default
  double flat_orientation = 0.0;     // -|g_xy|^2 (projected gravity in the base frame)
  // not in the paper's table: IsaacLab's feet_slide (its humanoid tasks), 0 (off) by default
  double feet_slide = 0.0;           // -sum over feet in contact of |v_xy| of the foot centre (m/s)
  // not in the paper's table: IsaacLab's foot_clearance_reward (its Spot task), 0 (off) by default:
  //   exp(-sum_f (h_f - h*)^2 tanh(k |v_xy,f|) / std), h_f the foot centre's height above the ground
  double foot_clearance = 0.0;
};

enum RewardTerm {
  kTrackLinVelXy, kTrackAngVelZ, kLinVelZ, kAngVelXy, kJointAcc, kJointVel, kJointTorque, kActionRate,
  kCollisions, kFeetAirTime, kFlatOrientation, kFeetSlide, kFootClearance, kNumRewardTerms
};
// the config key and log name of a term (IsaacLab's spelling where it has the term)
const char* reward_term_name(int term);

// IsaacLab's uniform observation noise U(-n, n) per entry (velocity_env_cfg.py)
struct ObsNoise {
  bool enabled = true;
  double lin_vel = 0.1, ang_vel = 0.2, gravity = 0.05, joint_pos = 0.01, joint_vel = 1.5, height = 0.1;
};

// domain randomization, drawn per env once at start-up (IsaacLab's "startup" events), pushes per
// interval. Friction: legged_gym's range (IsaacLab's velocity task keeps 0.8 static / 0.6 dynamic).
struct Randomization {
  double friction_lo = 0.5, friction_hi = 1.25;
  double added_mass_lo = -5.0, added_mass_hi = 5.0;   // kg at the base CoM
  bool push = true;
  double push_interval_lo = 10.0, push_interval_hi = 15.0;  // s
  double push_vel = 0.5;                                     // m/s, x and y each in [-v, v]
};

struct LocomotionConfig {
  double episode_length_s = 20.0;
  double physics_dt = 0.005;
  int decimation = 4;                 // physics steps per policy step (policy dt 0.02)
  double action_scale = 0.5;
  bool height_scan = false;           // 323 observations with it, 48 without
  double kp = 80.0, kd = 2.0;         // DC motor gains (SPEC §1)
  double base_contact_threshold = 1.0;  // N: a contact force on the base above it terminates (IsaacLab)
  double collision_threshold = 1.0;     // N: a thigh/shank body contact force above it counts
  double foot_contact_threshold = 1.0;  // N: a foot is in contact above it (air time)
  double air_time_target = 0.5;         // s, the air-time reward's offset
  double air_time_min_command = 0.1;    // m/s: the air-time reward is 0 below this |v*_xy| (IsaacLab)
  // the foot-clearance term's target height h* of the foot sphere's centre above the ground (m), its
  // std and its tanh gain on the foot's x-y speed (1/(m/s)); IsaacLab's Spot: 0.1 (of the foot frame), 0.05, 2
  double foot_clearance_target = 0.1;
  double foot_clearance_std = 0.05;
  double foot_clearance_tanh = 2.0;
  // the foot-clearance term's form: false, IsaacLab's (one exp over the feet's summed errors, so feet
  // that do not move earn the full weight) or true, per moving foot under a moving command (|v*_xy| above
  // air_time_min_command): (1/4) sum_f tanh(k |v_xy,f|) exp(-(h_f - h*)^2 / std), 0 for still feet
  bool foot_clearance_swing = false;
  // how touchdowns are counted for the air-time reward: "policy_step" (legged_gym, the code base of
  // the paper's reward table: foot contact read once per policy step, OR-ed with the previous step's,
  // so lifts of one policy step do not count) or "physics_step" (IsaacLab's ContactSensor: every
  // physics step, every touchdown). With the paper's weight 2 the physics-rate count turns the feet's
  // micro-lifts under action noise into the largest penalty (-0.5 per second, 4096 envs, it. 40-60)
  std::string air_time_mode = "policy_step";
  bool random_yaw = true;             // spawn yaw uniform in [-pi, pi)
  // legged_gym's only_positive_rewards: the step's summed reward is clipped at 0 (the per-term
  // episode sums are kept unclipped); off by default (the paper does not say)
  bool only_positive_rewards = false;
  // Hwangbo et al. 2019 (Sci. Robotics 4, "Learning agile and dynamic motor skills for legged
  // robots"): a curriculum factor k on the cost terms (every term but the two tracking terms; the air
  // time too, a cost while the action noise makes the feet touch down after short lifts),
  // k_i = start^(rate^i) at PPO iteration i, so the costs grow from start toward their full weight;
  // start 1 (the default) is off. The trainer sets k each iteration (penalty_scale below).
  double penalty_scale_start = 1.0;
  double penalty_scale_rate = 1.0;
  // the per-episode score the curricula read, always at penalty_scale 1: "reward" (every term, the
  // paper's episodic reward) or "tracking" (the two velocity-tracking terms, docs/recipe.md#curriculum-signal)
  std::string curriculum_signal = "reward";
  // the stepper behind rl::Physics: "engine" (sim::Engine, SIMD lanes, one lane = one env) or
  // "scalar" (sim::step<float> per env, the reference the engine equals bit for bit)
  std::string physics = "engine";
  RewardWeights rewards;
  ObsNoise noise;
  Randomization randomization;
};

// throws std::invalid_argument naming the key (env.<key>) and the value
void validate(const LocomotionConfig& c);

// |command| interval of one axis, the sign drawn uniformly; with random_sign false the command is
// uniform in [lo, hi] as given (play: a fixed signed command with lo = hi)
struct CommandRange {
  double lo = 0.0, hi = 0.0;
  bool random_sign = true;
};
// what a task id means to the env: |v_x*|, |v_y*|, |w_z*| intervals and its terrain
struct TaskInfo {
  std::array<CommandRange, 3> command;
  terrain::TerrainKey terrain;
};

// the owner of the task distribution (rl/runner wires a curriculum behind it); called serially
class TaskSource {
 public:
  virtual ~TaskSource() = default;
  virtual int next_task(int env) = 0;
  virtual TaskInfo task_info(int task) const = 0;
  // before the k next_task calls of a reset() (k = N) or of a step (k = the envs that finished), made
  // in env order; called at every reset and step, k = 0 too (a data-parallel source places its
  // stream among the ranks' draws there)
  virtual void begin_draws(int k) { (void)k; }
  // after them
  virtual void end_draws() {}
};

// ---- the per-env maths, as pure functions (tested on hand-built cases) ----

inline constexpr int kNumActions = 12;
inline constexpr int kNumProprio = 48;
int num_observations(const LocomotionConfig& c);  // 48 or 48 + 275

// one env's observation before noise, in SPEC §4's order
struct ObsInput {
  std::array<double, 3> lin_vel_b{}, ang_vel_b{}, gravity_b{}, command{};
  std::array<double, 12> joint_pos_rel{}, joint_vel{}, last_action{};
  const float* height = nullptr;  // 275 height-scan values when the config has the scan
};
// writes num_observations(c) values; noise: U(-n, n) per entry from `uniform` (a [0, 1) source)
void write_observation(const LocomotionConfig& c, const ObsInput& in, float* out);
// adds the noise in place, drawing one uniform per entry in order
template <class Uniform>
void add_observation_noise(const LocomotionConfig& c, float* obs, Uniform&& uniform);

// one env's quantities of a policy step for the rewards
struct RewardInput {
  std::array<double, 3> command{};             // v*_x, v*_y, w*_z
  std::array<double, 3> lin_vel_b{}, ang_vel_b{}, gravity_b{};
  std::array<double, 12> joint_acc{}, joint_vel{}, joint_torque{}, action{}, last_action{};
  int collisions = 0;                          // thigh/shank bodies in contact
  double air_time_sum = 0.0;                   // sum over feet touching down of (t_air - target)
  double feet_slide = 0.0;                     // sum over feet in contact of |v_xy| of the foot centre, m/s
  double foot_clearance = 0.0;                 // sum_f (h_f - h*)^2 tanh(k |v_xy,f|), m^2
  double foot_swing = 0.0;                     // (1/4) sum_f tanh(k |v_xy,f|) exp(-(h_f - h*)^2 / std)
  double penalty_scale = 1.0;                  // the cost terms' curriculum factor k
};
// out[t] = weight_t * term_t * dt for every term (times in.penalty_scale for the cost terms);
// full_weight (optional) gets the step's curriculum signal at penalty_scale 1 (env.curriculum_signal's
// terms), summed in term order
void reward_terms(const LocomotionConfig& c, const RewardInput& in, double dt,
                  std::array<double, kNumRewardTerms>& out, double* full_weight = nullptr);
// each foot sphere's centre (world) and |v_xy| of it, LF, RF, LH, RH (foot_geoms,
// robot::anymal_d_foot_geoms), from q and v (sim's conventions) through forward kinematics into k:
// what the feet_slide and foot_clearance terms read
struct FootMotion {
  std::array<sim::Vec3<double>, 4> centre;
  std::array<double, 4> speed_xy;
};
FootMotion foot_motion(const sim::Model& m, const std::array<int, 4>& foot_geoms, sim::Kinematics<double>& k,
                       const double* q, const double* v);
// the cost terms' factor at PPO iteration i: penalty_scale_start^(penalty_scale_rate^i)
double penalty_scale(const LocomotionConfig& c, int64_t iteration);

// foot air time (IsaacLab's ContactSensor track_air_time) per physics step, in float as the engine
// keeps it: a foot in contact ends its air phase; touchdowns and the air time they ended accumulate
// per foot until the caller clears them (once per policy step). The air-time reward is
// touchdown_air - touchdowns * air_time_target, summed over the feet.
struct FeetAirTime {
  std::array<float, 4> air{};            // s in the air so far (0 while in contact)
  std::array<bool, 4> contact{};         // contact at the last update
  std::array<int, 4> touchdowns{};       // since the last clear
  std::array<float, 4> touchdown_air{};  // s: summed air time of those touchdowns (the touchdown step counts as air)
  void update(const std::array<bool, 4>& in_contact, float dt);
  void clear_touchdowns() { touchdowns = {}, touchdown_air = {}; }
};

// legged_gym's feet air time (legged_robot.py _reward_feet_air_time), once per policy step:
//   filt = contact | last_contact; first = (air > 0) & filt; air += dt;
//   reward sum = sum_f (air_f - target) first_f;  air *= !filt
struct FeetAirTimeFiltered {
  std::array<float, 4> air{};
  std::array<uint8_t, 4> last_contact{};
  // returns the step's sum over first contacts of (air - target)
  double update(const std::array<bool, 4>& contact, float dt, double target);
};

// the mirror about the base's x-z plane (left <-> right): for each joint, its mirror joint (LF_x <->
// RF_x, LH_x <-> RH_x) and the sign s of q' = s q, from the joint axes at q = 0 (a mirrored rotation
// turns the other way about the mirrored axis); throws std::invalid_argument naming the joint when a
// joint has no mirror or its axis does not mirror its pair's
std::vector<std::pair<int, float>> joint_mirror(const sim::Model& m);
// PPO's mirror maps (ppo.symmetry) of the task's observations (SPEC §4's order; the height scan's
// point at (x, -y)) and actions; throws when the default pose is not mirror-symmetric
Symmetry locomotion_symmetry(const LocomotionConfig& c, const sim::Model& m);

// world <- base rotation of a quaternion (w, x, y, z) applied transposed: R^T x
std::array<double, 3> rotate_to_base(const double* quat_wxyz, const std::array<double, 3>& x_world);

// what a finished episode was
struct EpisodeRecord {
  int env = 0, task = 0;
  int length = 0;                  // policy steps lived (a partial episode's from its random start)
  bool terminated = false, time_out = false;
  double reward = 0.0;             // sum of the step rewards as PPO got them (clipped if only_positive_rewards)
  double full_weight_reward = 0.0; // the curricula's score: env.curriculum_signal's terms at penalty_scale 1 (same clip)
  bool partial = false;            // started mid-way by randomize_episode_lengths (init_at_random_ep_len)
  bool blown_up = false;           // ended by a blow-up (terminated too); its last step adds nothing to the sums
  std::array<double, kNumRewardTerms> terms{};
  std::array<double, 3> command{};
};

// what one env did in the last policy step (before a reset): for play / eval statistics
struct StepTrace {
  int task = 0;
  std::array<double, 3> command{};
  std::array<double, 3> lin_vel_b{}, ang_vel_b{};
  bool done = false, terminated = false;
};

// a state entry faster than this (m/s or rad/s, far beyond any motion of the robot) has blown up
inline constexpr double kBlowUpSpeed = 1e3;

struct LocomotionImpl;

class Locomotion {
 public:
  // the TaskSource and pool must outlive the task; terrain must hold every task's terrain key. The
  // envs are stepped, scored, reset and observed on pool (results do not depend on its size).
  // first_env: the global index of env 0 (a rank's envs of a data-parallel run): env e's random
  // stream is that of env first_env + e
  Locomotion(const LocomotionConfig& c, const sim::Model& m, const terrain::TerrainSet& terrain,
             int num_envs, uint64_t seed, TaskSource& source, base::ThreadPool& pool, int first_env = 0);
  // as above on a pool of the task's own with num_threads threads (tests, small tools)
  Locomotion(const LocomotionConfig& c, const sim::Model& m, const terrain::TerrainSet& terrain,
             int num_envs, uint64_t seed, TaskSource& source, int num_threads = 1);
  ~Locomotion();
  Locomotion(const Locomotion&) = delete;
  Locomotion& operator=(const Locomotion&) = delete;

  int num_envs() const;
  int num_obs() const;
  int num_actions() const { return kNumActions; }
  double policy_dt() const;
  int max_episode_length() const;  // policy steps
  const LocomotionConfig& config() const;

  // every env: a new task, a reset, its observation
  void reset();
  // rsl_rl's init_at_random_ep_len: every env's episode step counter uniform in [0, max length)
  // (from its own stream), so the first time-outs spread over an episode's length; pushes stay due
  // at their interval from now
  void randomize_episode_lengths();
  // one policy step with actions (12 x N, column-major: env n at actions + 12 n)
  void step(const float* actions);

  const float* observations() const;   // num_obs x N
  const float* rewards() const;        // N
  const double* full_weight_rewards() const;  // N: the last step's curriculum signal at penalty_scale 1 (same clip)
  const uint8_t* dones() const;        // N
  const uint8_t* time_outs() const;    // N
  const std::vector<EpisodeRecord>& finished() const;  // episodes that ended in the last step
  // N: 1 when the env blew up in the last step (a q or v entry not finite, a v entry beyond
  // kBlowUpSpeed, or a reward term not finite): it was terminated, handed reward 0 and reset alone
  const uint8_t* blown_up() const;
  // what blew up in env's last step, e.g. "v[9] = 1.6e+04" or "reward term joint_vel = nan"
  std::string blow_up_cause(int env) const;
  const StepTrace& trace(int env) const;
  int task(int env) const;
  int episode_length(int env) const;
  // base height of env in the world (q[2]; on uneven ground not the height above it)
  double base_height(int env) const;
  // env's generalized position (nq = 19: base position, quaternion w x y z, 12 joints) and velocity
  // (nv = 18: base linear in the world, angular in the base frame, 12 joints)
  const float* q(int env) const;
  const float* v(int env) const;
  // env's start-up randomization as drawn: friction coefficient and added base mass (kg)
  double friction(int env) const;
  double added_base_mass(int env) const;
  // the field env stands on
  const sim::Heightfield& field(int env) const;

  // overwrite one env's base linear velocity (world frame), e.g. a push from a test or a tool
  void set_base_velocity(int env, const std::array<double, 3>& v_world);
  // the cost terms' curriculum factor for the steps that follow (1 until set; see penalty_scale_start)
  void set_penalty_scale(double k);
  double penalty_scale() const;

  // every env's state, RNG and episode bookkeeping as a section blob (base/sections.h); load_state
  // throws std::runtime_error on a blob of another version, size or layout, and then changes nothing
  std::string save_state() const;
  void load_state(const std::string& blob);

 private:
  std::unique_ptr<LocomotionImpl> impl_;
};

template <class Uniform>
void add_observation_noise(const LocomotionConfig& c, float* obs, Uniform&& uniform) {
  if (!c.noise.enabled) return;
  const ObsNoise& n = c.noise;
  // per block of SPEC §4's order: (size, amplitude); the command and last action get none
  const std::array<std::pair<int, double>, 8> blocks = {{{3, n.lin_vel}, {3, n.ang_vel}, {3, n.gravity},
                                                         {3, 0.0}, {12, n.joint_pos}, {12, n.joint_vel},
                                                         {12, 0.0}, {c.height_scan ? 275 : 0, n.height}}};
  int i = 0;
  for (const auto& [size, amp] : blocks)
    for (int k = 0; k < size; ++k, ++i)
      if (amp > 0.0) obs[i] += float(amp * (2.0 * uniform() - 1.0));
}

}  // namespace rl
