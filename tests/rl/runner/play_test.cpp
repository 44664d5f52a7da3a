// Play: the fixed command's task, and a tiny run played for 1.5 s: one row per simulated second.
#include "rl/runner/play.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "terrain/generators.h"
#include "tests/support/tiny_run.h"

namespace {

TEST(Play, FixedCommandIsTaskZero) {
  const terrain::TerrainKey key{terrain::TerrainType::Flat, 0};
  rl::FixedCommandSource s({1.5, -0.5, 0.25}, key);
  EXPECT_EQ(s.next_task(3), 0);
  const rl::TaskInfo info = s.task_info(0);
  EXPECT_EQ(info.command[0].lo, 1.5);
  EXPECT_EQ(info.command[0].hi, 1.5);
  EXPECT_EQ(info.command[1].lo, -0.5);
  EXPECT_EQ(info.command[2].hi, 0.25);
  for (int a = 0; a < 3; ++a) EXPECT_FALSE(info.command[a].random_sign) << a;
  EXPECT_THROW(s.task_info(1), std::out_of_range);
}

TEST(Play, RowsPerSimulatedSecond) {
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_play_logs");
  rl::PlayOptions po;
  po.command = {1.0, 0.0, 0.0};
  po.num_envs = 2;
  po.seconds = 1.5;
  std::ostringstream out;
  po.out = &out;
  const std::vector<rl::PlaySecond> rows = rl::play_run(dir, rl::find_checkpoint(dir, -1), po);
  // 75 policy steps of 0.02 s: rows at 1.0 s and 1.5 s
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[0].t, 1.0, 1e-12);
  EXPECT_NEAR(rows[1].t, 1.5, 1e-12);
  for (const rl::PlaySecond& r : rows) {
    for (double x : {r.vx, r.vy, r.wz, r.err_vxy, r.err_wz, r.height}) EXPECT_TRUE(std::isfinite(x));
    EXPECT_GE(r.err_vxy, 0.0);
    EXPECT_GE(r.falls, 0);
    EXPECT_LE(r.falls, 2 * 50);
  }
  // an untrained policy does not track 1 m/s: the error is most of the command
  EXPECT_GT(rows[0].err_vxy, 0.3);
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("policy " + rl::find_checkpoint(dir, -1) + ", 2 envs, command vx 1.00 vy 0.00 wz 0.00\n", 0), 0u) << text;
  EXPECT_NE(text.find(" t [s]       vx       vy       wz  |e_vxy|   |e_wz|   height   falls  alive\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n   1.5 "), std::string::npos) << text;
  po.num_envs = 0;
  EXPECT_THROW(rl::play_run(dir, rl::find_checkpoint(dir, -1), po), std::invalid_argument);
}

}  // namespace
