// The batched locomotion task on Herd's simulator: commands, observations on a known state, time-out
// vs termination flags, episode records, thread independence, and the saved state.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "base/thread_pool.h"
#include "rl/locomotion.h"
#include "rl/locomotion_physics.h"
#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "tests/support/geom_samples.h"
#include "tests/support/sections_edit.h"

namespace {

// a fixed set of tasks with given |command| intervals on flat ground
class Tasks : public rl::TaskSource {
 public:
  explicit Tasks(std::vector<rl::TaskInfo> t) : tasks_(std::move(t)) {}
  int next_task(int env) override { return env % int(tasks_.size()); }
  rl::TaskInfo task_info(int task) const override { return tasks_.at(task); }

 private:
  std::vector<rl::TaskInfo> tasks_;
};

rl::TaskInfo task(double vlo, double vhi, double wlo = 0, double whi = 0) {
  rl::TaskInfo t;
  t.command[0] = {vlo, vhi, true};
  t.command[1] = {0, 0, true};
  t.command[2] = {wlo, whi, true};
  t.terrain = {terrain::TerrainType::Flat, 0};
  return t;
}

struct World {
  sim::Model model = robot::load_anymal_d();
  terrain::TerrainSet terrain{terrain::LayoutParams{}, {{terrain::TerrainType::Flat, 0}}, 1};
};

World& world() {
  static World w;
  return w;
}

rl::LocomotionConfig quiet_config() {
  rl::LocomotionConfig c;
  c.noise.enabled = false;
  c.randomization.push = false;
  c.random_yaw = false;
  return c;
}

TEST(Locomotion, CommandsInsideTheTaskIntervalWithBothSigns) {
  Tasks src({task(0.5, 1.0), task(3.5, 4.0, 1.0, 1.5)});
  rl::Locomotion env(quiet_config(), world().model, world().terrain, 200, 3, src);
  env.reset();
  int neg[2] = {0, 0}, pos[2] = {0, 0};
  for (int e = 0; e < env.num_envs(); ++e) {
    const float* o = env.observations() + e * env.num_obs();
    const int t = env.task(e);
    ASSERT_EQ(t, e % 2);
    const rl::TaskInfo info = src.task_info(t);
    EXPECT_GE(std::abs(o[9]), info.command[0].lo - 1e-6);
    EXPECT_LE(std::abs(o[9]), info.command[0].hi + 1e-6);
    EXPECT_EQ(o[10], 0.0f);
    EXPECT_GE(std::abs(o[11]), info.command[2].lo - 1e-6);
    EXPECT_LE(std::abs(o[11]), info.command[2].hi + 1e-6);
    (o[9] < 0 ? neg : pos)[t] += 1;
  }
  for (int t = 0; t < 2; ++t) {
    EXPECT_GT(neg[t], 20) << "task " << t;
    EXPECT_GT(pos[t], 20) << "task " << t;
  }
}

TEST(Locomotion, ObservationOfTheSpawnState) {
  Tasks src({task(1.0, 1.0)});
  rl::Locomotion env(quiet_config(), world().model, world().terrain, 2, 1, src);
  ASSERT_EQ(env.num_obs(), 48);
  env.reset();
  const float* o = env.observations();
  // at rest, upright, at the default pose, no previous action
  for (int i = 0; i < 6; ++i) EXPECT_EQ(o[i], 0.0f) << i;
  EXPECT_NEAR(o[6], 0.0f, 1e-6);
  EXPECT_NEAR(o[7], 0.0f, 1e-6);
  EXPECT_NEAR(o[8], -1.0f, 1e-6);
  EXPECT_EQ(std::abs(o[9]), 1.0f);
  for (int i = 12; i < 48; ++i) EXPECT_NEAR(o[i], 0.0f, 1e-6) << i;
  EXPECT_NEAR(env.base_height(0), robot::anymal_d_spawn_height, 1e-6);
}

TEST(Locomotion, TimeOutEndsTheEpisodeWithItsFlag) {
  rl::LocomotionConfig c = quiet_config();
  c.episode_length_s = 0.1;  // 5 policy steps
  Tasks src({task(0.0, 0.0)});
  rl::Locomotion env(c, world().model, world().terrain, 2, 1, src);
  ASSERT_EQ(env.max_episode_length(), 5);
  env.reset();
  std::vector<float> a(12 * 2, 0.0f);
  env.step(a.data());
  EXPECT_FALSE(env.dones()[0]);
  EXPECT_FALSE(env.time_outs()[0]);
  EXPECT_TRUE(env.finished().empty());
  for (int k = 2; k <= 5; ++k) {
    env.step(a.data());
    EXPECT_EQ(bool(env.dones()[0]), k == 5) << k;
    EXPECT_EQ(bool(env.time_outs()[0]), k == 5) << k;
  }
  ASSERT_FALSE(env.finished().empty());
  const rl::EpisodeRecord& r = env.finished()[0];
  EXPECT_EQ(r.env, 0);
  EXPECT_TRUE(r.time_out);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.length, 5);
  double sum = 0;
  for (double x : r.terms) sum += x;
  EXPECT_NEAR(sum, r.reward, 1e-9);  // the same sum in another order
}

// steps every env of env `steps` policy steps with zero actions; a fatal failure names the first env
// and step that ended an episode
void step_zero_actions_without_ends(rl::Locomotion& env, int steps) {
  const int n = env.num_envs();
  std::vector<float> a(size_t(12) * n, 0.0f);
  for (int k = 0; k < steps; ++k) {
    env.step(a.data());
    for (int e = 0; e < n; ++e) ASSERT_FALSE(env.dones()[e]) << "env " << e << " step " << k;
  }
}

