// Export of a heightfield to MuJoCo 2.2.2 (for the MuJoCo reference comparisons).
//
// MuJoCo 2.2.2's MJCF has no inline `elevation` attribute on <hfield> (its schema rejects it;
// that came in later versions), so the data goes to a file. We write MuJoCo's binary hfield
// format: int32 nrow, int32 ncol, then nrow x ncol float32, row-major; row r is at
// y = -size[1] + 2 size[1] r / (nrow - 1) and column c at x = -size[0] + 2 size[0] c / (ncol - 1)
// in the geom frame (row 0 at -y; unlike a PNG hfield, the binary one is not flipped).
// MuJoCo rescales the data to [0, 1] on load ((d - min) / (max - min), a constant field -> 0),
// and the surface is z = data * size[2] in the geom frame, with size[3] the thickness of the
// solid below z = 0. We write data = (h - h_min) / (h_max - h_min) and put the geom at
// (centre x, centre y, h_min) with size = (size_x / 2, size_y / 2, h_max - h_min, base), so
// MuJoCo's surface equals the Heightfield's up to float rounding. MuJoCo triangulates each cell
// along the diagonal (c, r) - (c+1, r+1), the same diagonal as sim::Heightfield.
#pragma once
#include <string>

#include "sim/heightfield.h"

namespace terrain {

struct MjcfHfield {
  std::string asset;  // <hfield .../> element for <asset>
  std::string geom;   // <geom type="hfield" .../> element for <worldbody>
};

// writes the binary hfield file at bin_path and returns the MJCF elements referring to it by
// file_ref (the path as the MJCF should name it, e.g. relative to the XML file); base = solid
// thickness below the lowest point (m). Throws std::runtime_error naming the path on failure.
MjcfHfield write_mjcf_hfield(const sim::Heightfield& f, const std::string& bin_path,
                             const std::string& file_ref, const std::string& name = "terrain",
                             double base = 1.0);

// a whole MJCF model with the field as the world's only geom: writes xml_path and, beside it,
// <xml stem>.bin
void write_mjcf_scene(const sim::Heightfield& f, const std::string& xml_path);

}  // namespace terrain
