// herd play --video on a tiny run, run as a user would (popen of $HERD_BIN)
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/herd_run.h"
#include "tests/support/tiny_run.h"
#include "tests/support/video_probe.h"

namespace {

using test_support::HerdRun;
using test_support::herd;

TEST(CmdPlayVideo, WritesTheRunsVideosPlayFolder) {
  if (!test_support::have_ffmpeg()) GTEST_SKIP() << "ffmpeg / ffprobe are not installed (Debian package ffmpeg)";
  const std::string logs = testing::TempDir() + "/herd_play_video_logs";
  const std::string run = test_support::train_tiny_run(logs);
  const std::string experiment = std::filesystem::path(run).parent_path().filename().string();
  const HerdRun r = herd("play --logs " + logs + " --experiment " + experiment + " --command 1.0,0,0.5 --num_envs 1 --terrain rough "
                         "--level 2 --video --video_length 12", false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("terrain rough level 2\n"), std::string::npos) << r.out;
  const std::string path = run + "/videos/play/model_1_rough_level2_vx1.00_vy0.00_wz0.50.mp4";
  EXPECT_NE(r.out.find("video: " + path + " (12 frames, "), std::string::npos) << r.out;
  const test_support::VideoInfo info = test_support::probe_video(path);
  EXPECT_EQ(info.frames, 12) << path;
  EXPECT_EQ(info.width, 1280);
  EXPECT_EQ(info.height, 720);
  const test_support::Image img = test_support::video_frame(path, 0, logs + "/frame.png");
  ASSERT_EQ(img.height, 720);
  EXPECT_GT(test_support::grey_variance(img), 100.0);
  EXPECT_GT(test_support::red_pixels(img, 440, 220, 840, 500), 5000);
}

TEST(CmdPlayVideo, FlagsAreChecked) {
  const std::string logs = testing::TempDir() + "/herd_play_flags_logs";
  const std::string run = test_support::train_tiny_run(logs);
  const std::string experiment = std::filesystem::path(run).parent_path().filename().string();
  const std::string base = "play --logs " + logs + " --experiment " + experiment + " --command 1,0,0 --num_envs 1 ";
  const HerdRun both = herd(base + "--video --seconds 2");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.out.find("--seconds and --video"), std::string::npos) << both.out;
  const HerdRun alone = herd(base + "--video_length 5");
  EXPECT_NE(alone.status, 0);
  EXPECT_NE(alone.out.find("--video_length needs --video"), std::string::npos) << alone.out;
  const HerdRun level = herd(base + "--level 2");
  EXPECT_NE(level.status, 0);
  EXPECT_NE(level.out.find("--level 2 needs --terrain"), std::string::npos) << level.out;
  const HerdRun ground = herd(base + "--terrain moon");
  EXPECT_NE(ground.status, 0);
  EXPECT_NE(ground.out.find("moon"), std::string::npos) << ground.out;
  // a chosen ground without a video: the table says which
  const HerdRun stairs = herd(base + "--terrain stairs_down --level 3 --seconds 0.1", false);
  EXPECT_EQ(stairs.status, 0) << stairs.out;
  EXPECT_NE(stairs.out.find("terrain stairs_down level 3\n"), std::string::npos) << stairs.out;
}

}  // namespace
