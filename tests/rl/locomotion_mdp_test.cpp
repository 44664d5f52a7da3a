// The locomotion task's per-env maths on hand-built cases: observation layout, noise, every reward
// term, foot air time, the base-frame rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "rl/locomotion.h"
#include "robot/anymal_d.h"
#include "sim/kinematics.h"

namespace {

rl::ObsInput known_input() {
  rl::ObsInput in;
  for (int i = 0; i < 3; ++i) {
    in.lin_vel_b[i] = 1 + i;      // 1 2 3
    in.ang_vel_b[i] = 10 + i;     // 10 11 12
    in.gravity_b[i] = 20 + i;     // 20 21 22
    in.command[i] = 30 + i;       // 30 31 32
  }
  for (int j = 0; j < 12; ++j) {
    in.joint_pos_rel[j] = 100 + j;
    in.joint_vel[j] = 200 + j;
    in.last_action[j] = 300 + j;
  }
  return in;
}

TEST(LocomotionMdp, ObservationLayoutWithoutHeightScan) {
  rl::LocomotionConfig c;
  ASSERT_EQ(rl::num_observations(c), 48);
  std::vector<float> o(48, -1.0f);
  rl::write_observation(c, known_input(), o.data());
  // SPEC §4's order, unscaled (IsaacLab's velocity task has no observation scales)
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(o[i], 1 + i);
    EXPECT_EQ(o[3 + i], 10 + i);
    EXPECT_EQ(o[6 + i], 20 + i);
    EXPECT_EQ(o[9 + i], 30 + i);
  }
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(o[12 + j], 100 + j);
    EXPECT_EQ(o[24 + j], 200 + j);
    EXPECT_EQ(o[36 + j], 300 + j);
  }
}

TEST(LocomotionMdp, ObservationWithHeightScanAppendsTheScan) {
  rl::LocomotionConfig c;
  c.height_scan = true;
  ASSERT_EQ(rl::num_observations(c), 323);
  std::vector<float> scan(275);
  for (int p = 0; p < 275; ++p) scan[p] = 0.001f * p;
  rl::ObsInput in = known_input();
  std::vector<float> o(323);
  EXPECT_THROW(rl::write_observation(c, in, o.data()), std::invalid_argument);  // no scan given
  in.height = scan.data();
  rl::write_observation(c, in, o.data());
  EXPECT_EQ(o[47], 311);
  for (int p = 0; p < 275; ++p) EXPECT_EQ(o[48 + p], scan[p]);
}

TEST(LocomotionMdp, NoiseAmplitudesPerBlock) {
  rl::LocomotionConfig c;
  c.height_scan = true;
  std::vector<float> o(323, 0.0f);
  // the extreme uniform draws: u = 1 - 2^-53 gives +n, u = 0 gives -n
  rl::add_observation_noise(c, o.data(), [] { return 0.0; });
  const rl::ObsNoise& n = c.noise;
  auto expect_block = [&](int lo, int size, double amp) {
    for (int i = lo; i < lo + size; ++i) EXPECT_FLOAT_EQ(o[i], float(-amp)) << "entry " << i;
  };
  expect_block(0, 3, n.lin_vel);
  expect_block(3, 3, n.ang_vel);
  expect_block(6, 3, n.gravity);
  expect_block(9, 3, 0.0);  // command: no noise
  expect_block(12, 12, n.joint_pos);
  expect_block(24, 12, n.joint_vel);
  expect_block(36, 12, 0.0);  // last action: no noise
  expect_block(48, 275, n.height);
  // disabled: untouched
  c.noise.enabled = false;
  std::vector<float> z(323, 0.5f);
  rl::add_observation_noise(c, z.data(), [] { return 0.0; });
  for (float x : z) EXPECT_EQ(x, 0.5f);
}

rl::RewardInput zero_input() { return rl::RewardInput{}; }

