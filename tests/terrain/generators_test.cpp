#include "terrain/generators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

using terrain::TerrainType;

namespace {

// a small field keeps the tests fast; the shapes do not depend on the size
terrain::GeneratorParams small(double half = 8.0) {
  terrain::GeneratorParams p;
  p.half_size = half;
  return p;
}

// heights along a ray from the spawn, every ds metres up to length
std::vector<double> profile(const sim::Heightfield& f, double angle, double length, double ds) {
  std::vector<double> z;
  for (double s = 0.0; s <= length; s += ds) z.push_back(f.height(s * std::cos(angle), s * std::sin(angle)));
  return z;
}

}  // namespace

TEST(TerrainType, NamesRoundTripAndUnknownIsAnError) {
  for (TerrainType t : terrain::all_terrain_types())
    EXPECT_EQ(terrain::parse_terrain_type(terrain::terrain_type_name(t)), t);
  EXPECT_EQ(terrain::parse_terrain_type("stairs_down"), TerrainType::StairsDown);
  try {
    terrain::parse_terrain_type("stairs");
    FAIL() << "unknown name accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'stairs'"), std::string::npos) << m;
    EXPECT_NE(m.find("slope_down"), std::string::npos) << m;
  }
}

// the paper's figures, linear from level 0 to level 3
TEST(TerrainLevels, PaperFigures) {
  const terrain::LevelTable t;
  const double stairs[4] = {0.05, 0.10, 0.15, 0.20}, rough[4] = {0.02, 0.0466666667, 0.0733333333, 0.10};
  for (int l = 0; l < 4; ++l) {
    EXPECT_NEAR(terrain::level_value(t, TerrainType::StairsUp, l), stairs[l], 1e-12);
    EXPECT_NEAR(terrain::level_value(t, TerrainType::StairsDown, l), stairs[l], 1e-12);
    EXPECT_NEAR(terrain::level_value(t, TerrainType::SlopeUp, l), 0.4 * l / 3, 1e-12);
    EXPECT_NEAR(terrain::level_value(t, TerrainType::SlopeDown, l), 0.4 * l / 3, 1e-12);
    EXPECT_NEAR(terrain::level_value(t, TerrainType::Rough, l), rough[l], 1e-9);
    EXPECT_EQ(terrain::level_value(t, TerrainType::Flat, l), 0.0);
  }
  EXPECT_THROW(terrain::level_value(t, TerrainType::Rough, 4), std::invalid_argument);
  EXPECT_THROW(terrain::level_value(t, TerrainType::Rough, -1), std::invalid_argument);
}

TEST(TerrainGenerators, RejectBadParams) {
  auto p = small();
  p.step_width = 0.25;
  try {
    terrain::flat_field(p);
    FAIL() << "step width off the grid accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_width"), std::string::npos) << e.what();
  }
  p = small();
  p.resolution = -0.1;
  EXPECT_THROW(terrain::flat_field(p), std::invalid_argument);
  p = small();
  p.stairs_platform = 2.9;  // odd number of cells: not centred on a vertex
  EXPECT_THROW(terrain::flat_field(p), std::invalid_argument);
}

TEST(TerrainGenerators, FlatIsZeroAndCentred) {
  const auto f = terrain::flat_field(small());
  EXPECT_EQ(f.nx(), 161);
  EXPECT_DOUBLE_EQ(f.origin_x(), -8.0);
  EXPECT_EQ(f.min_height(), 0.0f);
  EXPECT_EQ(f.max_height(), 0.0f);
}

