// A terrain heightfield: a regular grid of float heights whose surface is the triangulated grid.
//
// Surface definition (the one and only, used by height(), normal(), cell_triangles() and the
// contact code): vertex (i, j) sits at (origin_x + i res, origin_y + j res, h[j nx + i]); each
// cell (i, j) = [x_i, x_i+1] x [y_j, y_j+1] is split by the diagonal from vertex (i, j) to vertex
// (i+1, j+1) into two planar triangles:
//   T0 (u >= v): (i, j), (i+1, j), (i+1, j+1)    h = h00 + (h10 - h00) u + (h11 - h10) v
//   T1 (u <  v): (i, j), (i+1, j+1), (i, j+1)    h = h00 + (h11 - h01) u + (h01 - h00) v
// with u = (x - x_i) / res, v = (y - y_j) / res in [0, 1]. This is MuJoCo's hfield
// triangulation (engine_collision_convex.c builds its prisms along the same diagonal, and
// mj_ray on an hfield agrees; see tests/terrain/mjcf_hfield_test.cpp), so a field exported
// with terrain/mjcf_hfield.h is the same surface in MuJoCo. Bilinear interpolation is NOT used.
// Outside the grid the surface continues as its border values (coordinates are clamped).
// A NaN coordinate (a diverged env) is defined too: it reads cell 0 along that axis (never out of
// range), height() is NaN, the gradient along a NaN axis is 0 (as outside the grid), so normal()
// stays a finite unit vector; height_range() and
// cells_in_box() treat it as cell 0, and may_be_within() with a NaN argument is false.
//
// Layout: row-major, x fastest (row j = one y), as MuJoCo's hfield_data (row = y, column = x).
// Heights are float (SPEC 3: 0.005 m vertical resolution or float).
//
// The queries are templates over the scalar S (double, float) written with selects instead of
// branches on values (sim/scalar.h's select/min/max/sqrt, plus hf_detail::floor), so a SIMD lane
// type can reuse them once it adds those overloads and a gather of the four corner heights (the
// one lane-specific step: the cell indices i, j and corners()).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/scalar.h"

namespace sim {

namespace hf_detail {
// floor is not (yet) among sim/scalar.h's helpers; a lane type overloads it here
inline double floor(double x) { return std::floor(x); }
inline float floor(float x) { return std::floor(x); }
// clamp via std::min/max (one minsd/maxsd each: sim::min's fmin keeps NaN rules and is slower
// here); a lane type's min/max are found by argument-dependent lookup
inline double min(double a, double b) { return std::min(a, b); }
inline float min(float a, float b) { return std::min(a, b); }
inline double max(double a, double b) { return std::max(a, b); }
inline float max(float a, float b) { return std::max(a, b); }
template <class S> S clamp(S x, S lo, S hi) { return min(max(x, lo), hi); }
// clamp that sends NaN to lo (std::max(lo, NaN) is lo): cell indices are always in range
template <class S> S clamp_index(S x, S lo, S hi) { return max(lo, min(x, hi)); }
}  // namespace hf_detail

// conservative height interval of the surface over an x-y box
struct HeightRange {
  float lo;  // <= every surface height in the box
  float hi;  // >= every surface height in the box
};

class Heightfield {
 public:
  Heightfield() = default;
  // nx, ny >= 2 vertices; res > 0 (m); heights row-major (ny x nx), all finite.
  // Throws std::invalid_argument naming the bad value.
  Heightfield(int nx, int ny, double res, double origin_x, double origin_y, std::vector<float> heights);

  int nx() const { return nx_; }            // vertices along x
  int ny() const { return ny_; }            // vertices along y
  double res() const { return res_; }       // horizontal resolution, m
  double origin_x() const { return ox_; }   // world x of vertex (0, 0)
  double origin_y() const { return oy_; }   // world y of vertex (0, 0)
  double size_x() const { return (nx_ - 1) * res_; }  // extent, m
  double size_y() const { return (ny_ - 1) * res_; }
  const std::vector<float>& heights() const { return h_; }      // (ny x nx), row-major
  float at(int i, int j) const { return h_[std::size_t(j) * nx_ + i]; }  // vertex height
  float min_height() const { return zmin_; }
  float max_height() const { return zmax_; }
  // bytes held by the heights and the min/max pyramid
  std::size_t memory_bytes() const;

  // surface height at (x, y) (see the surface definition above)
  template <class S> S height(S x, S y) const;
  // height and its gradient dh/dx, dh/dy (the gradient of the triangle that holds (x, y);
  // zero along an axis outside the grid)
  template <class S> void height_gradient(S x, S y, S& h, S& dhdx, S& dhdy) const;
  // upward unit surface normal (-dh/dx, -dh/dy, 1) / |.|
  template <class S> void normal(S x, S y, S n[3]) const;

  // the two triangles of cell (i, j), 0 <= i < nx-1, 0 <= j < ny-1, counter-clockwise seen from
  // above (normals up): [0] = T0, [1] = T1; vertices are world points {x, y, z}
  using Tri = std::array<std::array<double, 3>, 3>;
  std::array<Tri, 2> cell_triangles(int i, int j) const;