TEST(LocomotionMdp, TrackingTermsArePhiOfTheError) {
  rl::LocomotionConfig c;
  const double dt = 0.02;
  rl::RewardInput in = zero_input();
  in.command = {1.0, 0.5, -0.3};
  in.lin_vel_b = {0.8, 0.1, 0.0};
  in.ang_vel_b = {0.0, 0.0, 0.2};
  std::array<double, rl::kNumRewardTerms> r;
  rl::reward_terms(c, in, dt, r);
  const double e_lin = 0.2 * 0.2 + 0.4 * 0.4, e_ang = 0.5 * 0.5;
  EXPECT_NEAR(r[rl::kTrackLinVelXy], 1.0 * std::exp(-e_lin / 0.25) * dt, 1e-15);
  EXPECT_NEAR(r[rl::kTrackAngVelZ], 0.5 * std::exp(-e_ang / 0.25) * dt, 1e-15);
  // perfect tracking: the weights times dt
  in.lin_vel_b = {1.0, 0.5, 0.0};
  in.ang_vel_b = {0.0, 0.0, -0.3};
  rl::reward_terms(c, in, dt, r);
  EXPECT_DOUBLE_EQ(r[rl::kTrackLinVelXy], 0.02);
  EXPECT_DOUBLE_EQ(r[rl::kTrackAngVelZ], 0.01);
}

TEST(LocomotionMdp, PenaltyTerms) {
  rl::LocomotionConfig c;
  const double dt = 0.02;
  rl::RewardInput in = zero_input();
  in.lin_vel_b = {0.0, 0.0, 0.5};
  in.ang_vel_b = {0.3, -0.4, 9.0};  // w_z does not enter the roll/pitch term
  in.joint_acc[0] = 10.0;
  in.joint_vel[11] = 2.0;
  in.joint_torque[3] = 50.0;
  in.action[5] = 1.0;
  in.last_action[5] = 0.5;
  in.action[6] = -1.0;
  in.collisions = 3;
  std::array<double, rl::kNumRewardTerms> r;
  rl::reward_terms(c, in, dt, r);
  EXPECT_DOUBLE_EQ(r[rl::kLinVelZ], -4.0 * 0.25 * dt);
  EXPECT_DOUBLE_EQ(r[rl::kAngVelXy], -0.05 * (0.09 + 0.16) * dt);
  EXPECT_DOUBLE_EQ(r[rl::kJointAcc], -2.5e-7 * 100.0 * dt);
  EXPECT_DOUBLE_EQ(r[rl::kJointVel], -0.001 * 4.0 * dt);
  EXPECT_DOUBLE_EQ(r[rl::kJointTorque], -0.00002 * 2500.0 * dt);
  EXPECT_DOUBLE_EQ(r[rl::kActionRate], -0.01 * (0.25 + 1.0) * dt);
  EXPECT_DOUBLE_EQ(r[rl::kCollisions], -0.001 * 3 * dt);
  EXPECT_DOUBLE_EQ(r[rl::kFeetAirTime], 0.0);
  // weights come from the config
  c.rewards.lin_vel_z = 1.0;
  rl::reward_terms(c, in, dt, r);
  EXPECT_DOUBLE_EQ(r[rl::kLinVelZ], -0.25 * dt);
}

// Hwangbo et al. 2019's curriculum factor scales the cost terms (the air time too), not the tracking terms
TEST(LocomotionMdp, PenaltyScaleMultipliesTheCostTermsOnly) {
  rl::LocomotionConfig c;
  c.rewards.flat_orientation = 5.0;
  c.rewards.feet_slide = 0.1;
  c.rewards.foot_clearance = 0.5;
  rl::RewardInput in = zero_input();
  in.feet_slide = 0.4;
  in.command = {1.0, 0.0, 0.2};
  in.lin_vel_b = {0.7, 0.1, 0.5};
  in.ang_vel_b = {0.3, -0.4, 0.1};
  in.gravity_b = {0.3, -0.4, -0.866};
  in.joint_acc[0] = 10.0;
  in.joint_vel[11] = 2.0;
  in.joint_torque[3] = 50.0;
  in.action[5] = 1.0;
  in.collisions = 2;
  in.air_time_sum = -0.3;
  std::array<double, rl::kNumRewardTerms> full, scaled;
  rl::reward_terms(c, in, 0.02, full);
  in.penalty_scale = 0.25;
  rl::reward_terms(c, in, 0.02, scaled);
  for (int k = 0; k < rl::kNumRewardTerms; ++k) {
    const bool kept = k == rl::kTrackLinVelXy || k == rl::kTrackAngVelZ;
    EXPECT_NE(full[k], 0.0) << rl::reward_term_name(k);  // every term is exercised
    EXPECT_DOUBLE_EQ(scaled[k], kept ? full[k] : 0.25 * full[k]) << rl::reward_term_name(k);
  }
}