// stairs: 3 m platform at height 0, steps of 0.3 m rising (or falling) by the level's height
TEST(TerrainGenerators, StairsStepsAndPlatform) {
  const auto p = small();
  std::mt19937_64 rng(1);
  for (int level = 0; level < 4; ++level)
    for (TerrainType t : {TerrainType::StairsUp, TerrainType::StairsDown}) {
      const double s = terrain::level_value(p.levels, t, level) * (t == TerrainType::StairsUp ? 1 : -1);
      const auto f = terrain::generate(p, t, level, rng);
      // platform: the flat top spans +-1.4 m, the first riser is the cell [1.4, 1.5]
      for (double x = -1.4; x <= 1.4 + 1e-9; x += 0.05)
        for (double y = -1.4; y <= 1.4 + 1e-9; y += 0.05) ASSERT_NEAR(f.height(x, y), 0.0, 1e-9);
      EXPECT_NEAR(f.height(1.5, 0.3), s, 1e-6);
      EXPECT_NEAR(f.height(-0.7, -1.5), s, 1e-6);
      // treads: step n covers Chebyshev distance [1.5 + 0.3 (n-1), 1.5 + 0.3 n - 0.1]
      for (int n = 1; n <= 20; ++n) {
        const double d0 = 1.5 + 0.3 * (n - 1), d1 = d0 + 0.2;
        for (double d = d0; d <= d1 + 1e-9; d += 0.05) {
          ASSERT_NEAR(f.height(d, 0.0), n * s, 1e-5 * n) << "step " << n << " at " << d;
          ASSERT_NEAR(f.height(-0.3 * d, -d), n * s, 1e-5 * n);
        }
        // riser: halfway up over the next cell
        ASSERT_NEAR(f.height(d1 + 0.05, 0.0), (n + 0.5) * s, 1e-5 * n);
      }
      // along any ray the height changes monotonically, by at most one step per riser cell
      for (int a = 0; a < 36; ++a) {
        const auto z = profile(f, a * std::numbers::pi / 18, 7.0, 0.02);
        for (std::size_t k = 1; k < z.size(); ++k) {
          ASSERT_GE((z[k] - z[k - 1]) * (s > 0 ? 1 : -1), -1e-6);
          ASSERT_LE(std::abs(z[k] - z[k - 1]), std::abs(s) * 0.2 / 0.1 * 1.5 + 1e-6);
        }
      }
    }
}

// slopes: flat 2 m platform, then faces of the level's gradient
TEST(TerrainGenerators, SlopeGradient) {
  const auto p = small();
  std::mt19937_64 rng(1);
  for (int level = 0; level < 4; ++level)
    for (TerrainType t : {TerrainType::SlopeUp, TerrainType::SlopeDown}) {
      const double g = terrain::level_value(p.levels, t, level) * (t == TerrainType::SlopeUp ? 1 : -1);
      const auto f = terrain::generate(p, t, level, rng);
      EXPECT_EQ(f.height(0.9, -0.9), 0.0);
      for (double x : {1.05, 2.0, 4.5, 7.5}) {
        EXPECT_NEAR(f.height(x, 0.3), g * (x - 1.0), 1e-5);
        EXPECT_NEAR(f.height(0.2, -x), g * (x - 1.0), 1e-5);
        double h, gx, gy;
        f.height_gradient(x, 0.3, h, gx, gy);
        EXPECT_NEAR(gx, g, 1e-4);
        EXPECT_NEAR(gy, 0.0, 1e-4);
      }
      // a ray's slope never exceeds the gradient and keeps its sign
      for (int a = 0; a < 36; ++a) {
        const auto z = profile(f, a * std::numbers::pi / 18 + 0.01, 7.0, 0.05);
        for (std::size_t k = 1; k < z.size(); ++k) {
          const double dz = z[k] - z[k - 1];
          ASSERT_LE(std::abs(dz), std::abs(g) * 0.05 + 1e-5);
          ASSERT_GE(dz * (g >= 0 ? 1 : -1), -1e-6);
        }
      }
    }
}

