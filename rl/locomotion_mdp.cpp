// The per-env maths of the locomotion task (SPEC §4): config checks, observation, rewards, air time.
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "rl/locomotion.h"
#include "sim/collision.h"

namespace rl {

const char* reward_term_name(int term) {
  static const char* names[kNumRewardTerms] = {"track_lin_vel_xy_exp", "track_ang_vel_z_exp", "lin_vel_z_l2",
                                               "ang_vel_xy_l2",        "dof_acc_l2",          "dof_vel_l2",
                                               "dof_torques_l2",
                                               "action_rate_l2",       "undesired_contacts",  "feet_air_time",
                                               "flat_orientation_l2",  "feet_slide",          "foot_clearance"};
  if (term < 0 || term >= kNumRewardTerms) throw std::out_of_range("reward term " + std::to_string(term));
  return names[term];
}

namespace {

void require(bool ok, const std::string& key, double value, const char* what) {
  if (!ok) throw std::invalid_argument("env." + key + " = " + std::to_string(value) + ": " + what);
}

}  // namespace

void validate(const LocomotionConfig& c) {
  require(std::isfinite(c.episode_length_s) && c.episode_length_s > 0, "episode_length_s", c.episode_length_s, "must be > 0");
  require(std::isfinite(c.physics_dt) && c.physics_dt > 0, "physics_dt", c.physics_dt, "must be > 0");
  require(c.decimation >= 1, "decimation", c.decimation, "must be >= 1");
  require(c.episode_length_s / (c.physics_dt * c.decimation) <= 1e8, "episode_length_s", c.episode_length_s,
          "must be at most 1e8 policy steps (of physics_dt x decimation), so the step count fits an int");
  require(std::isfinite(c.action_scale) && c.action_scale > 0, "action_scale", c.action_scale, "must be > 0");
  require(std::isfinite(c.kp) && c.kp >= 0, "kp", c.kp, "must be >= 0");
  require(std::isfinite(c.kd) && c.kd >= 0, "kd", c.kd, "must be >= 0");
  require(std::isfinite(c.base_contact_threshold) && c.base_contact_threshold >= 0, "base_contact_threshold",
          c.base_contact_threshold, "must be >= 0");
  require(std::isfinite(c.collision_threshold) && c.collision_threshold >= 0, "collision_threshold",
          c.collision_threshold, "must be >= 0");
  require(std::isfinite(c.foot_contact_threshold) && c.foot_contact_threshold >= 0, "foot_contact_threshold",
          c.foot_contact_threshold, "must be >= 0");
  require(std::isfinite(c.air_time_target), "air_time_target", c.air_time_target, "must be finite");
  require(std::isfinite(c.foot_clearance_target), "foot_clearance_target", c.foot_clearance_target, "must be finite");
  require(std::isfinite(c.foot_clearance_std) && c.foot_clearance_std > 0, "foot_clearance_std", c.foot_clearance_std,
          "must be > 0");
  require(std::isfinite(c.foot_clearance_tanh) && c.foot_clearance_tanh >= 0, "foot_clearance_tanh",
          c.foot_clearance_tanh, "must be >= 0");
  require(std::isfinite(c.penalty_scale_start) && c.penalty_scale_start > 0 && c.penalty_scale_start <= 1,
          "penalty_scale_start", c.penalty_scale_start, "must be in (0, 1]");
  require(std::isfinite(c.penalty_scale_rate) && c.penalty_scale_rate > 0 && c.penalty_scale_rate <= 1,
          "penalty_scale_rate", c.penalty_scale_rate, "must be in (0, 1]");
  if (c.air_time_mode != "policy_step" && c.air_time_mode != "physics_step")
    throw std::invalid_argument("env.air_time_mode = '" + c.air_time_mode + "': must be 'policy_step' or 'physics_step'");
  if (c.curriculum_signal != "reward" && c.curriculum_signal != "tracking")
    throw std::invalid_argument("env.curriculum_signal = '" + c.curriculum_signal + "': must be 'reward' or 'tracking'");
  if (c.physics != "engine" && c.physics != "scalar")
    throw std::invalid_argument("env.physics = '" + c.physics + "': must be 'engine' or 'scalar'");
  const RewardWeights& w = c.rewards;
  for (double x : {w.track_lin_vel_xy, w.track_ang_vel_z, w.lin_vel_z, w.ang_vel_xy, w.joint_acc, w.joint_vel, w.joint_torque,
                   w.action_rate, w.collisions, w.feet_air_time, w.flat_orientation, w.feet_slide, w.foot_clearance})
    require(std::isfinite(x), "rewards.<weight>", x, "every weight must be finite");
  const ObsNoise& n = c.noise;
  for (double x : {n.lin_vel, n.ang_vel, n.gravity, n.joint_pos, n.joint_vel, n.height})
    require(std::isfinite(x) && x >= 0, "noise.<amplitude>", x, "every amplitude must be >= 0");
  const Randomization& r = c.randomization;
  require(std::isfinite(r.friction_lo) && r.friction_lo >= 0, "randomization.friction_lo", r.friction_lo, "must be >= 0");
  require(std::isfinite(r.friction_hi) && r.friction_hi >= r.friction_lo, "randomization.friction_hi", r.friction_hi,
          "must be >= friction_lo");
  require(std::isfinite(r.added_mass_lo), "randomization.added_mass_lo", r.added_mass_lo, "must be finite");
  require(std::isfinite(r.added_mass_hi) && r.added_mass_hi >= r.added_mass_lo, "randomization.added_mass_hi",
          r.added_mass_hi, "must be >= added_mass_lo");
  require(std::isfinite(r.push_interval_lo) && r.push_interval_lo > 0, "randomization.push_interval_lo",
          r.push_interval_lo, "must be > 0");
  require(std::isfinite(r.push_interval_hi) && r.push_interval_hi >= r.push_interval_lo,
          "randomization.push_interval_hi", r.push_interval_hi, "must be >= push_interval_lo");
  require(std::isfinite(r.push_vel) && r.push_vel >= 0, "randomization.push_vel", r.push_vel, "must be >= 0");
}

int num_observations(const LocomotionConfig& c) { return kNumProprio + (c.height_scan ? 275 : 0); }

void write_observation(const LocomotionConfig& c, const ObsInput& in, float* out) {
  int i = 0;
  auto put = [&](const auto& a) {
    for (double x : a) out[i++] = float(x);
  };
  put(in.lin_vel_b);
  put(in.ang_vel_b);
  put(in.gravity_b);
  put(in.command);
  put(in.joint_pos_rel);
  put(in.joint_vel);
  put(in.last_action);
  if (c.height_scan) {
    if (!in.height) throw std::invalid_argument("write_observation: the config has the height scan but no scan was given");
    std::memcpy(out + i, in.height, 275 * sizeof(float));
  }
}

void reward_terms(const LocomotionConfig& c, const RewardInput& in, double dt, std::array<double, kNumRewardTerms>& out,
                  double* full_weight) {
  const RewardWeights& w = c.rewards;
  auto sq = [](double x) { return x * x; };
  auto sum_sq = [&](const std::array<double, 12>& a) {
    double s = 0;
    for (double x : a) s += x * x;
    return s;
  };
  // phi(x) = exp(-|x|^2 / 0.25)
  const double e_lin = sq(in.command[0] - in.lin_vel_b[0]) + sq(in.command[1] - in.lin_vel_b[1]);
  const double e_ang = sq(in.command[2] - in.ang_vel_b[2]);
  double rate = 0;
  for (int j = 0; j < 12; ++j) rate += sq(in.action[j] - in.last_action[j]);
  // IsaacLab gates the air-time reward on a moving command
  const bool moving = std::hypot(in.command[0], in.command[1]) > c.air_time_min_command;
  out[kTrackLinVelXy] = w.track_lin_vel_xy * std::exp(-e_lin / 0.25);
  out[kTrackAngVelZ] = w.track_ang_vel_z * std::exp(-e_ang / 0.25);
  out[kLinVelZ] = -w.lin_vel_z * sq(in.lin_vel_b[2]);
  out[kAngVelXy] = -w.ang_vel_xy * (sq(in.ang_vel_b[0]) + sq(in.ang_vel_b[1]));
  out[kJointAcc] = -w.joint_acc * sum_sq(in.joint_acc);
  out[kJointVel] = -w.joint_vel * sum_sq(in.joint_vel);
  out[kJointTorque] = -w.joint_torque * sum_sq(in.joint_torque);
  out[kActionRate] = -w.action_rate * rate;
  out[kCollisions] = -w.collisions * in.collisions;
  out[kFeetAirTime] = moving ? w.feet_air_time * in.air_time_sum : 0.0;
  out[kFlatOrientation] = -w.flat_orientation * (sq(in.gravity_b[0]) + sq(in.gravity_b[1]));
  out[kFeetSlide] = -w.feet_slide * in.feet_slide;
  out[kFootClearance] = c.foot_clearance_swing ? (moving ? w.foot_clearance * in.foot_swing : 0.0)
                                               : w.foot_clearance * std::exp(-in.foot_clearance / c.foot_clearance_std);
  // every term but the two tracking terms is a cost under the curriculum factor
  const bool tracking_only = c.curriculum_signal == "tracking";
  double full = 0.0;
  for (int k = 0; k < kNumRewardTerms; ++k) {
    out[k] *= dt;
    const bool tracking = k == kTrackLinVelXy || k == kTrackAngVelZ;
    if (tracking || !tracking_only) full += out[k];
    if (!tracking) out[k] *= in.penalty_scale;
  }
  if (full_weight) *full_weight = full;
}

FootMotion foot_motion(const sim::Model& m, const std::array<int, 4>& foot_geoms, sim::Kinematics<double>& k,
                       const double* q, const double* v) {
  sim::forward_kinematics(m, k, q, v);
  FootMotion out;
  for (int f = 0; f < 4; ++f) {
    const int g = foot_geoms[f];
    const sim::Vec3<double> vc = k.X_world[m.geom_body[g]].R * sim::geom_centre_velocity(m, k, g);
    out.speed_xy[f] = std::hypot(vc.x, vc.y);
    out.centre[f] = sim::geom_pose(m, k, g).p;
  }
  return out;
}

double penalty_scale(const LocomotionConfig& c, int64_t iteration) {
  return std::pow(c.penalty_scale_start, std::pow(c.penalty_scale_rate, double(std::max<int64_t>(0, iteration))));
}

void FeetAirTime::update(const std::array<bool, 4>& in_contact, float dt) {
  for (int f = 0; f < 4; ++f) {
    // a touchdown ends the air phase
    if (in_contact[f] && !contact[f]) touchdowns[f] += 1, touchdown_air[f] += air[f] + dt;
    air[f] = in_contact[f] ? 0.0f : air[f] + dt;
    contact[f] = in_contact[f];
  }
}

double FeetAirTimeFiltered::update(const std::array<bool, 4>& contact, float dt, double target) {
  double sum = 0.0;
  for (int f = 0; f < 4; ++f) {
    const bool filt = contact[f] || last_contact[f];
    last_contact[f] = contact[f];
    const bool first = air[f] > 0.0f && filt;
    air[f] += dt;
    if (first) sum += double(air[f]) - target;
    if (filt) air[f] = 0.0f;
  }
  return sum;
}

std::array<double, 3> rotate_to_base(const double* q, const std::array<double, 3>& x) {
  const double w = q[0], a = q[1], b = q[2], c = q[3];
  // R(q) rows (world <- base); R^T x = columns dotted with x
  const double R[3][3] = {{1 - 2 * (b * b + c * c), 2 * (a * b - w * c), 2 * (a * c + w * b)},
                          {2 * (a * b + w * c), 1 - 2 * (a * a + c * c), 2 * (b * c - w * a)},
                          {2 * (a * c - w * b), 2 * (b * c + w * a), 1 - 2 * (a * a + b * b)}};
  return {R[0][0] * x[0] + R[1][0] * x[1] + R[2][0] * x[2], R[0][1] * x[0] + R[1][1] * x[1] + R[2][1] * x[2],
          R[0][2] * x[0] + R[1][2] * x[1] + R[2][2] * x[2]};
}

}  // namespace rl
