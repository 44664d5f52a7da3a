#include "terrain/height_scan.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace terrain {

HeightScan::HeightScan(const HeightScanParams& p) : params_(p) {
  auto check = [](const char* what, double v) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("height scan: ") + what + " must be positive, got " +
                                  std::to_string(v));
  };
  check("resolution", p.resolution);
  check("size_x", p.size_x);
  check("size_y", p.size_y);
  check("clip", p.clip);
  if (!std::isfinite(p.offset))
    throw std::invalid_argument("height scan: offset must be finite, got " + std::to_string(p.offset));
  // IsaacLab: arange(-size/2, size/2 + 1e-9, res) -> floor(size / res) + 1 points
  nx_ = int(std::floor(p.size_x / p.resolution + 1e-9)) + 1;
  ny_ = int(std::floor(p.size_y / p.resolution + 1e-9)) + 1;
  for (int l = 0; l < ny_; ++l)
    for (int k = 0; k < nx_; ++k) {
      px_.push_back(-p.size_x / 2 + k * p.resolution);
      py_.push_back(-p.size_y / 2 + l * p.resolution);
    }
}

void HeightScan::scan_batch(const sim::Heightfield* const* fields, const double* base_pos,
                            const double* yaw, std::size_t n, float* out) const {
  for (std::size_t e = 0; e < n; ++e) {
    const double* b = base_pos + 3 * e;
    scan<double, float>(*fields[e], b[0], b[1], b[2], yaw[e], out + e * num_points());
  }
}

double yaw_of_quat(double w, double x, double y, double z) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace terrain
