#include "terrain/generators.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace terrain {

namespace {

const char* const kNames[kNumTerrainTypes] = {"flat",      "stairs_up",  "stairs_down",
                                              "slope_up",  "slope_down", "rough"};

// x / res as a whole number of cells, or an error naming the parameter
int whole_cells(const char* what, double x, double res) {
  const double c = x / res;
  const double r = std::round(c);
  if (!(std::abs(c - r) < 1e-6) || r < 0.0)
    throw std::invalid_argument("terrain: " + std::string(what) + " = " + std::to_string(x) +
                                " m is not a whole number of cells of " + std::to_string(res) + " m");
  return int(r);
}

void positive(const char* what, double x) {
  if (!(x > 0.0) || !std::isfinite(x))
    throw std::invalid_argument("terrain: " + std::string(what) + " must be positive, got " +
                                std::to_string(x));
}

// grid of the field: (2 N + 1)^2 vertices centred on the origin, spawn vertex (N, N)
struct Grid {
  int n;      // vertices per axis
  int c;      // index of the centre vertex
  double res;
  double origin;
};

Grid grid_of(const GeneratorParams& p) {
  validate(p);
  const int half = whole_cells("half_size", p.half_size, p.resolution);
  return {2 * half + 1, half, p.resolution, -half * p.resolution};
}

sim::Heightfield make(const Grid& g, std::vector<float> h) {
  return sim::Heightfield(g.n, g.n, g.res, g.origin, g.origin, std::move(h));
}

// Chebyshev distance of vertex (i, j) from the centre, in cells
int cheb(const Grid& g, int i, int j) { return std::max(std::abs(i - g.c), std::abs(j - g.c)); }

}  // namespace

const char* terrain_type_name(TerrainType t) { return kNames[int(t)]; }

TerrainType parse_terrain_type(const std::string& name) {
  for (int k = 0; k < kNumTerrainTypes; ++k)
    if (name == kNames[k]) return TerrainType(k);
  std::string valid;
  for (int k = 0; k < kNumTerrainTypes; ++k) valid += std::string(k ? ", " : "") + kNames[k];
  throw std::invalid_argument("unknown terrain type '" + name + "' (valid: " + valid + ")");
}

const std::vector<TerrainType>& all_terrain_types() {
  static const std::vector<TerrainType> all = {TerrainType::Flat,    TerrainType::StairsUp,
                                               TerrainType::StairsDown, TerrainType::SlopeUp,
                                               TerrainType::SlopeDown,  TerrainType::Rough};
  return all;
}

double level_value(const LevelTable& t, TerrainType type, int level) {
  if (level < 0 || level >= kNumLevels)
    throw std::invalid_argument("terrain: level " + std::to_string(level) + " outside [0, " +
                                std::to_string(kNumLevels - 1) + "]");
  const double a = double(level) / double(kNumLevels - 1);
  auto lerp = [a](const double (&r)[2]) { return r[0] + a * (r[1] - r[0]); };
  switch (type) {
    case TerrainType::Flat: return 0.0;
    case TerrainType::StairsUp:
    case TerrainType::StairsDown: return lerp(t.stairs_step_height);
    case TerrainType::SlopeUp:
    case TerrainType::SlopeDown: return lerp(t.slope_gradient);
    case TerrainType::Rough: return lerp(t.rough_max_height);
  }
  throw std::invalid_argument("terrain: bad terrain type " + std::to_string(int(type)));
}

void validate(const GeneratorParams& p) {
  positive("resolution", p.resolution);
  positive("half_size", p.half_size);
  positive("step_width", p.step_width);
  positive("stairs_platform", p.stairs_platform);
  positive("slope_platform", p.slope_platform);
  positive("rough_noise_step", p.rough_noise_step);
  positive("rough_downsampled_scale", p.rough_downsampled_scale);
  whole_cells("half_size", p.half_size, p.resolution);
  if (whole_cells("step_width", p.step_width, p.resolution) < 1)
    throw std::invalid_argument("terrain: step_width must be at least one cell");
  // platforms are centred on a vertex: an even number of cells
  if (whole_cells("stairs_platform", p.stairs_platform, 2 * p.resolution) < 1)
    throw std::invalid_argument("terrain: stairs_platform must be at least two cells");
  if (whole_cells("slope_platform", p.slope_platform, 2 * p.resolution) < 1)
    throw std::invalid_argument("terrain: slope_platform must be at least two cells");
  if (whole_cells("rough_downsampled_scale", p.rough_downsampled_scale, p.resolution) < 1)
    throw std::invalid_argument("terrain: rough_downsampled_scale must be at least one cell");
  for (int k = 0; k < 2; ++k) {
    const LevelTable& t = p.levels;
    if (!(t.stairs_step_height[k] >= 0.0) || !(t.slope_gradient[k] >= 0.0) ||
        !(t.rough_max_height[k] >= 0.0) || !std::isfinite(t.stairs_step_height[k]) ||
        !std::isfinite(t.slope_gradient[k]) || !std::isfinite(t.rough_max_height[k]))
      throw std::invalid_argument("terrain: level figures must be finite and >= 0");
  }
}