TEST(Locomotion, ZeroActionsStandWithoutTerminations) {
  // the spawn (0.6 m, default pose) settles onto the feet: no base contact, no termination in 2 s,
  // the base at the stand height. Friction from 0.6: at mu 0.5 (the range's low end) the zero-action
  // stance slides apart to a 0.32 m base height (measured; 0.55 and up stand at 0.54 m)
  rl::LocomotionConfig c;  // noise, pushes (not before 10 s), added mass on
  c.randomization.friction_lo = 0.6;
  Tasks src({task(0.0, 2.0)});
  rl::Locomotion env(c, world().model, world().terrain, 8, 2, src, 2);
  env.reset();
  ASSERT_NO_FATAL_FAILURE(step_zero_actions_without_ends(env, 100));
  for (int e = 0; e < 8; ++e) {
    EXPECT_GT(env.base_height(e), 0.45) << e;
    EXPECT_LT(env.base_height(e), 0.6) << e;
  }
}

// the foot-clearance term alone on a standing robot: the feet rest at one radius above the ground
// and barely move, so with the target there the term is its full weight; 0.1 m higher and a tanh
// gain that makes any motion count, it is exp(-4 (0.1)^2 / std)
TEST(Locomotion, FootClearanceOfStandingFeet) {
  auto step_reward = [](double target, double tanh_gain) {
    rl::LocomotionConfig c = quiet_config();
    c.rewards = {};
    c.rewards.track_lin_vel_xy = c.rewards.track_ang_vel_z = c.rewards.lin_vel_z = c.rewards.ang_vel_xy = 0;
    c.rewards.joint_acc = c.rewards.joint_vel = c.rewards.joint_torque = c.rewards.action_rate = 0;
    c.rewards.collisions = c.rewards.feet_air_time = 0;
    c.rewards.foot_clearance = 0.5;
    c.foot_clearance_target = target;
    c.foot_clearance_tanh = tanh_gain;
    Tasks src({task(0.0, 0.0)});
    rl::Locomotion env(c, world().model, world().terrain, 2, 3, src, 1);
    env.reset();
    std::vector<float> a(12 * 2, 0.0f);
    for (int k = 0; k < 100; ++k) env.step(a.data());
    return double(env.rewards()[0]);
  };
  const double full = 0.5 * 0.02, r = robot::anymal_d_foot_radius;
  EXPECT_NEAR(step_reward(r, 2.0), full, 1e-6 * full);
  EXPECT_NEAR(step_reward(r + 0.1, 1e9), full * std::exp(-4 * 0.01 / 0.05), 1e-2 * full);
}

// the swing form pays moving feet only: a standing robot under a moving command earns (nearly)
// nothing where IsaacLab's form pays the full weight; the term is w * foot_swing under a moving
// command and 0 below air_time_min_command
TEST(Locomotion, FootClearanceSwingFormPaysNoStillFeet) {
  auto step_reward = [](bool swing) {
    rl::LocomotionConfig c = quiet_config();
    c.rewards = {};
    c.rewards.track_lin_vel_xy = c.rewards.track_ang_vel_z = c.rewards.lin_vel_z = c.rewards.ang_vel_xy = 0;
    c.rewards.joint_acc = c.rewards.joint_vel = c.rewards.joint_torque = c.rewards.action_rate = 0;
    c.rewards.collisions = c.rewards.feet_air_time = 0;
    c.rewards.foot_clearance = 0.5;
    c.foot_clearance_target = robot::anymal_d_foot_radius;
    c.foot_clearance_swing = swing;
    Tasks src({task(1.0, 1.0)});
    rl::Locomotion env(c, world().model, world().terrain, 2, 3, src, 1);
    env.reset();
    std::vector<float> a(12 * 2, 0.0f);
    for (int k = 0; k < 100; ++k) env.step(a.data());
    return double(env.rewards()[0]);
  };
  const double full = 0.5 * 0.02;
  EXPECT_NEAR(step_reward(false), full, 1e-3 * full);
  EXPECT_LT(step_reward(true), 1e-2 * full);

  rl::LocomotionConfig c;
  c.rewards = {};
  c.rewards.track_lin_vel_xy = c.rewards.track_ang_vel_z = 0;
  c.rewards.foot_clearance = 1.5;
  c.foot_clearance_swing = true;
  rl::RewardInput in;
  in.foot_swing = 0.4;
  in.foot_clearance = 0.0;
  std::array<double, rl::kNumRewardTerms> out;
  in.command = {0.5, 0.0, 0.0};
  rl::reward_terms(c, in, 0.02, out);
  EXPECT_DOUBLE_EQ(out[rl::kFootClearance], 1.5 * 0.4 * 0.02);
  in.command = {0.05, 0.0, 0.0};
  rl::reward_terms(c, in, 0.02, out);
  EXPECT_EQ(out[rl::kFootClearance], 0.0);
}

