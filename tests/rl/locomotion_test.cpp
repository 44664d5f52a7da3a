// The batched locomotion task on Herd's simulator: commands, observations on a known state, time-out
// vs termination flags, episode records, thread independence, and the saved state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "rl/locomotion.h"
#include "robot/anymal_d.h"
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

TEST(Locomotion, ZeroActionsStandWithoutTerminations) {
  // the spawn (0.6 m, default pose) settles onto the feet: no base contact, no termination in 2 s,
  // the base at the stand height. Friction from 0.6: at mu 0.5 (the range's low end) the zero-action
  // stance slides apart to a 0.32 m base height (measured; 0.55 and up stand at 0.54 m)
  rl::LocomotionConfig c;  // noise, pushes (not before 10 s), added mass on
  c.randomization.friction_lo = 0.6;
  Tasks src({task(0.0, 2.0)});
  rl::Locomotion env(c, world().model, world().terrain, 8, 2, src, 2);
  env.reset();
  std::vector<float> a(12 * 8, 0.0f);
  for (int k = 0; k < 100; ++k) {
    env.step(a.data());
    for (int e = 0; e < 8; ++e) ASSERT_FALSE(env.dones()[e]) << "env " << e << " step " << k;
  }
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
      if (k == 1.0)
        for (int e = 0; e < 4; ++e) EXPECT_EQ(float(env.full_weight_rewards()[e]), env.rewards()[e]);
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
