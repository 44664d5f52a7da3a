#include "terrain/layout.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace terrain {

namespace {

// splitmix64 (Steele, Lea, Flood 2014): decorrelates the per-field seeds
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string key_name(TerrainKey k) {
  return std::string(terrain_type_name(k.type)) + " level " + std::to_string(k.level);
}

}  // namespace

TerrainKey normalize(TerrainKey k) {
  if (int(k.type) < 0 || int(k.type) >= kNumTerrainTypes)
    throw std::invalid_argument("terrain: bad terrain type " + std::to_string(int(k.type)));
  if (k.level < 0 || k.level >= kNumLevels)
    throw std::invalid_argument("terrain: level " + std::to_string(k.level) + " of " +
                                terrain_type_name(k.type) + " outside [0, 3]");
  if (k.type == TerrainType::Flat) k.level = 0;
  return k;
}

double spawn_half_extent(const LayoutParams& p, TerrainType t) {
  switch (t) {
    case TerrainType::Flat: return 0.0;
    case TerrainType::StairsUp:
    case TerrainType::StairsDown: return std::max(0.0, p.gen.stairs_platform / 2 - p.platform_spawn_inset);
    case TerrainType::SlopeUp:
    case TerrainType::SlopeDown: return std::max(0.0, p.gen.slope_platform / 2 - p.platform_spawn_inset);
    case TerrainType::Rough: return p.rough_spawn_half;
  }
  throw std::invalid_argument("terrain: bad terrain type " + std::to_string(int(t)));
}

GeneratorParams field_params(const LayoutParams& p, TerrainType t) {
  for (auto [name, v] : {std::pair{"reach", p.reach}, std::pair{"margin", p.margin},
                         std::pair{"rough_spawn_half", p.rough_spawn_half},
                         std::pair{"platform_spawn_inset", p.platform_spawn_inset}})
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("terrain layout: ") + name + " must be >= 0, got " +
                                  std::to_string(v));
  GeneratorParams g = p.gen;
  const double need = spawn_half_extent(p, t) + p.reach + p.margin;
  g.half_size = std::ceil(need / g.resolution - 1e-9) * g.resolution;
  return g;
}

std::uint64_t field_seed(std::uint64_t seed, TerrainKey k) {
  k = normalize(k);
  return mix(seed ^ mix(std::uint64_t(int(k.type)) * 16 + std::uint64_t(k.level)));
}

sim::Heightfield make_field(const LayoutParams& p, TerrainKey k, std::uint64_t seed) {
  k = normalize(k);
  std::mt19937_64 rng(field_seed(seed, k));
  return generate(field_params(p, k.type), k.type, k.level, rng);
}

TerrainSet::TerrainSet(const LayoutParams& params, const std::vector<TerrainKey>& keys, std::uint64_t seed)
    : params_(params) {
  slot_.fill(-1);
  for (TerrainKey k : keys) {
    k = normalize(k);
    const int s = int(k.type) * kNumLevels + k.level;
    if (slot_[s] >= 0) continue;
    slot_[s] = int(fields_.size());
    keys_.push_back(k);
    fields_.push_back(make_field(params, k, seed));
    spawn_half_.push_back(terrain::spawn_half_extent(params, k.type));
  }
}

std::vector<TerrainKey> TerrainSet::all_keys() {
  std::vector<TerrainKey> keys = {{TerrainType::Flat, 0}};
  for (TerrainType t : all_terrain_types())
    if (t != TerrainType::Flat)
      for (int l = 0; l < kNumLevels; ++l) keys.push_back({t, l});
  return keys;
}

int TerrainSet::slot(TerrainKey k) const {
  k = normalize(k);
  return slot_[int(k.type) * kNumLevels + k.level];
}

bool TerrainSet::has(TerrainKey k) const { return slot(k) >= 0; }

const sim::Heightfield& TerrainSet::field(TerrainKey k) const {
  const int s = slot(k);
  if (s < 0) throw std::out_of_range("terrain set: no field for " + key_name(normalize(k)));
  return fields_[s];
}

double TerrainSet::spawn_half_extent(TerrainKey k) const {
  const int s = slot(k);
  if (s < 0) throw std::out_of_range("terrain set: no field for " + key_name(normalize(k)));
  return spawn_half_[s];
}

double TerrainSet::half_size(TerrainKey k) const { return field(k).size_x() / 2; }

Spawn TerrainSet::spawn(TerrainKey k, std::mt19937_64& rng) const {
  const sim::Heightfield& f = field(k);
  const double a = spawn_half_extent(k);
  // uniform in [-a, a] from 53 random bits
  auto draw = [&] { return a * (2.0 * double(rng() >> 11) * 0x1.0p-53 - 1.0); };
  Spawn s;
  s.x = draw();
  s.y = draw();
  s.z = f.height(s.x, s.y);
  return s;
}

std::size_t TerrainSet::memory_bytes() const {
  std::size_t n = 0;
  for (const auto& f : fields_) n += f.memory_bytes();
  return n;
}

}  // namespace terrain
