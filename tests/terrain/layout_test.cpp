#include "terrain/layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

using terrain::TerrainKey;
using terrain::TerrainType;

namespace {

// one set of all 21 fields, shared by the tests of this file
const terrain::TerrainSet& full_set() {
  static const terrain::TerrainSet set(terrain::LayoutParams{}, terrain::TerrainSet::all_keys(), 2024);
  return set;
}

}  // namespace

TEST(TerrainLayout, AllKeysAndLookup) {
  const auto keys = terrain::TerrainSet::all_keys();
  ASSERT_EQ(keys.size(), 21u);
  const auto& set = full_set();
  EXPECT_EQ(set.keys().size(), 21u);
  // flat has no level: every level is the one flat field
  EXPECT_EQ(&set.field({TerrainType::Flat, 3}), &set.field({TerrainType::Flat, 0}));
  EXPECT_NE(&set.field({TerrainType::Rough, 1}), &set.field({TerrainType::Rough, 2}));
  const terrain::TerrainSet part(terrain::LayoutParams{}, {{TerrainType::SlopeUp, 2}, {TerrainType::SlopeUp, 2}}, 1);
  EXPECT_EQ(part.keys().size(), 1u);
  try {
    part.field({TerrainType::StairsDown, 1});
    FAIL() << "missing field returned";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("stairs_down level 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(part.field({TerrainType::SlopeUp, 4}), std::invalid_argument);
  std::printf("all 21 fields: %.1f MB\n", set.memory_bytes() / 1e6);
  EXPECT_LT(set.memory_bytes(), 300u * 1000 * 1000);
}

// the same seed gives the same rough fields; another seed other ones
TEST(TerrainLayout, Seeded) {
  const TerrainKey k{TerrainType::Rough, 3};
  terrain::LayoutParams lp;
  lp.reach = 4.0;  // small fields: only the seeding is under test
  const auto a = terrain::make_field(lp, k, 5), b = terrain::make_field(lp, k, 5), c = terrain::make_field(lp, k, 6);
  EXPECT_EQ(a.heights(), b.heights());
  EXPECT_NE(a.heights(), c.heights());
  EXPECT_NE(terrain::make_field(lp, {TerrainType::Rough, 2}, 5).heights(), a.heights());
}

// spawns: inside the spawn square, on the surface; platforms for pyramids, spread on rough
TEST(TerrainLayout, Spawns) {
  const auto& set = full_set();
  std::mt19937_64 rng(3);
  for (const TerrainKey& k : set.keys()) {
    const double a = set.spawn_half_extent(k);
    for (int n = 0; n < 50; ++n) {
      const terrain::Spawn s = set.spawn(k, rng);
      ASSERT_LE(std::abs(s.x), a);
      ASSERT_LE(std::abs(s.y), a);
      ASSERT_DOUBLE_EQ(s.z, set.field(k).height(s.x, s.y));
      if (k.type != TerrainType::Rough) {
        ASSERT_EQ(s.z, 0.0);  // on the platform (or flat ground)
      }
    }
  }
  EXPECT_EQ(set.spawn_half_extent({TerrainType::StairsUp, 0}), 0.5);
  EXPECT_EQ(set.spawn_half_extent({TerrainType::SlopeDown, 0}), 0.0);
  EXPECT_EQ(set.spawn_half_extent({TerrainType::Rough, 0}), 8.0);
}

// SPEC 3: a robot stays on its task's terrain for a whole episode. From any spawn (the centre
// and the corners of the spawn square), a straight 60 m walk in any direction stays inside the
// field with a 2.3 m margin (height scan half-diagonal 1.3 m + body) and meets only terrain of
// its type and level: stairs and slopes go monotonically up (down) with no rise steeper than the
// level's step or gradient (sqrt 2 times on the ridge cells the triangulation cuts across),
// rough stays in [0, h_max], flat stays flat.
TEST(TerrainLayout, SixtyMetreWalkStaysOnTerrain) {
  const auto& set = full_set();
  const double ds = 0.05, reach = 60.0, margin = 2.3;
  for (const TerrainKey& k : set.keys()) {
    const auto& f = set.field(k);
    const double half = set.half_size(k), a = set.spawn_half_extent(k);
    const double fig = terrain::level_value(set.params().gen.levels, k.type, k.level);
    const bool stairs = k.type == TerrainType::StairsUp || k.type == TerrainType::StairsDown;
    const bool slope = k.type == TerrainType::SlopeUp || k.type == TerrainType::SlopeDown;
    const double sign = (k.type == TerrainType::StairsDown || k.type == TerrainType::SlopeDown) ? -1 : 1;
    const double max_dz = stairs ? std::sqrt(2.0) * fig * ds / 0.1 : std::sqrt(2.0) * fig * ds;
    for (auto [sx, sy] : {std::pair{0.0, 0.0}, std::pair{a, a}, std::pair{-a, a}, std::pair{a, -a}}) {
      for (int d = 0; d < 72; ++d) {
        const double th = d * std::numbers::pi / 36 + 0.003;
        const double cx = std::cos(th), cy = std::sin(th);
        double prev = f.height(sx, sy);
        for (double s = ds; s <= reach + 1e-9; s += ds) {
          const double x = sx + s * cx, y = sy + s * cy;
          ASSERT_LE(std::abs(x) + margin, half) << terrain::terrain_type_name(k.type);
          ASSERT_LE(std::abs(y) + margin, half);
          const double z = f.height(x, y);
          if (stairs || slope) {
            ASSERT_GE((z - prev) * sign, -1e-5) << terrain::terrain_type_name(k.type) << " level "
                                                 << k.level << " dir " << d << " at " << s;
            ASSERT_LE(std::abs(z - prev), max_dz + 1e-5);
          } else if (k.type == TerrainType::Rough) {
            ASSERT_GE(z, 0.0);
            ASSERT_LE(z, fig + 1e-6);
          } else {
            ASSERT_EQ(z, 0.0);
          }
          prev = z;
        }
        // the walk really climbs (descends): by the level's figure over the 60 m
        if ((stairs || slope) && fig > 0.0) {
          const double chebyshev = std::max(std::abs(sx + reach * cx), std::abs(sy + reach * cy));
          const double expect = stairs ? fig * std::floor((chebyshev - 1.5) / 0.3 + 1) : fig * (chebyshev - 1.0);
          ASSERT_NEAR(prev * sign, expect, stairs ? fig + 1e-4 : 1e-3);
        }
      }
    }
  }
}
