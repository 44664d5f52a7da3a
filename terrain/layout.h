// The terrain layout: one large field per (type, level), shared by every env of that task.
//
// Decision: large fields, not periodic tiles.
// - What a robot meets: an episode is 20 s at up to 3 m/s, so a robot can walk 60 m from its
//   spawn. Each field reaches `reach + margin` (60 + 4 m) beyond the farthest spawn point in every
//   direction, so a robot on stairs_up climbs stairs of its level for the whole episode, whatever
//   its heading (on a pyramid every straight line away from the spawn goes up monotonically).
//   8 m periodic tiles (mirrored so heights join) would instead alternate up and down every
//   2.5 m of stairs, which makes "ascending" and "descending" the same task after one tile.
// - Worlds: each env is its own world (SPEC 2: no robot-robot collisions), so every env of a task
//   spawns on the same field: 21 fields in all (flat, and 5 types x 4 levels), whatever the number
//   of envs. Pyramid fields spawn on their platform (uniform within it, 1.0 m inside its edge:
//   stairs within 0.5 m of the centre, slopes at the centre of their 2 m platform);
//   rough fields spawn uniformly in a 16 m square so that robots do not all meet the same bumps;
//   flat spawns at the origin.
// - Memory (0.1 m resolution, float heights + min/max pyramid of 2/3 the heights' size):
//   half size 64 m (flat, slopes), 64.5 m (stairs) -> 1281^2 .. 1291^2 vertices = 6.6-6.7 MB
//   of heights + 4.3-4.4 MB of pyramid = 10.9-11.1 MB per field; rough: half size 72 m ->
//   1441^2 = 8.3 MB + 5.5 MB = 13.8 MB. All 21 fields: 243 MB (herd terrain's memory figure,
//   TerrainSet::memory_bytes()). Experiment B (6 fields at level 2) ~70 MB.
// - Cache: an env touches a few kB around its base per step (the 2.4 x 1.0 m scan, four feet);
//   the fields as a whole do not fit in cache either way, the working set per env does.
// - Heights grow with distance: level 3 stairs reach +-42 m at the field's edge, level 3 slopes
//   +-26 m; float heights keep 4e-6 m resolution there.
#pragma once
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "sim/heightfield.h"
#include "terrain/generators.h"

namespace terrain {

struct TerrainKey {
  TerrainType type = TerrainType::Flat;
  int level = 0;  // 0..3; ignored for flat
  bool operator==(const TerrainKey&) const = default;
};

struct LayoutParams {
  GeneratorParams gen;          // shapes and levels; gen.half_size is set from reach below
  double reach = 60.0;          // m a robot can walk in one episode: 3 m/s x 20 s
  double margin = 4.0;          // m beyond reach: scan half-diagonal (1.3 m), body, pushes
  double rough_spawn_half = 8.0;        // rough spawns: uniform in a square of this half size, m
  // pyramid spawns stay this far inside the platform edge, m: 1.0 keeps every foot of ANYmal D (up to
  // about 0.5 m from the base centre at any yaw) on a stairs platform (IsaacLab: +-0.5 m on 3 m)
  double platform_spawn_inset = 1.0;
};

struct Spawn {
  double x = 0.0, y = 0.0, z = 0.0;  // z = surface height at (x, y)
};

class TerrainSet {
 public:
  // builds the fields of `keys` (duplicates and flat at any level are merged); rough fields are
  // seeded from (seed, type, level)
  TerrainSet(const LayoutParams& params, const std::vector<TerrainKey>& keys, std::uint64_t seed);

  // flat, then stairs_up 0..3, stairs_down 0..3, slope_up 0..3, slope_down 0..3, rough 0..3
  static std::vector<TerrainKey> all_keys();

  bool has(TerrainKey k) const;
  // the field of k; throws std::out_of_range naming the key when it was not built
  const sim::Heightfield& field(TerrainKey k) const;
  // half size of the square around the origin in which spawns are drawn
  double spawn_half_extent(TerrainKey k) const;
  // a spawn point uniform in that square, on the surface
  Spawn spawn(TerrainKey k, std::mt19937_64& rng) const;
  // half size of field k's square, m
  double half_size(TerrainKey k) const;
  const std::vector<TerrainKey>& keys() const { return keys_; }
  std::size_t memory_bytes() const;
  const LayoutParams& params() const { return params_; }

 private:
  int slot(TerrainKey k) const;  // index into fields_, -1 if not built

  LayoutParams params_;
  std::vector<TerrainKey> keys_;
  std::vector<sim::Heightfield> fields_;
  std::vector<double> spawn_half_;
  std::array<int, kNumTerrainTypes * kNumLevels> slot_;
};

// normal form of a key: flat has level 0; throws std::invalid_argument for a level outside 0..3
TerrainKey normalize(TerrainKey k);
// spawn half extent of a type under params (0 flat; platform inset; rough_spawn_half)
double spawn_half_extent(const LayoutParams& p, TerrainType t);
// generator params of a field of type t: half size = spawn half + reach + margin, on the grid
GeneratorParams field_params(const LayoutParams& p, TerrainType t);
// the seed of the rng of field k in a set seeded with `seed`
std::uint64_t field_seed(std::uint64_t seed, TerrainKey k);
// the field of (type, level) alone, seeded as TerrainSet seeds it
sim::Heightfield make_field(const LayoutParams& p, TerrainKey k, std::uint64_t seed);

}  // namespace terrain