// the curricula's signal: every term at full weight ("reward"), or the two tracking terms ("tracking")
TEST(LocomotionMdp, CurriculumSignalIsTheRewardOrTheTrackingTermsAtFullWeight) {
  rl::LocomotionConfig c;
  c.rewards.flat_orientation = 5.0;
  c.rewards.foot_clearance = 0.5;
  rl::RewardInput in = zero_input();
  in.command = {1.0, 0.0, 0.2};
  in.lin_vel_b = {0.7, 0.1, 0.5};
  in.ang_vel_b = {0.3, -0.4, 0.1};
  in.gravity_b = {0.3, -0.4, -0.866};
  in.joint_vel[11] = 2.0;
  in.air_time_sum = -0.3;
  in.penalty_scale = 0.25;
  std::array<double, rl::kNumRewardTerms> out;
  double reward = 0.0, tracking = 0.0;
  rl::reward_terms(c, in, 0.02, out, &reward);
  c.curriculum_signal = "tracking";
  std::array<double, rl::kNumRewardTerms> out2;
  rl::reward_terms(c, in, 0.02, out2, &tracking);
  for (int k = 0; k < rl::kNumRewardTerms; ++k) EXPECT_EQ(out[k], out2[k]) << rl::reward_term_name(k);  // PPO's terms
  // at k = 0.25 the cost terms handed out are a quarter of their full weight
  double full = 0.0;
  for (int k = 0; k < rl::kNumRewardTerms; ++k) {
    const bool kept = k == rl::kTrackLinVelXy || k == rl::kTrackAngVelZ;
    full += kept ? out[k] : 4.0 * out[k];
  }
  EXPECT_NEAR(reward, full, 1e-12);
  EXPECT_EQ(tracking, out[rl::kTrackLinVelXy] + out[rl::kTrackAngVelZ]);
  EXPECT_GT(tracking, 0.0);
  EXPECT_NE(reward, tracking);
  c.curriculum_signal = "tracking_lin";
  try {
    rl::validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env.curriculum_signal = 'tracking_lin'"), std::string::npos) << e.what();
  }
}

TEST(LocomotionMdp, PenaltyScaleScheduleAndItsChecks) {
  rl::LocomotionConfig c;
  EXPECT_EQ(rl::penalty_scale(c, 0), 1.0);  // off by default
  EXPECT_EQ(rl::penalty_scale(c, 500), 1.0);
  c.penalty_scale_start = 0.1;
  c.penalty_scale_rate = 0.99;
  EXPECT_DOUBLE_EQ(rl::penalty_scale(c, 0), 0.1);  // k_0 = start
  EXPECT_NEAR(rl::penalty_scale(c, 100), std::pow(0.1, std::pow(0.99, 100)), 1e-15);
  EXPECT_NEAR(rl::penalty_scale(c, 100), 0.4305, 1e-4);  // 0.1^0.366
  EXPECT_GT(rl::penalty_scale(c, 300), rl::penalty_scale(c, 200));  // rises toward 1
  EXPECT_LT(rl::penalty_scale(c, 300), 1.0);
  rl::validate(c);
  c.penalty_scale_start = 0.0;
  try {
    rl::validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env.penalty_scale_start"), std::string::npos) << e.what();
  }
  c.penalty_scale_start = 0.5;
  c.penalty_scale_rate = 1.5;
  EXPECT_THROW(rl::validate(c), std::invalid_argument);
}

TEST(LocomotionMdp, FlatOrientationIsOffByDefaultAndPenalizesTilt) {
  rl::LocomotionConfig c;
  rl::RewardInput in = zero_input();
  in.gravity_b = {0.3, -0.4, -0.866};  // tilted: |g_xy|^2 = 0.25
  std::array<double, rl::kNumRewardTerms> r;
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFlatOrientation], 0.0);  // not in the paper's table
  c.rewards.flat_orientation = 5.0;                // legged_gym's ANYmal flat weight
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFlatOrientation], -5.0 * 0.25 * 0.02);
  in.gravity_b = {0.0, 0.0, -1.0};  // upright: no penalty
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFlatOrientation], 0.0);
}

TEST(LocomotionMdp, FeetSlideIsOffByDefaultAndPenalizesTheSpeedOfFeetInContact) {
  rl::LocomotionConfig c;
  rl::RewardInput in = zero_input();
  in.feet_slide = 1.5;  // m/s summed over the feet in contact
  std::array<double, rl::kNumRewardTerms> r;
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFeetSlide], 0.0);  // not in the paper's table
  c.rewards.feet_slide = 0.25;
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFeetSlide], -0.25 * 1.5 * 0.02);
  EXPECT_STREQ(rl::reward_term_name(rl::kFeetSlide), "feet_slide");  // IsaacLab's name
}

