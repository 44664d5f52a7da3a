// herd rollout, run as a user would (popen of $HERD_BIN)
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/herd_run.h"
#include "tests/support/video_probe.h"

namespace {

using test_support::HerdRun;
using test_support::herd;

std::vector<nlohmann::json> lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) v.push_back(nlohmann::json::parse(line));
  return v;
}

}  // namespace

TEST(CmdRollout, OneJsonLinePerPolicyStepWithTheKeys) {
  const HerdRun r = herd("rollout --terrain flat --envs 3 --seconds 0.5 --action zero --env 1", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto js = lines(r.out);
  ASSERT_EQ(js.size(), 25u) << r.out;  // 0.5 s / 0.02 s
  for (const char* key : {"t", "base_z_mean", "base_z_min", "contacts_mean", "normal_force_mean", "max_penetration",
                          "nan_count", "fallen", "env", "base_pos", "base_quat"})
    EXPECT_TRUE(js.back().contains(key)) << key;
  EXPECT_NEAR(js[0]["t"].get<double>(), 0.02, 1e-9);
  EXPECT_NEAR(js.back()["t"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(js.back()["base_pos"].size(), 3u);
  EXPECT_EQ(js.back()["base_quat"].size(), 4u);
  // dropped from 0.6 m and held: standing on its feet after 0.5 s, nothing fallen or non-finite
  EXPECT_GT(js.back()["base_z_min"].get<double>(), 0.4);
  EXPECT_GE(js.back()["contacts_mean"].get<double>(), 4.0);
  EXPECT_EQ(js.back()["nan_count"].get<int>(), 0);
  EXPECT_EQ(js.back()["fallen"].get<int>(), 0);
  EXPECT_NEAR(js.back()["base_pos"][2].get<double>(), js.back()["base_z_mean"].get<double>(), 0.05);
}

TEST(CmdRollout, WithoutEnvNoEnvKeys) {
  const HerdRun r = herd("rollout --terrain rough --level 1 --envs 2 --seconds 0.04 --action random --seed 3", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto js = lines(r.out);
  ASSERT_EQ(js.size(), 2u);
  EXPECT_FALSE(js[0].contains("base_pos"));
}

TEST(CmdRollout, OverridesApplyAndUnknownKeyIsNamed) {
  const HerdRun ok = herd("rollout --terrain flat --envs 1 --seconds 0.04 kp=300 kd=5 solver.iterations=50 mu=0.8", false);
  EXPECT_EQ(ok.status, 0) << ok.out;
  const HerdRun bad = herd("rollout --terrain flat --envs 1 --seconds 0.04 no_such_key=3");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("no_such_key"), std::string::npos) << bad.out;
  const HerdRun nan = herd("rollout --terrain flat --envs 1 --seconds 0.04 kp=abc");
  EXPECT_NE(nan.status, 0);
  EXPECT_NE(nan.out.find("kp"), std::string::npos) << nan.out;
  const HerdRun range = herd("rollout --terrain flat --envs 1 --seconds 0.04 solver.iterations=0");
  EXPECT_NE(range.status, 0);
  EXPECT_NE(range.out.find("solver.iterations"), std::string::npos) << range.out;
  // more envs than the memory allowed (ulimit -v 4000 MB): an error naming --envs before they are allocated
  const HerdRun many = test_support::herd_limited("rollout --terrain flat --envs 100000000 --seconds 0.04", 120, 4000);
  EXPECT_NE(many.status, 0);
  EXPECT_NE(many.out.find("--envs 100000000: needs about"), std::string::npos) << many.out;
  EXPECT_EQ(many.out.find("bad_alloc"), std::string::npos) << many.out;
  // the hang and out-of-memory overrides (on main: killed after the time limit)
  for (const char* kv : {"solver.iterations=100000000", "contact.body_slots=100000000"}) {
    const HerdRun big = test_support::herd_limited(std::string("rollout --terrain flat --envs 1 --seconds 0.04 ") + kv, 120, 4000);
    EXPECT_NE(big.status, 0) << kv;
    EXPECT_NE(big.out.find(std::string(kv).substr(0, std::string(kv).find('=')) + " = 100000000.000000 (must be"),
              std::string::npos) << big.out;
  }
  const HerdRun action = herd("rollout --terrain flat --envs 1 --seconds 0.04 --action dance");
  EXPECT_NE(action.status, 0);
  EXPECT_NE(action.out.find("dance"), std::string::npos) << action.out;
}

TEST(CmdRolloutVideo, TwentyStepsBecomeTwentyFrames) {
  if (!test_support::have_ffmpeg()) GTEST_SKIP() << "ffmpeg / ffprobe are not installed (Debian package ffmpeg)";
  const std::string dir = testing::TempDir() + "/herd_rollout_video";
  test_support::shell("rm -rf '" + dir + "'");
  const HerdRun r = herd("rollout --terrain stairs_up --level 1 --envs 2 --env 1 --action random --video --video_length 20 "
                         "--video_dir " + dir, false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(lines(r.out).size(), 20u);  // the JSON lines are unchanged: one per policy step
  const std::string path = dir + "/stairs_up_level1_random_seed1_env1.mp4";
  const test_support::VideoInfo info = test_support::probe_video(path);
  EXPECT_EQ(info.frames, 20) << path;
  EXPECT_EQ(info.width, 1280);
  EXPECT_EQ(info.height, 720);
  const test_support::Image img = test_support::video_frame(path, 10, dir + "/frame.png");
  ASSERT_EQ(img.width, 1280);
  EXPECT_GT(test_support::grey_variance(img), 100.0);
  EXPECT_GT(test_support::red_pixels(img, 440, 220, 840, 500), 5000);
}

TEST(CmdRolloutVideo, LengthFlagsAreChecked) {
  const HerdRun both = herd("rollout --terrain flat --video --seconds 1");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.out.find("--seconds and --video"), std::string::npos) << both.out;
  const HerdRun alone = herd("rollout --terrain flat --video_length 5");
  EXPECT_NE(alone.status, 0);
  EXPECT_NE(alone.out.find("--video_length needs --video"), std::string::npos) << alone.out;
  const HerdRun zero = herd("rollout --terrain flat --video --video_length 0");
  EXPECT_NE(zero.status, 0);
  EXPECT_NE(zero.out.find("--video_length 0"), std::string::npos) << zero.out;
}
