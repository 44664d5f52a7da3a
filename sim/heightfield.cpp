#include "sim/heightfield.h"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

namespace sim {

Heightfield::Heightfield(int nx, int ny, double res, double origin_x, double origin_y,
                         std::vector<float> heights)
    : nx_(nx), ny_(ny), res_(res), inv_res_(1.0 / res), ox_(origin_x), oy_(origin_y),
      h_(std::move(heights)) {
  if (nx < 2 || ny < 2)
    throw std::invalid_argument("heightfield: need at least 2 x 2 vertices, got nx = " +
                                std::to_string(nx) + ", ny = " + std::to_string(ny));
  if (!(res > 0.0) || !std::isfinite(res))
    throw std::invalid_argument("heightfield: resolution must be a positive number, got " +
                                std::to_string(res));
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y))
    throw std::invalid_argument("heightfield: origin must be finite, got (" +
                                std::to_string(origin_x) + ", " + std::to_string(origin_y) + ")");
  if (h_.size() != std::size_t(nx) * std::size_t(ny))
    throw std::invalid_argument("heightfield: " + std::to_string(h_.size()) + " heights for " +
                                std::to_string(nx) + " x " + std::to_string(ny) + " vertices");
  for (std::size_t k = 0; k < h_.size(); ++k)
    if (!std::isfinite(h_[k]))
      throw std::invalid_argument("heightfield: height " + std::to_string(h_[k]) + " at vertex (" +
                                  std::to_string(k % nx) + ", " + std::to_string(k / nx) +
                                  ") is not finite");
  auto [lo, hi] = std::minmax_element(h_.begin(), h_.end());
  zmin_ = *lo;
  zmax_ = *hi;
  build_pyramid();
}

std::size_t Heightfield::memory_bytes() const {
  std::size_t n = h_.size();
  for (std::size_t l = 0; l < lvl_min_.size(); ++l) n += lvl_min_[l].size() + lvl_max_[l].size();
  return n * sizeof(float);
}

std::array<Heightfield::Tri, 2> Heightfield::cell_triangles(int i, int j) const {
  if (i < 0 || j < 0 || i >= nx_ - 1 || j >= ny_ - 1)
    throw std::out_of_range("heightfield: cell (" + std::to_string(i) + ", " + std::to_string(j) +
                            ") outside " + std::to_string(nx_ - 1) + " x " +
                            std::to_string(ny_ - 1) + " cells");
  auto vert = [&](int a, int b) {
    return std::array<double, 3>{ox_ + a * res_, oy_ + b * res_, double(at(a, b))};
  };
  const auto p00 = vert(i, j), p10 = vert(i + 1, j), p01 = vert(i, j + 1), p11 = vert(i + 1, j + 1);
  return {Tri{p00, p10, p11}, Tri{p00, p11, p01}};
}

// level 1 (index 0): block (bi, bj) covers cells [2 bi, 2 bi + 1] x [2 bj, 2 bj + 1], that is
// vertices [2 bi, 2 bi + 2] x [2 bj, 2 bj + 2]; level l + 1 takes the extremes of 2 x 2 blocks of
// level l, so a level-k block bounds every triangle of its 2^k x 2^k cells
void Heightfield::build_pyramid() {
  const int ncx = nx_ - 1, ncy = ny_ - 1;
  int bx = (ncx + 1) / 2, by = (ncy + 1) / 2;
  lvl_nx_.push_back(bx);
  lvl_ny_.push_back(by);
  lvl_min_.emplace_back(std::size_t(bx) * by);
  lvl_max_.emplace_back(std::size_t(bx) * by);
  for (int bj = 0; bj < by; ++bj)
    for (int bi = 0; bi < bx; ++bi) {
      float lo = at(2 * bi, 2 * bj), hi = lo;
      for (int j = 2 * bj; j <= std::min(2 * bj + 2, ny_ - 1); ++j)
        for (int i = 2 * bi; i <= std::min(2 * bi + 2, nx_ - 1); ++i) {
          lo = std::min(lo, at(i, j));
          hi = std::max(hi, at(i, j));
        }
      lvl_min_[0][std::size_t(bj) * bx + bi] = lo;
      lvl_max_[0][std::size_t(bj) * bx + bi] = hi;
    }
  while (bx > 1 || by > 1) {
    const int px = bx, py = by;
    bx = (px + 1) / 2;
    by = (py + 1) / 2;
    const auto& pmin = lvl_min_.back();
    const auto& pmax = lvl_max_.back();
    std::vector<float> cmin(std::size_t(bx) * by), cmax(std::size_t(bx) * by);
    for (int bj = 0; bj < by; ++bj)
      for (int bi = 0; bi < bx; ++bi) {
        float lo = pmin[std::size_t(2 * bj) * px + 2 * bi], hi = pmax[std::size_t(2 * bj) * px + 2 * bi];
        for (int j = 2 * bj; j <= std::min(2 * bj + 1, py - 1); ++j)
          for (int i = 2 * bi; i <= std::min(2 * bi + 1, px - 1); ++i) {
            lo = std::min(lo, pmin[std::size_t(j) * px + i]);
            hi = std::max(hi, pmax[std::size_t(j) * px + i]);
          }
        cmin[std::size_t(bj) * bx + bi] = lo;
        cmax[std::size_t(bj) * bx + bi] = hi;
      }
    lvl_nx_.push_back(bx);
    lvl_ny_.push_back(by);
    lvl_min_.push_back(std::move(cmin));
    lvl_max_.push_back(std::move(cmax));
  }
}

// NaN goes to cell 0 (hf_detail::clamp_index), +-inf to the border cells
int Heightfield::cell_x(double x) const {
  return int(hf_detail::clamp_index(std::floor((x - ox_) * inv_res_), 0.0, double(nx_ - 2)));
}

int Heightfield::cell_y(double y) const {
  return int(hf_detail::clamp_index(std::floor((y - oy_) * inv_res_), 0.0, double(ny_ - 2)));
}

Heightfield::CellRange Heightfield::cells_in_box(double x0, double y0, double x1, double y1) const {
  const int ia = cell_x(x0), ib = cell_x(x1), ja = cell_y(y0), jb = cell_y(y1);
  return {std::min(ia, ib), std::min(ja, jb), std::max(ia, ib), std::max(ja, jb)};
}

// the cell span s fits in blocks of 2^k > s cells, so the box meets at most 2 x 2 blocks
HeightRange Heightfield::height_range(double x0, double y0, double x1, double y1) const {
  const auto [i0, j0, i1, j1] = cells_in_box(x0, y0, x1, y1);
  const unsigned span = unsigned(std::max(i1 - i0, j1 - j0));
  const int k = std::clamp(int(std::bit_width(span)), 1, num_levels());
  const int l = k - 1, bx = lvl_nx_[l];
  const int bi0 = i0 >> k, bi1 = i1 >> k, bj0 = j0 >> k, bj1 = j1 >> k;
  const auto& mn = lvl_min_[l];
  const auto& mx = lvl_max_[l];
  const std::size_t a = std::size_t(bj0) * bx, b = std::size_t(bj1) * bx;
  const float lo = std::min(std::min(mn[a + bi0], mn[a + bi1]), std::min(mn[b + bi0], mn[b + bi1]));
  const float hi = std::max(std::max(mx[a + bi0], mx[a + bi1]), std::max(mx[b + bi0], mx[b + bi1]));
  return {lo, hi};
}

}  // namespace sim
