// The video path end to end: 20 frames of a rollout rendered by MuJoCo in the offscreen context,
// encoded by ffmpeg, probed and decoded again; the encoder's errors.
#include "tools/video/video_recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "rl/runner/rollout.h"
#include "robot/anymal_d.h"
#include "terrain/layout.h"
#include "tests/support/video_probe.h"

namespace {

namespace fs = std::filesystem;

TEST(VideoRecorder, TwentyFramesOfARolloutShowTheRobot) {
  if (!test_support::have_ffmpeg()) GTEST_SKIP() << "ffmpeg / ffprobe are not installed (Debian package ffmpeg)";
  const std::string dir = testing::TempDir() + "/herd_video_recorder";
  fs::remove_all(dir);
  const std::string path = dir + "/rollout.mp4";
  const sim::Model m = robot::load_anymal_d();
  const terrain::TerrainKey key{terrain::TerrainType::Rough, 1};
  const terrain::TerrainSet set(terrain::LayoutParams{}, {key}, 1);
  tools::RenderOptions ro;
  ro.width = 640;
  ro.height = 360;
  rl::RolloutRun run;
  run.key = key;
  run.envs = 1;
  run.seconds = 20 * 0.02;
  run.action = rl::RolloutAction::Random;
  {
    tools::VideoRecorder rec(m, set.field(key), path, 50.0, ro, "test");
    // the context answers GL_VENDOR, GL_RENDERER and GL_VERSION
    EXPECT_EQ(rec.gl_description().find('?'), std::string::npos) << rec.gl_description();
    EXPECT_NE(rec.gl_description(), "unknown");
    rl::run_rollout(m, rl::RolloutConfig{}, set, run, [&](const rl::StepStats& s, const rl::RolloutEnvs& envs) {
      const std::vector<double> q(envs.state(0).q.begin(), envs.state(0).q.end());
      tools::RenderFrame f;
      f.q = q.data();
      f.command = std::array<double, 3>{1.0, 0.0, 0.0};
      f.lin_vel_world = {envs.state(0).v[0], envs.state(0).v[1], envs.state(0).v[2]};
      f.t = s.t;
      rec.add(f);
    });
    EXPECT_EQ(rec.frames(), 20);
    rec.finish();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".log"));  // removed once written
  const test_support::VideoInfo info = test_support::probe_video(path);
  EXPECT_EQ(info.frames, 20);
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 360);
  EXPECT_TRUE(info.codec == "h264" || info.codec == "mpeg4") << info.codec;

  const test_support::Image img = test_support::video_frame(path, 19, dir + "/frame19.png");
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 360);
  EXPECT_GT(test_support::grey_variance(img), 100.0);
  // the camera looks at the base: ANYmal's red body fills the centre, and no corner
  EXPECT_GT(test_support::red_pixels(img, 220, 110, 420, 250), 2000);
  EXPECT_LT(test_support::red_pixels(img, 540, 280, 640, 360), 20);
}

TEST(VideoRecorder, TheWindowFollowsTheRobot) {
  const sim::Model m = robot::load_anymal_d();
  const terrain::TerrainKey key{terrain::TerrainType::Flat, 0};
  const terrain::TerrainSet set(terrain::LayoutParams{}, {key}, 1);
  tools::OffscreenGl gl;
  tools::RenderOptions ro;
  ro.width = 64;
  ro.height = 64;
  tools::SceneRenderer r(m, set.field(key), ro, "");
  std::vector<double> q(m.nq, 0.0);
  q[2] = 0.6, q[3] = 1.0;
  tools::RenderFrame f;
  f.q = q.data();
  r.render(f);
  EXPECT_NEAR(r.window_center()[0], 0.0, 1.01);
  q[0] = 3.0;  // within a third of the 12 m half window: it stays
  r.render(f);
  EXPECT_NEAR(r.window_center()[0], 0.0, 1.01);
  q[0] = 9.0;  // beyond: it moves by whole checker periods (2 m) to the robot
  const std::vector<std::uint8_t>& rgb = r.render(f);
  EXPECT_NEAR(r.window_center()[0], 9.0, 1.01);
  EXPECT_NEAR(std::remainder(r.window_center()[0] - set.field(key).origin_x() - 12.0, 2.0), 0.0, 1e-9);
  EXPECT_EQ(rgb.size(), 64u * 64u * 3u);
}

TEST(Mp4Writer, BadInputIsNamed) {
  EXPECT_THROW(tools::Mp4Writer("/tmp/x.mp4", 641, 360, 50), std::invalid_argument);
  EXPECT_THROW(tools::Mp4Writer("/tmp/x.mp4", 640, 360, 0), std::invalid_argument);
  tools::RenderOptions ro;
  ro.width = 7;
  try {
    tools::check_render_options(ro);
    ADD_FAILURE() << "an odd width passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("7x720"), std::string::npos) << e.what();
  }
}

TEST(Mp4Writer, UnfinishedFileIsRemovedAndFfmpegErrorsAreReported) {
  if (!test_support::have_ffmpeg()) GTEST_SKIP() << "ffmpeg / ffprobe are not installed (Debian package ffmpeg)";
  const std::string dir = testing::TempDir() + "/herd_mp4_writer";
  fs::remove_all(dir);
  std::vector<std::uint8_t> frame(64 * 32 * 3, 128);
  {
    tools::Mp4Writer w(dir + "/unfinished.mp4", 64, 32, 25);
    w.write(frame.data(), false);
  }
  EXPECT_FALSE(fs::exists(dir + "/unfinished.mp4"));
  EXPECT_FALSE(fs::exists(dir + "/unfinished.mp4.log"));
  // a folder in the way of the file: ffmpeg fails and its message is passed on
  fs::create_directories(dir + "/taken.mp4");
  try {
    tools::Mp4Writer w(dir + "/taken.mp4", 64, 32, 25);
    for (int k = 0; k < 3; ++k) w.write(frame.data(), false);
    w.finish();
    ADD_FAILURE() << "writing over a folder passed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("taken.mp4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
}

}  // namespace