TEST(LocomotionMdp, FootClearanceIsOffByDefaultAndRewardsSwingFeetAtTheTarget) {
  rl::LocomotionConfig c;
  rl::RewardInput in = zero_input();
  in.foot_clearance = 0.01;  // sum_f (h_f - h*)^2 tanh(k |v_xy,f|)
  std::array<double, rl::kNumRewardTerms> r;
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFootClearance], 0.0);  // not in the paper's table
  c.rewards.foot_clearance = 0.5;
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFootClearance], 0.5 * std::exp(-0.01 / 0.05) * 0.02);
  in.foot_clearance = 0.0;  // every moving foot at the target height
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFootClearance], 0.5 * 0.02);
  EXPECT_STREQ(rl::reward_term_name(rl::kFootClearance), "foot_clearance");
}

// the feet's x-y speeds from forward kinematics: a base translating at (1, 0.5, 0.3) moves every foot
// at |(1, 0.5)|; a yaw rate of 2 rad/s moves each foot at 2 |r_xy| (r from the base origin); a joint
// velocity moves only its own leg's foot
TEST(LocomotionMdp, FootSpeedsXyFromKinematics) {
  const sim::Model m = robot::load_anymal_d();
  const std::array<int, 4> feet = robot::anymal_d_foot_geoms(m);
  sim::Kinematics<double> k(m);
  std::vector<double> q(size_t(m.nq), 0.0), v(size_t(m.nv), 0.0);
  q[2] = 0.6;
  q[3] = 1.0;
  const std::vector<double> qj = robot::anymal_d_default_joint_angles(m);
  for (int j = 0; j < 12; ++j) q[7 + j] = qj[j];
  v[0] = 1.0, v[1] = 0.5, v[2] = 0.3;
  std::array<double, 4> s = rl::foot_motion(m, feet, k, q.data(), v.data()).speed_xy;
  for (int f = 0; f < 4; ++f) EXPECT_NEAR(s[f], std::hypot(1.0, 0.5), 1e-12) << f;
  v[0] = v[1] = v[2] = 0.0;
  v[5] = 2.0;
  s = rl::foot_motion(m, feet, k, q.data(), v.data()).speed_xy;
  const std::vector<sim::Pose<double>> X = sim::body_poses(m, q);
  for (int f = 0; f < 4; ++f) {
    const int g = feet[f];
    const sim::Vec3<double> r{m.geom_pos[g][0], m.geom_pos[g][1], m.geom_pos[g][2]};
    const sim::Vec3<double> c = X[m.geom_body[g]].R * r + X[m.geom_body[g]].p;
    EXPECT_NEAR(s[f], 2.0 * std::hypot(c.x, c.y), 1e-12) << f;
    const sim::Vec3<double> centre = rl::foot_motion(m, feet, k, q.data(), v.data()).centre[f];
    EXPECT_NEAR(centre.x, c.x, 1e-12);
    EXPECT_NEAR(centre.y, c.y, 1e-12);
    EXPECT_NEAR(centre.z, c.z, 1e-12);
  }
  v[5] = 0.0;
  v[6 + 1] = 3.0;  // LF_HFE
  s = rl::foot_motion(m, feet, k, q.data(), v.data()).speed_xy;
  EXPECT_GT(s[0], 0.1);
  for (int f = 1; f < 4; ++f) EXPECT_EQ(s[f], 0.0) << f;
}

TEST(LocomotionMdp, AirTimeRewardOnTouchdownOnlyWhenMoving) {
  rl::LocomotionConfig c;
  rl::RewardInput in = zero_input();
  in.air_time_sum = 0.3;  // e.g. a 0.8 s swing minus 0.5
  in.command = {1.0, 0.0, 0.0};
  std::array<double, rl::kNumRewardTerms> r;
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFeetAirTime], 2.0 * 0.3 * 0.02);
  in.command = {0.05, 0.0, 0.5};  // |v*_xy| below 0.1: gated off
  rl::reward_terms(c, in, 0.02, r);
  EXPECT_DOUBLE_EQ(r[rl::kFeetAirTime], 0.0);
}

