// herd terrain, run as a user would (popen of $HERD_BIN)
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "terrain/png.h"
#include "tests/support/herd_run.h"

namespace {

using test_support::HerdRun;
using test_support::herd;

}  // namespace

TEST(CmdTerrain, WritesPngAndPrintsFigures) {
  const auto png = std::filesystem::temp_directory_path() / "herd_cmd_terrain_test.png";
  std::filesystem::remove(png);
  const HerdRun r = herd("terrain --type stairs_up --level 3 --size 12 --seed 4 --png '" + png.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("terrain stairs_up level 3 (figure 0.2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("size 12.0 x 12.0 m, 121 x 121 vertices"), std::string::npos) << r.out;
  // 12 m field: platform 1.5 m, then floor((6 - 1.5) / 0.3) + 1 = 16 steps of 0.2 m
  EXPECT_NE(r.out.find("height min 0.0000 m, max 3.2000 m"), std::string::npos) << r.out;
  const auto img = terrain::read_png(png.string());
  EXPECT_EQ(img.width, 512);
  EXPECT_EQ(img.height, 512);
}

// the default size is the layout's field; the MJCF export is written too
TEST(CmdTerrain, LayoutSizeAndMjcf) {
  const auto xml = std::filesystem::temp_directory_path() / "herd_cmd_terrain_test.xml";
  const HerdRun r = herd("terrain --type rough --level 1 --mjcf '" + xml.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("size 144.0 x 144.0 m, 1441 x 1441 vertices at 0.100 m"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(xml));
  auto bin = xml;
  bin.replace_extension(".bin");
  EXPECT_EQ(std::filesystem::file_size(bin), 8u + 1441u * 1441u * 4u);
}

TEST(CmdTerrain, UnknownTypeIsAnError) {
  const HerdRun r = herd("terrain --type lava --level 1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("herd: error: unknown terrain type 'lava'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stairs_up"), std::string::npos) << r.out;
  const HerdRun bad_level = herd("terrain --type slope_up --level 7");
  EXPECT_NE(bad_level.status, 0);
  EXPECT_NE(bad_level.out.find("level 7"), std::string::npos) << bad_level.out;
}
