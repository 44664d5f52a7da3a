// Terrain generators of the paper's six types and four levels (SPEC 3; paper appendix, Table
// "Terrain Parameters for Scaled Locomotion Experiment").
//
// Every field is centred on the world origin: the spawn point is (0, 0), which is a grid vertex,
// and the spawn platform (or the flat ground around it) is at height 0.
//   flat         h = 0
//   stairs_up    inverted pyramid of steps: walking away from the spawn goes up (IsaacLab
//                HfPyramidStairsTerrainCfg with inverted = false seen from the platform, which
//                sits at the bottom here); stairs_down is the pyramid (steps go down)
//   slope_up     inverted pyramid of planes, h = g max(0, d - platform/2) with
//                d = max(|x|, |y|) (Chebyshev distance: four planar faces of gradient g);
//                slope_down is its negative
//   rough        IsaacLab HfRandomUniformTerrainCfg: heights drawn uniformly from
//                {0, noise_step, ..., h_max} on a grid of spacing downsampled_scale and
//                interpolated to the field resolution. IsaacLab's default downsampled_scale is
//                None = the horizontal scale (one independent sample per 0.1 m vertex); its
//                rough preset (ROUGH_TERRAINS_CFG) draws from (0.02, 0.10) m in steps of 0.02 m.
//                Herd defaults to one sample per vertex and the vertical resolution 0.005 m as
//                noise step, with the range [0, h_max] of SPEC 3. IsaacLab
//                upsamples with scipy's RectBivariateSpline (cubic, can overshoot the range);
//                Herd interpolates linearly along the triangulated surface (stays in [0, h_max]).
// Step edges, step widths and platforms are whole numbers of grid cells: a step of height s
// rises over one cell (the triangulated surface has no vertical faces), then its tread is flat.
// On the two pyramid ridges that run against the cell diagonal (x = -y), the triangulation cuts
// across the ridge: a strip one cell wide there has triangles of gradient up to sqrt(2) times the
// slope (or riser) gradient. MuJoCo's hfield of the same field has the same facets.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sim/heightfield.h"

namespace terrain {

enum class TerrainType { Flat, StairsUp, StairsDown, SlopeUp, SlopeDown, Rough };
constexpr int kNumTerrainTypes = 6;
constexpr int kNumLevels = 4;

// "flat", "stairs_up", "stairs_down", "slope_up", "slope_down", "rough"
const char* terrain_type_name(TerrainType t);
// inverse of terrain_type_name; throws std::invalid_argument listing the valid names
TerrainType parse_terrain_type(const std::string& name);
const std::vector<TerrainType>& all_terrain_types();

// the level figures, linear from level 0 to level 3 (paper appendix)
struct LevelTable {
  double stairs_step_height[2] = {0.05, 0.20};  // m, level 0 and level 3
  double slope_gradient[2] = {0.00, 0.40};      // rise over run
  double rough_max_height[2] = {0.02, 0.10};    // m
};

// shape parameters shared by all levels
struct GeneratorParams {
  double resolution = 0.1;         // m between grid vertices (SPEC 3: 0.1 m, finer allowed)
  double half_size = 64.0;         // the field spans [-half_size, half_size]^2, m
  double step_width = 0.3;         // stairs tread + riser, m
  double stairs_platform = 3.0;    // flat square platform at the spawn (stairs), m
  double slope_platform = 2.0;     // flat square platform at the spawn (slopes; IsaacLab's
                                   // rough preset uses 2.0 for its pyramid slopes), m
  double rough_noise_step = 0.005; // rough heights are multiples of this, m
  double rough_downsampled_scale = 0.1;  // spacing of the independent rough samples, m
  LevelTable levels;
};

// the level's figure: step height (stairs), gradient (slopes), max height (rough), 0 (flat).
// level in [0, 3], else std::invalid_argument
double level_value(const LevelTable& table, TerrainType type, int level);

// checks params (positive finite sizes; widths and scales whole multiples of the resolution);
// throws std::invalid_argument naming the parameter and value
void validate(const GeneratorParams& p);

// the field of (type, level); rng is used by rough only (the others are deterministic)
sim::Heightfield generate(const GeneratorParams& p, TerrainType type, int level, std::mt19937_64& rng);

// the individual generators (sizes from p; the figure passed explicitly)
sim::Heightfield flat_field(const GeneratorParams& p);
// step_height > 0 goes up away from the spawn, < 0 goes down
sim::Heightfield pyramid_stairs_field(const GeneratorParams& p, double step_height);
// gradient > 0 goes up away from the spawn, < 0 goes down
sim::Heightfield pyramid_slope_field(const GeneratorParams& p, double gradient);
sim::Heightfield random_uniform_field(const GeneratorParams& p, double max_height, std::mt19937_64& rng);

// number of vertices along each axis of a field of these params (odd: the spawn is a vertex)
int field_vertices(const GeneratorParams& p);

}  // namespace terrain