TEST(LocomotionMdp, FeetAirTimeCountsTheSwingAtTouchdown) {
  rl::FeetAirTime ft;
  ft.contact = {true, true, true, true};
  const float dt = 0.005f;
  // foot 0 lifts for 160 steps (0.8 s), the others stay down
  for (int k = 0; k < 160; ++k) ft.update({false, true, true, true}, dt);
  EXPECT_EQ(ft.touchdowns[0], 0);
  EXPECT_EQ(ft.touchdown_air[0], 0.0f);
  EXPECT_NEAR(ft.air[0], 0.8, 1e-4);
  // touchdown: its air time once, counting the touchdown step's dt as air
  ft.update({true, true, true, true}, dt);
  EXPECT_EQ(ft.touchdowns[0], 1);
  EXPECT_NEAR(ft.touchdown_air[0], 0.8 + dt, 1e-4);
  EXPECT_EQ(ft.air[0], 0.0f);
  ft.clear_touchdowns();
  ft.update({true, true, true, true}, dt);
  EXPECT_EQ(ft.touchdowns[0], 0);
  // short swings of two feet, each counted on its own foot until cleared
  ft.update({true, false, false, true}, dt);
  ft.update({true, true, true, true}, dt);
  EXPECT_EQ(ft.touchdowns[1] + ft.touchdowns[2], 2);
  EXPECT_NEAR(ft.touchdown_air[1], 2 * dt, 1e-7);
  EXPECT_NEAR(ft.touchdown_air[2], 2 * dt, 1e-7);
}

TEST(LocomotionMdp, FilteredAirTimeIgnoresOneStepLiftsAndCountsSwings) {
  // legged_gym's count, once per policy step (dt 0.02): foot 0 lifts for one step (filtered out by the
  // OR with the previous contact), foot 1 swings for 10 steps, feet 2 and 3 stay down
  rl::FeetAirTimeFiltered f;
  const float dt = 0.02f;
  double total = 0.0;
  int counted = 0;
  auto step = [&](bool c0, bool c1) {
    const double r = f.update({c0, c1, true, true}, dt, 0.5);
    if (r != 0.0) counted += 1, total += r;
  };
  step(true, true);
  step(false, true);  // foot 0 up one step
  step(true, true);
  EXPECT_EQ(counted, 0);
  EXPECT_EQ(f.air[0], 0.0f);
  for (int k = 0; k < 10; ++k) step(true, false);  // foot 1: the first step still reads the old contact
  step(true, true);                                // touchdown
  ASSERT_EQ(counted, 1);
  // air accumulates over the 9 filtered-free steps in the air plus the touchdown step: 10 dt
  EXPECT_NEAR(total, 10 * 0.02 - 0.5, 1e-6);
  EXPECT_EQ(f.air[1], 0.0f);
  step(true, true);
  EXPECT_EQ(counted, 1);  // standing: nothing more
}

TEST(LocomotionMdp, RotateToBase) {
  // yaw 90 degrees: world x is the base's -y; gravity stays -z
  const double q[4] = {std::cos(M_PI / 4), 0, 0, std::sin(M_PI / 4)};
  auto v = rl::rotate_to_base(q, {1.0, 0.0, 0.0});
  EXPECT_NEAR(v[0], 0.0, 1e-15);
  EXPECT_NEAR(v[1], -1.0, 1e-15);
  EXPECT_NEAR(v[2], 0.0, 1e-15);
  // roll 90 degrees about x: world -z gravity appears along base -y
  const double qr[4] = {std::cos(M_PI / 4), std::sin(M_PI / 4), 0, 0};
  auto g = rl::rotate_to_base(qr, {0.0, 0.0, -1.0});
  EXPECT_NEAR(g[0], 0.0, 1e-15);
  EXPECT_NEAR(g[1], -1.0, 1e-15);
  EXPECT_NEAR(g[2], 0.0, 1e-15);
}

TEST(LocomotionMdp, ValidateNamesTheKey) {
  rl::LocomotionConfig c;
  c.decimation = 0;
  try {
    rl::validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env.decimation"), std::string::npos) << e.what();
  }
  c = {};
  c.randomization.friction_hi = 0.1;
  EXPECT_THROW(rl::validate(c), std::invalid_argument);
}

TEST(LocomotionMdp, TermNamesAreUniqueAndBounded) {
  std::set<std::string> names;
  for (int k = 0; k < rl::kNumRewardTerms; ++k) names.insert(rl::reward_term_name(k));
  EXPECT_EQ(int(names.size()), rl::kNumRewardTerms);
  EXPECT_THROW(rl::reward_term_name(rl::kNumRewardTerms), std::out_of_range);
}

}  // namespace
