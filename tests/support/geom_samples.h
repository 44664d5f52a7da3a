// Sample points of a geom in its own frame, for tests that check by hand whether a body is inside
// the ground: box corners, edge and face midpoints and centre (27); a cylinder's two rims of 16
// points and their centres (34); 98 points of a sphere's surface.
#pragma once
#include <cmath>
#include <vector>

#include "sim/model.h"

namespace test_support {

inline std::vector<sim::Vec3<double>> geom_sample_points(const sim::Model& m, int g) {
  const sim::Vec3d& e = m.geom_size[g];
  std::vector<sim::Vec3<double>> pts;
  if (m.geom_type[g] == sim::GeomType::Box) {
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c) pts.push_back({a * e[0], b * e[1], c * e[2]});
  } else if (m.geom_type[g] == sim::GeomType::Cylinder) {
    for (int side = -1; side <= 1; side += 2) {
      pts.push_back({0.0, 0.0, side * e[1]});
      for (int i = 0; i < 16; ++i) pts.push_back({e[0] * std::cos(i * M_PI / 8), e[0] * std::sin(i * M_PI / 8), side * e[1]});
    }
  } else {
    for (int i = 0; i <= 6; ++i)
      for (int j = 0; j < 14; ++j) {
        const double th = M_PI * i / 6, ph = 2 * M_PI * j / 14;
        pts.push_back({e[0] * std::sin(th) * std::cos(ph), e[0] * std::sin(th) * std::sin(ph), e[0] * std::cos(th)});
      }
  }
  return pts;
}

}  // namespace test_support
