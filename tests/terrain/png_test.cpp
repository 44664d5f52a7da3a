#include "terrain/png.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>

#include "terrain/generators.h"

namespace {

std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "herd_terrain_png_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace

// write a stairs picture, read it back with libpng: size, many colours, the platform darker
// than the highest steps (blue low -> white high)
TEST(TerrainPng, RoundTrip) {
  terrain::GeneratorParams p;
  p.half_size = 6.0;
  const auto f = terrain::pyramid_stairs_field(p, 0.15);
  const auto img = terrain::render_field(f, 2048, 240);
  EXPECT_EQ(img.width, 240);
  EXPECT_EQ(img.height, 240);
  const auto path = temp_path("stairs.png");
  terrain::write_png(path.string(), img);
  const auto back = terrain::read_png(path.string());
  ASSERT_EQ(back.width, 240);
  ASSERT_EQ(back.height, 240);
  EXPECT_EQ(back.rgb, img.rgb);
  std::set<int> colours;
  for (std::size_t k = 0; k < back.rgb.size(); k += 3)
    colours.insert(back.rgb[k] << 16 | back.rgb[k + 1] << 8 | back.rgb[k + 2]);
  EXPECT_GT(colours.size(), 20u);
  // centre pixel (platform, lowest) is blue-dominant; a corner (highest) is bright
  const auto* c = &back.rgb[(120 * 240 + 120) * 3];
  const auto* e = &back.rgb[(2 * 240 + 120) * 3];
  EXPECT_GT(c[2], c[0]);
  EXPECT_GT(e[0] + e[1] + e[2], c[0] + c[1] + c[2]);
}

// one pixel per vertex up to max_pixels, then subsampled
TEST(TerrainPng, SizeFollowsTheField) {
  terrain::GeneratorParams p;
  p.half_size = 20.0;
  std::mt19937_64 rng(1);
  const auto f = terrain::random_uniform_field(p, 0.1, rng);  // 401 vertices
  EXPECT_EQ(terrain::render_field(f).width, 512);
  EXPECT_EQ(terrain::render_field(f, 2048, 100).width, 401);
  EXPECT_EQ(terrain::render_field(f, 200, 100).width, 200);
}

TEST(TerrainPng, Errors) {
  EXPECT_THROW(terrain::read_png("/nonexistent/herd.png"), std::runtime_error);
  const auto txt = temp_path("not_a.png");
  std::ofstream(txt) << "hello, not a png";
  try {
    terrain::read_png(txt.string());
    FAIL() << "text read as a PNG";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not_a.png"), std::string::npos) << e.what();
  }
  terrain::RgbImage img{2, 2, std::vector<std::uint8_t>(12, 7)};
  EXPECT_THROW(terrain::write_png("/nonexistent/dir/x.png", img), std::runtime_error);
  img.rgb.resize(5);
  EXPECT_THROW(terrain::write_png(temp_path("bad.png").string(), img), std::invalid_argument);
}