TEST(Locomotion, OnlyPositiveRewardsClipsTheStepRewardNotTheEpisodeSums) {
  // a penalty-only task (no tracking weights) under a shaking policy: every step's summed reward is
  // < 0 without the clip and exactly 0 with it, while the per-term episode sums stay the same
  auto run = [](bool clip, std::vector<float>& rewards, std::vector<double>& sums) {
    rl::LocomotionConfig c = quiet_config();
    c.rewards.track_lin_vel_xy = c.rewards.track_ang_vel_z = 0.0;
    c.episode_length_s = 0.5;  // 25 policy steps: the time-out reports the episode sums
    c.only_positive_rewards = clip;
    Tasks src({task(1.0, 1.0)});
    rl::Locomotion env(c, world().model, world().terrain, 4, 3, src, 1);
    env.reset();
    for (int k = 0; k < 25; ++k) {
      std::vector<float> a(12 * 4);
      for (size_t i = 0; i < a.size(); ++i) a[i] = 0.4f * std::sin(1.3f * float(i) + 2.0f * float(k));
      env.step(a.data());
      for (int e = 0; e < 4; ++e) rewards.push_back(env.rewards()[e]);
      for (const rl::EpisodeRecord& r : env.finished()) {
        for (double x : r.terms) sums.push_back(x);
        // the episode's reward is what PPO got: 0 under the clip, the terms' sum without it
        double terms = 0.0;
        for (double x : r.terms) terms += x;
        EXPECT_NEAR(r.reward, clip ? 0.0 : terms, 1e-9);
      }
    }
  };
  std::vector<float> raw, clipped;
  std::vector<double> raw_sums, clipped_sums;
  run(false, raw, raw_sums);
  run(true, clipped, clipped_sums);
  ASSERT_EQ(raw.size(), clipped.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    EXPECT_LT(raw[i], 0.0f) << i;
    EXPECT_EQ(clipped[i], 0.0f) << i;
  }
  ASSERT_EQ(raw_sums.size(), size_t(4 * rl::kNumRewardTerms));
  EXPECT_EQ(raw_sums, clipped_sums);
}

std::vector<float> actions(int n, int k) {
  std::vector<float> a(12 * n);
  for (size_t i = 0; i < a.size(); ++i) a[i] = 0.3f * std::sin(0.7f * float(i) + 0.4f * float(k));
  return a;
}

TEST(Locomotion, ResultsDoNotDependOnThreads) {
  rl::LocomotionConfig c;  // noise, pushes, randomization on
  Tasks src({task(0.0, 2.0)});
  rl::Locomotion one(c, world().model, world().terrain, 8, 5, src, 1);
  rl::Locomotion two(c, world().model, world().terrain, 8, 5, src, 2);
  one.reset();
  two.reset();
  for (int k = 0; k < 10; ++k) {
    const std::vector<float> a = actions(8, k);
    one.step(a.data());
    two.step(a.data());
  }
  for (int i = 0; i < 8 * one.num_obs(); ++i) ASSERT_EQ(one.observations()[i], two.observations()[i]) << i;
  for (int e = 0; e < 8; ++e) ASSERT_EQ(one.rewards()[e], two.rewards()[e]);
}

TEST(Locomotion, EngineEqualsTheScalarPath) {
  rl::LocomotionConfig c;  // noise, pushes, randomization on
  c.episode_length_s = 0.2;  // resets within the test
  rl::LocomotionConfig s = c;
  s.physics = "scalar";
  Tasks src({task(0.0, 2.0)});
  rl::Locomotion eng(c, world().model, world().terrain, 11, 4, src, 2);  // 11: a padded last block
  rl::Locomotion ref(s, world().model, world().terrain, 11, 4, src, 1);
  eng.reset();
  ref.reset();
  for (int k = 0; k < 15; ++k) {
    const std::vector<float> a = actions(11, k);
    eng.step(a.data());
    ref.step(a.data());
    for (int i = 0; i < 11 * eng.num_obs(); ++i) ASSERT_EQ(eng.observations()[i], ref.observations()[i]) << k << " " << i;
    for (int e = 0; e < 11; ++e) {
      ASSERT_EQ(eng.rewards()[e], ref.rewards()[e]) << k << " " << e;
      ASSERT_EQ(eng.dones()[e], ref.dones()[e]) << k << " " << e;
    }
  }
}

void saved_state_continues_exactly(const char* physics);

TEST(Locomotion, SavedStateContinuesExactly) {
  for (const char* physics : {"engine", "scalar"}) {
    SCOPED_TRACE(physics);
    saved_state_continues_exactly(physics);
  }
}

void saved_state_continues_exactly(const char* physics) {
  rl::LocomotionConfig c;
  c.physics = physics;
  c.episode_length_s = 0.2;  // resets happen within the test
  Tasks src({task(0.0, 2.0)});
  rl::Locomotion a(c, world().model, world().terrain, 4, 9, src);
  rl::Locomotion b(c, world().model, world().terrain, 4, 1, src);  // another seed: overwritten by load
  a.reset();
  b.reset();
  for (int k = 0; k < 7; ++k) a.step(actions(4, k).data());
  b.load_state(a.save_state());
  for (int k = 7; k < 20; ++k) {
    const std::vector<float> act = actions(4, k);
    a.step(act.data());
    b.step(act.data());
    for (int i = 0; i < 4 * a.num_obs(); ++i) ASSERT_EQ(a.observations()[i], b.observations()[i]) << k << " " << i;
    for (int e = 0; e < 4; ++e) ASSERT_EQ(a.rewards()[e], b.rewards()[e]);
  }
  // another env count is refused
  rl::Locomotion other(c, world().model, world().terrain, 3, 1, src);
  EXPECT_THROW(other.load_state(a.save_state()), std::runtime_error);
  EXPECT_THROW(b.load_state("garbage"), std::runtime_error);
  // an older format, a newer version or another reward-term count is refused with its reason, and
  // the failed loads change nothing
  const std::string before = b.save_state();
  const std::string blob = a.save_state();
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"HERDLOCO3" + blob.substr(9), "version 3 is not supported (this build reads version 6): written by a Herd "
                                     "before the feet_slide reward term"},
      {"HERDLOCO4" + blob.substr(9), "version 4 is not supported"},
      {"HERDLOCO5" + blob.substr(9), "version 5 is not supported"},
      {test_support::set_version(blob, 7), "version 7 is not supported"},
      {test_support::poke(blob, "sizes", 8, int32_t(rl::kNumRewardTerms - 1)),
       "section 'sizes': saved with " + std::to_string(rl::kNumRewardTerms - 1) + " reward terms"},
      {test_support::edit_section(blob, "physics", [](std::string& p) { p[p.size() / 2] ^= 1; }), "checksum mismatch"}};
  for (const auto& [bytes, why] : refused) {
    try {
      b.load_state(bytes);
      ADD_FAILURE() << why;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(b.save_state(), before);
}

TEST(Locomotion, HeightScanObservation) {
  rl::LocomotionConfig c = quiet_config();
  c.height_scan = true;
  Tasks src({task(0.0, 0.0)});
  rl::Locomotion env(c, world().model, world().terrain, 1, 1, src);
  ASSERT_EQ(env.num_obs(), 323);
  env.reset();
  // flat ground at 0, base at 0.6: every value 0.6 - 0 - 0.5
  for (int p = 0; p < 275; ++p) EXPECT_NEAR(env.observations()[48 + p], 0.1f, 1e-6) << p;
}

}  // namespace