// rough: heights k * 0.005 uniform in [0, h_max]; seeded
TEST(TerrainGenerators, RoughBoundsAndDistribution) {
  const auto p = small();
  for (int level = 0; level < 4; ++level) {
    const double hmax = terrain::level_value(p.levels, TerrainType::Rough, level);
    std::mt19937_64 rng(42);
    const auto f = terrain::generate(p, TerrainType::Rough, level, rng);
    EXPECT_GE(f.min_height(), 0.0f);
    EXPECT_LE(f.max_height(), float(hmax) + 1e-6f);
    EXPECT_GE(f.max_height(), float(hmax - 0.005) - 1e-6f);
    std::set<int> values;
    double sum = 0.0;
    for (float z : f.heights()) {
      const double k = z / 0.005;
      ASSERT_NEAR(k, std::round(k), 1e-3);
      values.insert(int(std::round(k)));
      sum += z;
    }
    const int K = int(std::floor(hmax / 0.005 + 1e-9));
    EXPECT_EQ(int(values.size()), K + 1);  // every value of the range occurs
    EXPECT_NEAR(sum / f.heights().size(), K * 0.005 / 2, 0.01 * hmax);
  }
}

TEST(TerrainGenerators, RoughSeededDeterminism) {
  const auto p = small(4.0);
  std::mt19937_64 a(7), b(7), c(8);
  const auto fa = terrain::random_uniform_field(p, 0.1, a);
  const auto fb = terrain::random_uniform_field(p, 0.1, b);
  const auto fc = terrain::random_uniform_field(p, 0.1, c);
  EXPECT_EQ(fa.heights(), fb.heights());
  EXPECT_NE(fa.heights(), fc.heights());
  std::size_t same = 0;
  for (std::size_t k = 0; k < fa.heights().size(); ++k) same += fa.heights()[k] == fc.heights()[k];
  EXPECT_LT(same, fa.heights().size() / 5);  // 21 values: ~5% agree by chance
}

// a downsampled scale of 0.3 m: samples every third vertex, interpolated in between
TEST(TerrainGenerators, RoughDownsampled) {
  auto p = small(3.0);
  p.rough_downsampled_scale = 0.3;
  std::mt19937_64 rng(5);
  const auto f = terrain::random_uniform_field(p, 0.1, rng);
  int off_grid = 0;
  for (int j = 0; j < f.ny(); ++j)
    for (int i = 0; i < f.nx(); ++i) {
      const double k = f.at(i, j) / 0.005;
      if (i % 3 == 0 && j % 3 == 0) {
        ASSERT_NEAR(k, std::round(k), 1e-3);
      } else {
        off_grid += std::abs(k - std::round(k)) > 1e-3;
      }
      if (i % 3 == 1 && j % 3 == 0 && i + 2 < f.nx()) {  // linear along x between samples
        ASSERT_NEAR(f.at(i, j), (2 * f.at(i - 1, j) + f.at(i + 2, j)) / 3, 1e-6);
      }
    }
  EXPECT_GT(off_grid, 0);
}

// the stair heights are exact multiples of the step in float
TEST(TerrainGenerators, NoNegativeZero) {
  std::mt19937_64 rng(1);
  const auto f = terrain::generate(small(), TerrainType::StairsDown, 3, rng);
  EXPECT_FALSE(std::signbit(f.max_height()));
}

// a finer grid (0.05 m, SPEC 3 allows it): same steps and platform, steeper risers
TEST(TerrainGenerators, FinerResolution) {
  auto p = small(4.0);
  p.resolution = 0.05;
  const auto f = terrain::pyramid_stairs_field(p, 0.1);
  EXPECT_EQ(f.nx(), 161);
  EXPECT_NEAR(f.height(1.45, 0.0), 0.0, 1e-9);   // flat top to 1.45 m
  EXPECT_NEAR(f.height(1.5, 0.0), 0.1, 1e-6);    // first tread from 1.5 m
  EXPECT_NEAR(f.height(1.75, 0.0), 0.1, 1e-6);
  EXPECT_NEAR(f.height(1.8, 0.0), 0.2, 1e-6);    // period 0.3 m
  EXPECT_NEAR(f.height(1.775, 0.0), 0.15, 1e-6); // riser of one 0.05 m cell
}
