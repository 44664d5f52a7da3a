// Pictures of heightfields: a hillshade times a height colour ramp, written with libpng.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/heightfield.h"

namespace terrain {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes per pixel, row 0 = top
};

// a top view, north (+y) up and east (+x) right, sampling the surface at pixel centres: one
// pixel per vertex, but at least min_pixels and at most max_pixels along the longer side.
// Colour: low blue -> green -> yellow -> brown -> white high over [min_height, max_height];
// shade: Lambert light from the north-west, 45 deg up, on the surface's triangle normals.
RgbImage render_field(const sim::Heightfield& f, int max_pixels = 2048, int min_pixels = 512);

// writes an 8-bit RGB PNG; throws std::runtime_error naming the path on failure
void write_png(const std::string& path, const RgbImage& img);
// reads an 8-bit RGB or RGBA PNG (alpha dropped); throws std::runtime_error naming the path
RgbImage read_png(const std::string& path);

}  // namespace terrain
