// herd terrain: build one field of the layout, print its figures, and optionally write a picture
// (PNG) and a MuJoCo MJCF hfield scene of it.
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>

#include "terrain/generators.h"
#include "terrain/layout.h"
#include "terrain/mjcf_hfield.h"
#include "terrain/png.h"
#include "tools/command.h"

namespace {

struct Options {
  std::string type;
  int level = 0;
  std::string png;
  std::string mjcf;
  std::uint64_t seed = 1;
  double size = 0.0;  // side of the field, m; 0 = the layout's size
};

void run(const Options& o) {
  const terrain::TerrainKey key = terrain::normalize({terrain::parse_terrain_type(o.type), o.level});
  terrain::LayoutParams lp;
  sim::Heightfield field;
  if (!std::isfinite(o.size) || o.size < 0.0)
    throw std::invalid_argument("--size must be positive, got " + std::to_string(o.size));
  if (o.size > 0.0) {
    // a field of the requested side, seeded as the layout seeds it
    terrain::GeneratorParams g = lp.gen;
    g.half_size = std::round(o.size / 2 / g.resolution) * g.resolution;
    if (g.half_size < g.resolution)
      throw std::invalid_argument("--size " + std::to_string(o.size) + " is below two cells");
    std::mt19937_64 rng(terrain::field_seed(o.seed, key));
    field = terrain::generate(g, key.type, key.level, rng);
  } else {
    field = terrain::make_field(lp, key, o.seed);
  }
  std::printf("terrain %s level %d (figure %g), seed %llu\n", terrain::terrain_type_name(key.type),
              key.level, terrain::level_value(lp.gen.levels, key.type, key.level),
              (unsigned long long)o.seed);
  std::printf("size %.1f x %.1f m, %d x %d vertices at %.3f m, origin (%.1f, %.1f)\n", field.size_x(),
              field.size_y(), field.nx(), field.ny(), field.res(), field.origin_x(), field.origin_y());
  std::printf("height min %.4f m, max %.4f m\n", field.min_height(), field.max_height());
  std::printf("memory %.2f MB (heights and min/max pyramid)\n", field.memory_bytes() / 1e6);
  if (!o.png.empty()) {
    const terrain::RgbImage img = terrain::render_field(field);
    terrain::write_png(o.png, img);
    std::printf("wrote %s (%d x %d pixels)\n", o.png.c_str(), img.width, img.height);
  }
  if (!o.mjcf.empty()) {
    terrain::write_mjcf_scene(field, o.mjcf);
    std::printf("wrote %s\n", o.mjcf.c_str());
  }
}

const bool registered = tools::register_command(
    "terrain", "build one terrain field; print its size and heights; write a PNG or an MJCF",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--type", o->type, "flat | stairs_up | stairs_down | slope_up | slope_down | rough")
          ->required();
      sub.add_option("--level", o->level, "terrain level 0..3 (default 0)");
      sub.add_option("--png", o->png, "write a shaded picture of the field here");
      sub.add_option("--mjcf", o->mjcf, "write a MuJoCo MJCF scene (and its .bin hfield) here");
      sub.add_option("--seed", o->seed, "seed of the random terrains (default 1)");
      sub.add_option("--size", o->size, "side of the field in m (default: the layout's size)");
      sub.callback([o] { run(*o); });
    });

}  // namespace