// the full-weight episode reward is the episode at penalty_scale 1, whatever factor PPO's reward had
TEST(Locomotion, FullWeightRewardDoesNotDependOnThePenaltyScale) {
  rl::LocomotionConfig c = quiet_config();
  c.episode_length_s = 0.2;  // 10 policy steps
  Tasks src({task(0.5, 1.0), task(1.0, 1.5)});
  auto run = [&](double k) {
    rl::Locomotion env(c, world().model, world().terrain, 4, 5, src);
    env.set_penalty_scale(k);
    env.reset();
    std::vector<float> a(12 * 4, 0.1f);
    std::vector<rl::EpisodeRecord> out;
    for (int s = 0; s < 25; ++s) {
      env.step(a.data());
      // at k = 1 PPO's float reward is the full-weight one rounded
      if (k == 1.0) {
        for (int e = 0; e < 4; ++e) EXPECT_EQ(float(env.full_weight_rewards()[e]), env.rewards()[e]);
      }
      for (const rl::EpisodeRecord& r : env.finished()) out.push_back(r);
    }
    return out;
  };
  const std::vector<rl::EpisodeRecord> low = run(0.05), full = run(1.0);
  ASSERT_EQ(low.size(), full.size());
  ASSERT_GE(low.size(), 8u);
  for (size_t i = 0; i < low.size(); ++i) {
    EXPECT_EQ(low[i].full_weight_reward, full[i].full_weight_reward) << i;
    EXPECT_NE(low[i].reward, full[i].reward) << i;           // PPO's reward moves with k
    EXPECT_EQ(full[i].reward, full[i].full_weight_reward);  // at k = 1 they are one sum
    EXPECT_FALSE(low[i].partial);
  }
}

// randomize_episode_lengths marks the first episodes partial; the episodes after a reset are not
TEST(Locomotion, RandomEpisodeStartsArePartial) {
  rl::LocomotionConfig c = quiet_config();
  c.episode_length_s = 0.2;  // 10 policy steps
  Tasks src({task(0.0, 0.0)});
  rl::Locomotion env(c, world().model, world().terrain, 6, 2, src);
  env.reset();
  env.randomize_episode_lengths();
  std::vector<float> a(12 * 6, 0.0f);
  int partial = 0, whole = 0;
  for (int s = 0; s < 25; ++s) {
    env.step(a.data());
    for (const rl::EpisodeRecord& r : env.finished()) {
      if (r.partial) {
        ++partial;
        EXPECT_EQ(s < 10, true) << "a partial episode after the first ones, env " << r.env;
      } else {
        ++whole;
        EXPECT_EQ(r.length, 10);
      }
    }
  }
  EXPECT_EQ(partial, 6);
  EXPECT_GE(whole, 6);
}

// an env driven beyond kBlowUpSpeed (or to overflow) is terminated, handed reward 0, reset alone and
// reported with its cause; every other env goes on as in an untouched task, bit for bit
TEST(Locomotion, ABlownUpEnvIsResetAloneAndTheOthersContinueBitForBit) {
  rl::LocomotionConfig c;  // noise, pushes, randomization on
  Tasks src({task(0.0, 2.0)});
  const int n = 11, fast = 4, huge = 7;
  rl::Locomotion ref(c, world().model, world().terrain, n, 5, src, 2);
  rl::Locomotion hit(c, world().model, world().terrain, n, 5, src, 2);
  ref.reset();
  hit.reset();
  hit.set_base_velocity(fast, {1e5, 0.0, 0.0});
  hit.set_base_velocity(huge, {3e38, 0.0, 0.0});
  for (int k = 0; k < 10; ++k) {
    const std::vector<float> a = actions(n, k);
    ref.step(a.data());
    hit.step(a.data());
    for (int e = 0; e < n; ++e) {
      if (k == 0 && (e == fast || e == huge)) continue;
      ASSERT_EQ(hit.blown_up()[e], 0) << k << " " << e;
      if (e == fast || e == huge) continue;
      for (int i = 0; i < hit.num_obs(); ++i)
        ASSERT_EQ(hit.observations()[e * hit.num_obs() + i], ref.observations()[e * ref.num_obs() + i]) << k << " " << e;
      ASSERT_EQ(hit.rewards()[e], ref.rewards()[e]) << k << " " << e;
      ASSERT_EQ(hit.dones()[e], ref.dones()[e]) << k << " " << e;
    }
    if (k > 0) continue;
    for (const int e : {fast, huge}) {
      EXPECT_EQ(hit.blown_up()[e], 1) << e;
      EXPECT_EQ(hit.dones()[e], 1) << e;
      EXPECT_EQ(hit.time_outs()[e], 0) << e;
      EXPECT_EQ(hit.rewards()[e], 0.0f) << e;
      EXPECT_EQ(hit.episode_length(e), 0) << e;  // reset
      for (int i = 0; i < hit.num_obs(); ++i) EXPECT_TRUE(std::isfinite(hit.observations()[e * hit.num_obs() + i])) << e;
    }
    EXPECT_EQ(hit.blow_up_cause(fast).rfind("v[", 0), 0u) << hit.blow_up_cause(fast);
    const std::string cause = hit.blow_up_cause(huge);
    EXPECT_TRUE(cause.rfind("q[", 0) == 0 || cause.rfind("v[", 0) == 0) << cause;
    int records = 0;
    for (const rl::EpisodeRecord& r : hit.finished()) {
      ASSERT_TRUE(r.env == fast || r.env == huge) << r.env;
      EXPECT_TRUE(r.blown_up && r.terminated);
      for (double x : r.terms) EXPECT_TRUE(std::isfinite(x));
      EXPECT_TRUE(std::isfinite(r.reward));
      ++records;
    }
    EXPECT_EQ(records, 2);
  }
}

