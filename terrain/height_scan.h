// The height-scan observation (SPEC 3, paper appendix): a yaw-aligned grid around the base.
//
// Convention, following IsaacLab's RayCaster + mdp.height_scan (rough velocity task):
// - pattern (GridPatternCfg, ordering "xy"): x_k = -size_x/2 + k res (k = 0..nx-1, here 25
//   points from -1.2 to 1.2 m), y_l = -size_y/2 + l res (l = 0..ny-1, 11 points from -0.5 to
//   0.5 m); point index p = l nx + k (x fastest), as torch.meshgrid(x, y, indexing="xy")
//   flattened.
// - alignment "yaw" (attach_yaw_only): the pattern is rotated by the base yaw only (roll and pitch
//   ignored) and translated to the base position; rays point straight down, so a point's hit is
//   the surface height at its x-y.
// - value = base_z - hit_z - offset (offset 0.5), clipped to [-clip, clip] (clip 1.0). IsaacLab's
//   ray-caster offset (0, 0, 20) moves the ray starts only, not the sensor position (pos_w is
//   the base's).
#pragma once
#include <cstddef>
#include <vector>

#include "sim/heightfield.h"

namespace terrain {

struct HeightScanParams {
  double size_x = 2.4;      // m, along the base's heading
  double size_y = 1.0;      // m, to the base's left
  double resolution = 0.1;  // m
  double offset = 0.5;      // m subtracted from base_z - hit_z
  double clip = 1.0;        // values clipped to [-clip, clip]
};

class HeightScan {
 public:
  explicit HeightScan(const HeightScanParams& p = {});  // throws std::invalid_argument on bad sizes

  int nx() const { return nx_; }  // 25
  int ny() const { return ny_; }  // 11
  int num_points() const { return nx_ * ny_; }  // 275
  // pattern point p in the yaw frame of the base
  double point_x(int p) const { return px_[p]; }
  double point_y(int p) const { return py_[p]; }
  const HeightScanParams& params() const { return params_; }

  // one base: position (bx, by, bz) and yaw -> num_points() values in out (of type O)
  template <class S, class O = S>
  void scan(const sim::Heightfield& f, S bx, S by, S bz, S yaw, O* out) const;

  // a batch of n bases: fields[e] is env e's field, base_pos is n x 3 (x, y, z), yaw is n,
  // out is n x num_points() (row e = env e)
  void scan_batch(const sim::Heightfield* const* fields, const double* base_pos, const double* yaw,
                  std::size_t n, float* out) const;

 private:
  HeightScanParams params_;
  int nx_ = 0, ny_ = 0;
  std::vector<double> px_, py_;
};

// yaw of a quaternion (w, x, y, z), world <- base: atan2(2 (w z + x y), 1 - 2 (y^2 + z^2))
double yaw_of_quat(double w, double x, double y, double z);

template <class S, class O>
void HeightScan::scan(const sim::Heightfield& f, S bx, S by, S bz, S yaw, O* out) const {
  using sim::max;
  using sim::min;
  S s, c;
  sim::sin_cos(yaw, s, c);
  const S off = S(params_.offset), lim = S(params_.clip);
  for (int p = 0; p < num_points(); ++p) {
    // rotate the pattern point by the yaw, then translate to the base
    const S x = bx + c * S(px_[p]) - s * S(py_[p]);
    const S y = by + s * S(px_[p]) + c * S(py_[p]);
    out[p] = O(min(max(bz - f.height(x, y) - off, -lim), lim));
  }
}

}  // namespace terrain