  // the cells whose triangles can meet the box [x0, x1] x [y0, y1] (clamped to the grid):
  // cells i0..i1 x j0..j1 inclusive; the FCL patch of a shape is the triangles of these cells
  struct CellRange {
    int i0, j0, i1, j1;
  };
  CellRange cells_in_box(double x0, double y0, double x1, double y1) const;

  // conservative height interval over the box [x0, x1] x [y0, y1] in O(1): four lookups in the
  // min/max pyramid (blocks of 2^k x 2^k cells, k >= 1); lo/hi may be looser than the truth by
  // at most the heights within one block around the box
  HeightRange height_range(double x0, double y0, double x1, double y1) const;
  // can a shape whose x-y footprint is [x0, x1] x [y0, y1] and whose lowest point is z_low come
  // within distance d of the ground? false is exact (no surface point within d); true is a maybe
  bool may_be_within(double x0, double y0, double x1, double y1, double z_low, double d) const {
    return z_low - d <= height_range(x0 - d, y0 - d, x1 + d, y1 + d).hi && x0 == x0 && y0 == y0 && x1 == x1 &&
           y1 == y1;
  }

  // pyramid levels (level 1 = blocks of 2x2 cells); for tests and tools
  int num_levels() const { return int(lvl_nx_.size()); }

 private:
  // cell holding (x, y) and the local coordinates u, v in [0, 1] (clamped outside the grid)
  template <class S> void locate(S x, S y, int& i, int& j, S& u, S& v, S& inside_x, S& inside_y) const;
  // gather of the four corner heights of cell (i, j): the lane-specific step
  template <class S> void corners(int i, int j, S& h00, S& h10, S& h01, S& h11) const;
  int cell_x(double x) const;  // clamped cell index of a coordinate
  int cell_y(double y) const;
  void build_pyramid();

  int nx_ = 0, ny_ = 0;
  double res_ = 0.1, inv_res_ = 10.0, ox_ = 0.0, oy_ = 0.0;
  std::vector<float> h_;
  float zmin_ = 0.0f, zmax_ = 0.0f;
  // pyramid level L (0-based here = block size 2^(L+1) cells): lvl_nx_ x lvl_ny_ blocks
  std::vector<int> lvl_nx_, lvl_ny_;
  std::vector<std::vector<float>> lvl_min_, lvl_max_;
};

template <class S>
void Heightfield::locate(S x, S y, int& i, int& j, S& u, S& v, S& inside_x, S& inside_y) const {
  using hf_detail::clamp;
  using hf_detail::floor;
  const S fx = (x - S(ox_)) * S(inv_res_);
  const S fy = (y - S(oy_)) * S(inv_res_);
  const S cx = hf_detail::clamp_index(floor(fx), S(0), S(nx_ - 2));
  const S cy = hf_detail::clamp_index(floor(fy), S(0), S(ny_ - 2));
  i = int(cx);
  j = int(cy);
  u = clamp(fx - cx, S(0), S(1));
  v = clamp(fy - cy, S(0), S(1));
  inside_x = select(fx >= S(0), S(1), S(0)) * select(fx <= S(nx_ - 1), S(1), S(0));
  inside_y = select(fy >= S(0), S(1), S(0)) * select(fy <= S(ny_ - 1), S(1), S(0));
}

template <class S> void Heightfield::corners(int i, int j, S& h00, S& h10, S& h01, S& h11) const {
  const float* p = h_.data() + std::size_t(j) * nx_ + i;
  h00 = S(p[0]);
  h10 = S(p[1]);
  h01 = S(p[nx_]);
  h11 = S(p[nx_ + 1]);
}

template <class S> void Heightfield::height_gradient(S x, S y, S& h, S& dhdx, S& dhdy) const {
  int i, j;
  S u, v, in_x, in_y, h00, h10, h01, h11;
  locate(x, y, i, j, u, v, in_x, in_y);
  corners(i, j, h00, h10, h01, h11);
  // T0 below the diagonal (u >= v), T1 above it
  const auto lower = u >= v;
  const S dzdu = select(lower, h10 - h00, h11 - h01);
  const S dzdv = select(lower, h11 - h10, h01 - h00);
  h = h00 + dzdu * u + dzdv * v;
  dhdx = dzdu * S(inv_res_) * in_x;
  dhdy = dzdv * S(inv_res_) * in_y;
}

template <class S> S Heightfield::height(S x, S y) const {
  S h, gx, gy;
  height_gradient(x, y, h, gx, gy);
  return h;
}

template <class S> void Heightfield::normal(S x, S y, S n[3]) const {
  S h, gx, gy;
  height_gradient(x, y, h, gx, gy);
  const S inv = S(1) / sqrt(gx * gx + gy * gy + S(1));
  n[0] = -gx * inv;
  n[1] = -gy * inv;
  n[2] = inv;
}

}  // namespace sim