// a saved state with valid checksums around a NaN is refused naming the section and the entry
TEST(Locomotion, SavedStateWithANonFiniteNumberIsRefused) {
  rl::LocomotionConfig c;
  c.physics = "scalar";
  Tasks src({task(0.0, 2.0)});
  rl::Locomotion a(c, world().model, world().terrain, 3, 9, src);
  a.reset();
  for (int k = 0; k < 3; ++k) a.step(actions(3, k).data());
  const std::string blob = a.save_state(), before = a.save_state();
  const float nan = std::nanf("");
  // the scalar physics' env 1: q (19 floats), v (18), then the contact impulses
  const std::string physics = test_support::edit_section(blob, "physics", [&](std::string& p) {
    const std::string inner = test_support::poke(p.substr(8), "env 1", 4 * (19 + 18), nan);
    const uint64_t n = inner.size();
    p = std::string(reinterpret_cast<const char*>(&n), 8) + inner;
  });
  const std::vector<std::pair<std::string, std::string>> refused = {
      {test_support::poke(blob, "obs", 4 * 5, nan), "section 'obs': observation 5 = nan is not finite"},
      // an env record: three ints, then (8-byte aligned) the command's doubles
      {test_support::poke(blob, "book", 16 + 8, std::nan("")), "section 'book': env 0 command 1 = nan is not finite"},
      {physics, "section 'env 1': contact impulse 0 = nan is not finite"}};
  for (const auto& [bytes, why] : refused) {
    try {
      a.load_state(bytes);
      ADD_FAILURE() << why;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(a.save_state(), before);
}

// ---- the task on rough ground, and the events that end or disturb an episode ----

namespace {

// every terrain type at its hardest level, on fields that reach 4 m beyond the spawns
struct RoughWorld {
  sim::Model model = robot::load_anymal_d();
  std::vector<terrain::TerrainKey> keys = {{terrain::TerrainType::Rough, 3},     {terrain::TerrainType::StairsUp, 3},
                                           {terrain::TerrainType::StairsDown, 3}, {terrain::TerrainType::SlopeUp, 3},
                                           {terrain::TerrainType::SlopeDown, 3}};
  terrain::TerrainSet terrain{[] {
                                terrain::LayoutParams p;
                                p.reach = 4.0;
                                return p;
                              }(),
                              keys, 11};
};

RoughWorld& rough() {
  static RoughWorld w;
  return w;
}

rl::TaskInfo task_on(terrain::TerrainKey key, double vlo = 0.0, double vhi = 0.0) {
  rl::TaskInfo t = task(vlo, vhi);
  t.terrain = key;
  return t;
}

// the lowest clearance (m) above the field of sample points of env's geoms on the bodies `body`
// (-1: every body): box corners, edge and face midpoints; cylinder rims and centres; 98 points of
// each sphere's surface. Negative: a point is inside the ground
double lowest_clearance(const sim::Model& m, const sim::Heightfield& hf, const float* qf, int body = -1) {
  sim::Kinematics<double> k(m);
  std::vector<double> q(qf, qf + m.nq);
  sim::forward_kinematics(m, k, q.data());
  double lowest = 1e9;
  for (int g = 0; g < m.ngeom; ++g) {
    if (body >= 0 && m.geom_body[g] != body) continue;
    const sim::Pose<double> X = sim::geom_pose(m, k, g);
    const std::vector<sim::Vec3<double>> pts = test_support::geom_sample_points(m, g);
    for (const auto& p : pts) {
      const sim::Vec3<double> w = X.R * p + X.p;
      lowest = std::min(lowest, w.z - double(hf.height(w.x, w.y)));
    }
  }
  return lowest;
}

// the distance from c to the field's surface, sampled every 2.5 mm within 5 cm of c's x-y
double distance_to_surface(const sim::Heightfield& hf, const sim::Vec3<double>& c) {
  double best = 1e9;
  for (int i = -20; i <= 20; ++i)
    for (int j = -20; j <= 20; ++j) {
      const double x = c.x + 0.0025 * i, y = c.y + 0.0025 * j, z = hf.height(x, y);
      best = std::min(best, std::sqrt((x - c.x) * (x - c.x) + (y - c.y) * (y - c.y) + (z - c.z) * (z - c.z)));
    }
  return best;
}

// the four foot spheres' centres of env
std::array<sim::Vec3<double>, 4> foot_centres(const rl::Locomotion& env, int e) {
  const sim::Model& m = rough().model;
  sim::Kinematics<double> k(m);
  std::vector<double> q(env.q(e), env.q(e) + m.nq), v(m.nv, 0.0);
  return rl::foot_motion(m, robot::anymal_d_foot_geoms(m), k, q.data(), v.data()).centre;
}

// base height above the ground under its centre
double height_above_ground(const rl::Locomotion& env, int e) {
  const float* q = env.q(e);
  return q[2] - double(env.field(e).height(q[0], q[1]));
}

// spawned on any terrain at level 3 (random yaw, rough spawns anywhere in their square), no part
// of the robot is inside the ground
TEST(LocomotionRough, RobotsSpawnAboveTheSurface) {
  for (const terrain::TerrainKey key : rough().keys) {
    SCOPED_TRACE(terrain::terrain_type_name(key.type));
    Tasks src({task_on(key)});
    rl::Locomotion env(rl::LocomotionConfig{}, rough().model, rough().terrain, 64, 5, src);
    env.reset();
    double lowest = 1e9;
    for (int e = 0; e < env.num_envs(); ++e) {
      ASSERT_EQ(&env.field(e), &rough().terrain.field(key));
      const double c = lowest_clearance(rough().model, env.field(e), env.q(e));
      EXPECT_GT(c, 0.0) << "env " << e;
      lowest = std::min(lowest, c);
    }
    EXPECT_LT(lowest, 0.2);  // and not dropped from high above
  }
}

// zero actions on any terrain at level 3 for 2 s with the rough tasks' gains (exp_b_terrains): no
// termination, the base at a stand height above the ground under it, no foot inside the ground (its
// centre at least a foot radius less 1 cm from the surface) and at least three feet resting on it
// (within 1 cm of a foot radius; with the joints held at the default pose the fourth may hang over a
// dip of rough ground)
TEST(LocomotionRough, ZeroActionsStandOnAtLeastThreeFeet) {
  rl::LocomotionConfig c;  // noise, pushes (not before 10 s), added mass on
  c.kp = 300.0, c.kd = 5.0;
  c.randomization.friction_lo = 0.6;
  const double r = robot::anymal_d_foot_radius;
  for (const terrain::TerrainKey key : rough().keys) {
    SCOPED_TRACE(terrain::terrain_type_name(key.type));
    Tasks src({task_on(key)});
    rl::Locomotion env(c, rough().model, rough().terrain, 16, 2, src, 2);
    env.reset();
    ASSERT_NO_FATAL_FAILURE(step_zero_actions_without_ends(env, 100));
    for (int e = 0; e < 16; ++e) {
      EXPECT_GT(height_above_ground(env, e), 0.4) << e;
      EXPECT_LT(height_above_ground(env, e), 0.65) << e;
      const auto feet = foot_centres(env, e);
      int resting = 0;
      for (int f = 0; f < 4; ++f) {
        const double d = distance_to_surface(env.field(e), feet[f]);
        EXPECT_GT(d, r - 0.01) << "env " << e << " foot " << f;
        resting += std::abs(d - r) < 0.01;
      }
      EXPECT_GE(resting, 3) << "env " << e;
    }
  }
}

// the scan (noise off) is base z - field height - 0.5 at 25 x 11 points turned by the base's yaw,
// clipped to [-1, 1], on the env's own field: at the spawn and after the robot has moved
TEST(LocomotionRough, HeightScanReadsTheFieldUnderTheScanPoints) {
  rl::LocomotionConfig c = quiet_config();
  c.height_scan = true;
  c.random_yaw = true;
  for (const terrain::TerrainKey key : {terrain::TerrainKey{terrain::TerrainType::Rough, 3},
                                        terrain::TerrainKey{terrain::TerrainType::StairsUp, 3}}) {
    SCOPED_TRACE(terrain::terrain_type_name(key.type));
    Tasks src({task_on(key)});
    rl::Locomotion env(c, rough().model, rough().terrain, 8, 3, src);
    env.reset();
    for (int k = 0; k < 3; ++k) {
      double lo = 1e9, hi = -1e9;
      for (int e = 0; e < 8; ++e) {
        const float* q = env.q(e);
        const double w = q[3], x = q[4], y = q[5], z = q[6];
        const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
        const float* o = env.observations() + size_t(e) * env.num_obs() + 48;
        for (int l = 0; l < 11; ++l)
          for (int i = 0; i < 25; ++i) {
            const double px = -1.2 + 0.1 * i, py = -0.5 + 0.1 * l;
            const double wx = q[0] + std::cos(yaw) * px - std::sin(yaw) * py;
            const double wy = q[1] + std::sin(yaw) * px + std::cos(yaw) * py;
            const double want = std::clamp(q[2] - double(env.field(e).height(wx, wy)) - 0.5, -1.0, 1.0);
            ASSERT_NEAR(o[l * 25 + i], want, 1e-5) << "env " << e << " point " << l * 25 + i;
            lo = std::min(lo, want), hi = std::max(hi, want);
          }
      }
      EXPECT_GT(hi - lo, 0.05);  // the ground under the scan is not flat
      std::vector<float> a = actions(8, k);
      for (int s = 0; s < 10; ++s) env.step(a.data());
    }
  }
}

// limp legs (kp = kd = 0): the robot collapses until its base lands. The episode ends as a fall
// (terminated, no time-out) at the first step whose largest base contact force, as rl::Physics
// computes it from the same start, exceeds env.base_contact_threshold, with the base on the ground
// then; a threshold above every force seen never ends it
TEST(LocomotionRough, BaseContactTerminatesAtTheFirstStepAboveTheThreshold) {
  for (const terrain::TerrainKey key : {terrain::TerrainKey{terrain::TerrainType::Flat, 0},
                                        terrain::TerrainKey{terrain::TerrainType::Rough, 3}}) {
    SCOPED_TRACE(terrain::terrain_type_name(key.type));
    const terrain::TerrainSet& ts = key.type == terrain::TerrainType::Flat ? world().terrain : rough().terrain;
    rl::LocomotionConfig c = quiet_config();
    c.kp = 0.0, c.kd = 0.0;
    const int n = 4, steps = 60;
    Tasks src({task_on(key)});
    // the base force and the base's clearance above the ground of every env and step on the
    // physics alone, from the task's spawns
    std::vector<std::vector<float>> force(n);
    std::vector<std::vector<double>> clearance(n);
    {
      rl::Locomotion env(c, world().model, ts, n, 7, src);
      env.reset();
      base::ThreadPool pool(1);
      rl::Physics phys(world().model, c, n, pool, env.field(0).res());
      for (int e = 0; e < n; ++e) {
        phys.set_field(e, &env.field(e));
        phys.set_params(e, float(env.friction(e)), float(env.added_base_mass(e)));
        phys.reset(e, env.q(e));
      }
      const std::vector<double> q0 = robot::anymal_d_default_joint_angles(world().model);
      std::vector<float> targets(size_t(n) * 12);
      for (int e = 0; e < n; ++e)
        for (int j = 0; j < 12; ++j) targets[size_t(e) * 12 + j] = float(q0[j]);
      for (int k = 0; k < steps; ++k) {
        phys.step(targets.data());
        for (int e = 0; e < n; ++e) {
          force[e].push_back(phys.base_force(e));
          clearance[e].push_back(lowest_clearance(world().model, env.field(e), phys.q(e), 0));
        }
      }
    }
    float peak = 0.0f;
    for (int e = 0; e < n; ++e) {
      peak = std::max(peak, *std::max_element(force[e].begin(), force[e].end()));
      // no base force while the base is clear of the ground; the first one as it touches down
      int first = 0;
      while (first < steps && force[e][first] <= 1.0f) ++first;
      ASSERT_LT(first, steps) << "env " << e << ": the base never landed";
      EXPECT_GT(first, 5) << "env " << e;
      EXPECT_GT(clearance[e][first - 1], -0.005) << "env " << e;
      EXPECT_LT(clearance[e][first], 0.05) << "env " << e;  // (a box edge on a bump's flank stands above the heights under its samples)
    }
    for (const double threshold : {1.0, 0.5 * double(peak), 2.0 * double(peak)}) {
      SCOPED_TRACE(threshold);
      c.base_contact_threshold = threshold;
      rl::Locomotion env(c, world().model, ts, n, 7, src);
      env.reset();
      std::vector<float> a(12 * n, 0.0f);
      std::vector<int> ended(n, -1);
      for (int k = 0; k < steps; ++k) {
        env.step(a.data());
        for (const rl::EpisodeRecord& r : env.finished()) {
          if (ended[r.env] != -1) continue;  // a second collapse after the reset
          ended[r.env] = k;
          EXPECT_TRUE(r.terminated);
          EXPECT_FALSE(r.time_out);
          EXPECT_EQ(r.length, k + 1);
          EXPECT_TRUE(env.trace(r.env).terminated);
          EXPECT_FALSE(env.time_outs()[r.env]);
        }
        for (int e = 0; e < n; ++e) {
          if (ended[e] == -1) {
            EXPECT_FALSE(env.dones()[e]);
          }
        }
      }
      for (int e = 0; e < n; ++e) {
        int first = -1;
        for (int k = 0; k < steps && first < 0; ++k)
          if (force[e][k] > threshold) first = k;
        EXPECT_EQ(ended[e], first) << "env " << e;
      }
    }
  }
}

// pushes on: at each push the base's world x-y velocity jumps by at most push_vel per axis (the
// observation after the step, noise off, against the step's own velocity before it), z and the
// angular velocity unchanged, every push interval within the configured one and the jumps spread
// over both signs; between pushes and with pushes off, no jump
TEST(LocomotionRough, PushesJumpTheBaseVelocityAtTheirInterval) {
  auto run = [](bool push, std::vector<std::array<double, 3>>& jumps, std::vector<int>& gaps) {
    rl::LocomotionConfig c = quiet_config();
    c.random_yaw = true;
    c.randomization.push = push;
    c.randomization.push_interval_lo = 0.1;  // 5 to 15 policy steps
    c.randomization.push_interval_hi = 0.3;
    c.randomization.push_vel = 0.5;
    const int n = 8;
    Tasks src({task_on({terrain::TerrainType::Rough, 3})});
    rl::Locomotion env(c, rough().model, rough().terrain, n, 4, src);
    env.reset();
    std::vector<int> last(n, 0);
    std::vector<float> a(12 * n, 0.0f);
    for (int k = 1; k <= 80; ++k) {
      env.step(a.data());
      for (int e = 0; e < n; ++e) {
        if (env.dones()[e]) {  // a fall: the observation is the next episode's
          last[e] = k;
          continue;
        }
        const rl::StepTrace& t = env.trace(e);
        const float* o = env.observations() + size_t(e) * env.num_obs();
        std::array<double, 3> d{};
        bool jumped = false;
        for (int i = 0; i < 3; ++i) {
          d[i] = double(o[i]) - double(float(t.lin_vel_b[i]));
          jumped |= d[i] != 0.0;
          EXPECT_EQ(o[3 + i], float(t.ang_vel_b[i])) << "env " << e << " step " << k;
        }
        if (!jumped) continue;
        // the jump in the world frame: R d (the base's orientation is that of the step)
        const float* q = env.q(e);
        const double w = q[3], x = q[4], y = q[5], z = q[6];
        const std::array<double, 3> dw = {
            (1 - 2 * (y * y + z * z)) * d[0] + 2 * (x * y - w * z) * d[1] + 2 * (x * z + w * y) * d[2],
            2 * (x * y + w * z) * d[0] + (1 - 2 * (x * x + z * z)) * d[1] + 2 * (y * z - w * x) * d[2],
            2 * (x * z - w * y) * d[0] + 2 * (y * z + w * x) * d[1] + (1 - 2 * (x * x + y * y)) * d[2]};
        jumps.push_back(dw);
        gaps.push_back(k - last[e]);
        last[e] = k;
      }
    }
  };
  std::vector<std::array<double, 3>> jumps;
  std::vector<int> gaps;
  run(true, jumps, gaps);
  ASSERT_GE(jumps.size(), 8u * 5);
  double lo = 0, hi = 0;
  for (const auto& dv : jumps) {
    EXPECT_LE(std::abs(dv[0]), 0.5 + 1e-5);
    EXPECT_LE(std::abs(dv[1]), 0.5 + 1e-5);
    EXPECT_NEAR(dv[2], 0.0, 1e-5);
    lo = std::min({lo, dv[0], dv[1]}), hi = std::max({hi, dv[0], dv[1]});
  }
  EXPECT_LT(lo, -0.35);
  EXPECT_GT(hi, 0.35);
  for (int g : gaps) {
    EXPECT_GE(g, 5);
    EXPECT_LE(g, 15);
  }
  EXPECT_LT(*std::min_element(gaps.begin(), gaps.end()), 8);
  EXPECT_GT(*std::max_element(gaps.begin(), gaps.end()), 12);
  jumps.clear();
  gaps.clear();
  run(false, jumps, gaps);
  EXPECT_TRUE(jumps.empty()) << jumps.size() << " jumps with pushes off";
}

// added mass: each env's draw inside [added_mass_lo, added_mass_hi], the envs' draws differ, and
// the mass is in the dynamics: standing on zero actions a heavier base sits lower, 10 kg more
// lower than 10 kg less in every env (the same spawns)
TEST(LocomotionRough, AddedMassIsDrawnPerEnvAndWeighsOnTheStance) {
  rl::LocomotionConfig c = quiet_config();
  c.randomization.friction_lo = c.randomization.friction_hi = 1.0;
  c.randomization.added_mass_lo = -4.0;
  c.randomization.added_mass_hi = 3.0;
  const int n = 32;
  Tasks src({task(0.0, 0.0)});
  {
    rl::Locomotion env(c, world().model, world().terrain, n, 6, src);
    std::vector<double> mass;
    for (int e = 0; e < n; ++e) {
      mass.push_back(env.added_base_mass(e));
      EXPECT_GE(mass.back(), -4.0) << e;
      EXPECT_LE(mass.back(), 3.0) << e;
      EXPECT_EQ(env.friction(e), 1.0) << e;
    }
    std::sort(mass.begin(), mass.end());
    EXPECT_EQ(std::unique(mass.begin(), mass.end()), mass.end());
    EXPECT_LT(mass.front(), -3.0);
    EXPECT_GT(mass.back(), 2.0);
  }
  auto stand = [&](double added) {
    rl::LocomotionConfig k = c;
    k.randomization.added_mass_lo = k.randomization.added_mass_hi = added;
    rl::Locomotion env(k, world().model, world().terrain, 4, 6, src);
    for (int e = 0; e < 4; ++e) EXPECT_EQ(env.added_base_mass(e), added);
    env.reset();
    std::vector<float> a(12 * 4, 0.0f);
    for (int s = 0; s < 75; ++s) env.step(a.data());
    std::vector<double> h;
    for (int e = 0; e < 4; ++e) h.push_back(env.base_height(e));
    return h;
  };
  const std::vector<double> light = stand(-5.0), plain = stand(0.0), heavy = stand(5.0);
  for (int e = 0; e < 4; ++e) {
    EXPECT_LT(plain[e], light[e] - 0.002) << e;
    EXPECT_LT(heavy[e], plain[e] - 0.002) << e;
  }
}

// init_at_random_ep_len: the first episodes end (time-outs, marked partial) after a number of
// steps spread over 1..max, the length each reports is the steps it lived; every later episode
// is full. Without it every first episode is full too
TEST(LocomotionRough, RandomEpisodeLengthsSpreadTheFirstEpisodesOnly) {
  rl::LocomotionConfig c = quiet_config();
  c.episode_length_s = 1.0;  // 50 policy steps
  const int n = 64, max_len = 50;
  Tasks src({task(0.0, 0.0)});
  for (const bool randomize : {true, false}) {
    SCOPED_TRACE(randomize);
    rl::Locomotion env(c, world().model, world().terrain, n, 8, src);
    env.reset();
    if (randomize) env.randomize_episode_lengths();
    std::vector<int> first(n, 0), episodes(n, 0);
    std::vector<float> a(12 * n, 0.0f);
    for (int k = 1; k <= 2 * max_len + 10; ++k) {
      env.step(a.data());
      for (const rl::EpisodeRecord& r : env.finished()) {
        EXPECT_TRUE(r.time_out);
        EXPECT_FALSE(r.terminated);
        if (episodes[r.env]++ == 0) {
          first[r.env] = k;
          EXPECT_EQ(r.partial, randomize);
          EXPECT_EQ(r.length, k) << "env " << r.env;
        } else {
          EXPECT_FALSE(r.partial);
          EXPECT_EQ(r.length, max_len) << "env " << r.env;
          EXPECT_EQ(k - first[r.env], max_len * (episodes[r.env] - 1)) << "env " << r.env;
        }
      }
    }
    for (int e = 0; e < n; ++e) EXPECT_GE(episodes[e], 2) << e;
    if (!randomize) {
      for (int e = 0; e < n; ++e) EXPECT_EQ(first[e], max_len) << e;
      continue;
    }
    std::vector<int> sorted = first;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_GE(sorted.front(), 1);
    EXPECT_LE(sorted.back(), max_len);
    EXPECT_LE(sorted.front(), 5);
    EXPECT_GE(sorted.back(), max_len - 5);
    EXPECT_GE(std::unique(sorted.begin(), sorted.end()) - sorted.begin(), 25);
    double mean = 0;
    for (int f : first) mean += f;
    EXPECT_NEAR(mean / n, 25.5, 6.0);
  }
}

}  // namespace