int field_vertices(const GeneratorParams& p) { return grid_of(p).n; }

sim::Heightfield flat_field(const GeneratorParams& p) {
  const Grid g = grid_of(p);
  return make(g, std::vector<float>(std::size_t(g.n) * g.n, 0.0f));
}

// a vertex at Chebyshev distance d cells belongs to step floor((d - P) / W) + 1 once d >= P
// (P = half platform, W = step width, both in cells): the platform's flat top spans P - 1 cells
// either side of the spawn and each step rises over the one cell before its tread
sim::Heightfield pyramid_stairs_field(const GeneratorParams& p, double step_height) {
  const Grid g = grid_of(p);
  const int P = whole_cells("stairs_platform", p.stairs_platform / 2, p.resolution);
  const int W = whole_cells("step_width", p.step_width, p.resolution);
  std::vector<float> h(std::size_t(g.n) * g.n);
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const int d = cheb(g, i, j);
      const int step = d < P ? 0 : (d - P) / W + 1;
      h[std::size_t(j) * g.n + i] = float(step * step_height) + 0.0f;  // no -0
    }
  return make(g, std::move(h));
}

// h = g max(0, d - P): four planar faces meeting the flat platform
sim::Heightfield pyramid_slope_field(const GeneratorParams& p, double gradient) {
  const Grid g = grid_of(p);
  const int P = whole_cells("slope_platform", p.slope_platform / 2, p.resolution);
  std::vector<float> h(std::size_t(g.n) * g.n);
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const int d = std::max(cheb(g, i, j) - P, 0);
      h[std::size_t(j) * g.n + i] = float(gradient * d * g.res) + 0.0f;
    }
  return make(g, std::move(h));
}

// heights k * noise_step, k uniform in {0, ..., K} with K = floor(max / noise_step), drawn on a
// grid of M cells spacing (row by row, x fastest), then interpolated over each coarse cell with
// the heightfield's own triangulation
sim::Heightfield random_uniform_field(const GeneratorParams& p, double max_height, std::mt19937_64& rng) {
  const Grid g = grid_of(p);
  if (!(max_height >= 0.0) || !std::isfinite(max_height))
    throw std::invalid_argument("terrain: rough max height must be >= 0, got " + std::to_string(max_height));
  const int M = whole_cells("rough_downsampled_scale", p.rough_downsampled_scale, p.resolution);
  const std::uint64_t K = std::uint64_t(std::floor(max_height / p.rough_noise_step + 1e-9));
  const int nc = (g.n - 1 + M - 1) / M + 1;  // coarse vertices per axis (covering the field)
  std::vector<float> coarse(std::size_t(nc) * nc);
  for (auto& c : coarse) c = float(double(rng() % (K + 1)) * p.rough_noise_step);
  std::vector<float> h(std::size_t(g.n) * g.n);
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const int ci = i / M, cj = j / M;
      const double u = double(i - ci * M) / M, v = double(j - cj * M) / M;
      const int ci1 = std::min(ci + 1, nc - 1), cj1 = std::min(cj + 1, nc - 1);
      const double h00 = coarse[std::size_t(cj) * nc + ci], h10 = coarse[std::size_t(cj) * nc + ci1];
      const double h01 = coarse[std::size_t(cj1) * nc + ci], h11 = coarse[std::size_t(cj1) * nc + ci1];
      const double z = u >= v ? h00 + (h10 - h00) * u + (h11 - h10) * v
                              : h00 + (h11 - h01) * u + (h01 - h00) * v;
      h[std::size_t(j) * g.n + i] = float(z);
    }
  return make(g, std::move(h));
}

sim::Heightfield generate(const GeneratorParams& p, TerrainType type, int level, std::mt19937_64& rng) {
  const double x = level_value(p.levels, type, level);
  switch (type) {
    case TerrainType::Flat: return flat_field(p);
    case TerrainType::StairsUp: return pyramid_stairs_field(p, x);
    case TerrainType::StairsDown: return pyramid_stairs_field(p, -x);
    case TerrainType::SlopeUp: return pyramid_slope_field(p, x);
    case TerrainType::SlopeDown: return pyramid_slope_field(p, -x);
    case TerrainType::Rough: return random_uniform_field(p, x, rng);
  }
  throw std::invalid_argument("terrain: bad terrain type " + std::to_string(int(type)));
}

}  // namespace terrain
