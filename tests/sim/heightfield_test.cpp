#include "sim/heightfield.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace {

// field with h = a + b x + c y at the vertices
sim::Heightfield plane(int nx, int ny, double res, double ox, double oy, double a, double b, double c) {
  std::vector<float> h(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) h[std::size_t(j) * nx + i] = float(a + b * (ox + i * res) + c * (oy + j * res));
  return sim::Heightfield(nx, ny, res, ox, oy, std::move(h));
}

sim::Heightfield random_field(int nx, int ny, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  std::vector<float> h(std::size_t(nx) * ny);
  for (auto& z : h) z = U(rng);
  return sim::Heightfield(nx, ny, 0.1, -2.0, 1.0, std::move(h));
}

}  // namespace

// malformed input is refused with a message naming the value
TEST(Heightfield, RejectsBadInput) {
  EXPECT_THROW(sim::Heightfield(1, 3, 0.1, 0, 0, std::vector<float>(3)), std::invalid_argument);
  EXPECT_THROW(sim::Heightfield(2, 2, 0.0, 0, 0, std::vector<float>(4)), std::invalid_argument);
  EXPECT_THROW(sim::Heightfield(2, 2, 0.1, 0, 0, std::vector<float>(5)), std::invalid_argument);
  try {
    sim::Heightfield(2, 2, 0.1, 0, 0, {0.0f, 0.0f, NAN, 0.0f});
    FAIL() << "NaN height accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertex (0, 1)"), std::string::npos) << e.what();
  }
}

// on a plane the triangulated surface is the plane itself: heights and normals are exact
TEST(Heightfield, PlaneHeightAndNormal) {
  const double a = 0.3, b = 0.2, c = -0.15;
  const auto f = plane(41, 31, 0.1, -1.0, 2.0, a, b, c);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> X(-1.0, 3.0), Y(2.0, 5.0);
  const double nn = std::sqrt(b * b + c * c + 1.0);
  for (int k = 0; k < 200; ++k) {
    const double x = X(rng), y = Y(rng);
    EXPECT_NEAR(f.height(x, y), a + b * x + c * y, 1e-6);
    EXPECT_NEAR(f.height(float(x), float(y)), float(a + b * x + c * y), 2e-5f);
    double n[3];
    f.normal(x, y, n);
    EXPECT_NEAR(n[0], -b / nn, 1e-5);
    EXPECT_NEAR(n[1], -c / nn, 1e-5);
    EXPECT_NEAR(n[2], 1.0 / nn, 1e-5);
  }
}

// the diagonal runs from vertex (i, j) to (i+1, j+1), as in MuJoCo
TEST(Heightfield, DiagonalConvention) {
  const sim::Heightfield a(2, 2, 1.0, 0.0, 0.0, {1.0f, 0.0f, 0.0f, 0.0f});  // h00 = 1
  EXPECT_DOUBLE_EQ(a.height(0.5, 0.5), 0.5);                                 // on the diagonal
  EXPECT_DOUBLE_EQ(a.height(0.75, 0.25), 0.25);                              // T0, planar
  const sim::Heightfield b(2, 2, 1.0, 0.0, 0.0, {0.0f, 1.0f, 0.0f, 0.0f});  // h10 = 1
  EXPECT_DOUBLE_EQ(b.height(0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(b.height(0.75, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(b.height(0.25, 0.75), 0.0);  // T1 does not touch vertex (1, 0)
}

// height() lies on the plane of the cell triangle that holds the point, and triangles face up
TEST(Heightfield, HeightAgreesWithCellTriangles) {
  const auto f = random_field(23, 17, 5);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const int i = int(U(rng) * 22), j = int(U(rng) * 16);
    const double u = U(rng), v = U(rng);
    const double x = f.origin_x() + (i + u) * f.res(), y = f.origin_y() + (j + v) * f.res();
    const auto tris = f.cell_triangles(i, j);
    const auto& t = tris[u >= v ? 0 : 1];
    // plane through the triangle: n . (p - t0) = 0
    const double e1[3] = {t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]};
    const double e2[3] = {t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    ASSERT_GT(n[2], 0.0);  // counter-clockwise seen from above
    const double z = t[0][2] - (n[0] * (x - t[0][0]) + n[1] * (y - t[0][1])) / n[2];
    EXPECT_NEAR(f.height(x, y), z, 1e-9);
    double nf[3];
    f.normal(x, y, nf);
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    EXPECT_NEAR(nf[0], n[0] / len, 1e-9);
    EXPECT_NEAR(nf[1], n[1] / len, 1e-9);
  }
  EXPECT_THROW(f.cell_triangles(22, 0), std::out_of_range);
}

// a 0.2 m step at x = 1.0: flat on both sides, one riser cell of gradient 2
TEST(Heightfield, StepQueries) {
  const int nx = 21, ny = 5;
  std::vector<float> h(nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) h[j * nx + i] = i >= 10 ? 0.2f : 0.0f;
  const sim::Heightfield f(nx, ny, 0.1, 0.0, 0.0, h);
  EXPECT_NEAR(f.height(0.5, 0.2), 0.0, 1e-7);
  EXPECT_NEAR(f.height(1.5, 0.2), 0.2, 1e-7);
  EXPECT_NEAR(f.height(0.95, 0.22), 0.1, 1e-6);
  double z, gx, gy;
  f.height_gradient(0.95, 0.22, z, gx, gy);
  EXPECT_NEAR(gx, 2.0, 1e-5);
  EXPECT_NEAR(gy, 0.0, 1e-6);
  double n[3];
  f.normal(1.5, 0.2, n);
  EXPECT_NEAR(n[2], 1.0, 1e-9);
}

// outside the grid the border continues, with no slope across the border
TEST(Heightfield, OutsideClampsToBorder) {
  const auto f = plane(11, 11, 0.1, 0.0, 0.0, 0.0, 0.5, 0.0);
  EXPECT_NEAR(f.height(-3.0, 0.5), 0.0, 1e-7);
  EXPECT_NEAR(f.height(5.0, 0.5), 0.5, 1e-6);
  double z, gx, gy;
  f.height_gradient(5.0, 0.5, z, gx, gy);
  EXPECT_EQ(gx, 0.0);
  f.height_gradient(0.5, 0.5, z, gx, gy);
  EXPECT_NEAR(gx, 0.5, 1e-5);
}

// the O(1) pyramid bound contains the true extremes over random boxes (brute force over the
// vertices of the cells the box touches, and dense samples of the surface) and is not loose by
// more than the blocks around the box
TEST(Heightfield, HeightRangeIsConservative) {
  for (auto [nx, ny] : {std::pair{97, 61}, std::pair{2, 2}, std::pair{130, 3}}) {
    const auto f = random_field(nx, ny, 100 + nx);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> X(f.origin_x() - 0.5, f.origin_x() + f.size_x() + 0.5);
    std::uniform_real_distribution<double> Y(f.origin_y() - 0.5, f.origin_y() + f.size_y() + 0.5);
    std::uniform_real_distribution<double> E(0.0, 1.0);
    for (int k = 0; k < 400; ++k) {
      const double x0 = X(rng), y0 = Y(rng);
      const double w = E(rng) * E(rng) * f.size_x(), hgt = E(rng) * E(rng) * f.size_y();
      const double x1 = x0 + w, y1 = y0 + hgt;
      const sim::HeightRange r = f.height_range(x0, y0, x1, y1);
      auto cell = [&](double x, double o, int n) {
        return std::clamp(int(std::floor((x - o) / f.res())), 0, n - 2);
      };
      const int i0 = cell(x0, f.origin_x(), nx), i1 = cell(x1, f.origin_x(), nx);
      const int j0 = cell(y0, f.origin_y(), ny), j1 = cell(y1, f.origin_y(), ny);
      float lo = 1e9f, hi = -1e9f;
      for (int j = j0; j <= j1 + 1; ++j)
        for (int i = i0; i <= i1 + 1; ++i) {
          lo = std::min(lo, f.at(i, j));
          hi = std::max(hi, f.at(i, j));
        }
      ASSERT_LE(r.lo, lo);
      ASSERT_GE(r.hi, hi);
      for (int s = 0; s < 20; ++s) {
        const double z = f.height(x0 + E(rng) * w, y0 + E(rng) * hgt);
        ASSERT_LE(r.lo, z + 1e-6);
        ASSERT_GE(r.hi, z - 1e-6);
      }
      // looseness: within the vertices of a window of 2 blocks of 2^k > span cells around the box
      const int span = std::max(i1 - i0, j1 - j0);
      const int pad = 2 * std::max(2, 2 * span) + 2;
      float wlo = 1e9f, whi = -1e9f;
      for (int j = std::max(0, j0 - pad); j <= std::min(ny - 1, j1 + pad); ++j)
        for (int i = std::max(0, i0 - pad); i <= std::min(nx - 1, i1 + pad); ++i) {
          wlo = std::min(wlo, f.at(i, j));
          whi = std::max(whi, f.at(i, j));
        }
      ASSERT_GE(r.lo, wlo);
      ASSERT_LE(r.hi, whi);
    }
  }
}

// may_be_within: a "no" is always right
TEST(Heightfield, MayBeWithinNeverMissesContact) {
  const auto f = random_field(64, 64, 11);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> X(-2.0, 4.3), Y(1.0, 7.3), Z(-1.5, 2.0), E(0.0, 0.4);
  int no = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x0 = X(rng), y0 = Y(rng), w = E(rng), d = E(rng) * 0.25, zl = Z(rng);
    if (f.may_be_within(x0, y0, x0 + w, y0 + w, zl, d)) continue;
    ++no;
    for (int s = 0; s < 50; ++s) {
      const double x = x0 - d + (w + 2 * d) * E(rng) / 0.4, y = y0 - d + (w + 2 * d) * E(rng) / 0.4;
      ASSERT_LT(f.height(x, y), zl - d);
    }
  }
  EXPECT_GT(no, 100);  // the cull does reject
}

// memory: heights plus a pyramid of about 2/3 their size
TEST(Heightfield, MemoryAndLevels) {
  const auto f = plane(1025, 1025, 0.1, 0, 0, 0, 0, 0);
  EXPECT_EQ(f.num_levels(), 10);  // 1024 cells -> blocks of 2 .. 1024
  const double base = 1025.0 * 1025.0 * 4;
  EXPECT_GT(f.memory_bytes(), base * 1.6);
  EXPECT_LT(f.memory_bytes(), base * 1.7);
}

// the cells of a box: every surface point in the box lies on a triangle of those cells
TEST(Heightfield, CellsInBox) {
  const auto f = random_field(40, 30, 21);  // x in [-2, 1.9], y in [1, 3.9]
  const auto r = f.cells_in_box(-1.95, 1.31, -1.61, 1.29);  // y reversed: sorted
  EXPECT_EQ(r.i0, 0);
  EXPECT_EQ(r.i1, 3);
  EXPECT_EQ(r.j0, 2);
  EXPECT_EQ(r.j1, 3);
  const auto out = f.cells_in_box(-9.0, -9.0, 9.0, 9.0);  // clamped to the grid
  EXPECT_EQ(out.i0, 0);
  EXPECT_EQ(out.j0, 0);
  EXPECT_EQ(out.i1, 38);
  EXPECT_EQ(out.j1, 28);
}

// a NaN coordinate (a diverged env) is defined: NaN height, no slope along the NaN axis, no
// out-of-range read, cell 0 in the index queries, never "near the ground"; +-inf reads the border
TEST(Heightfield, NanCoordinatesAreDefined) {
  const auto f = random_field(40, 30, 5);
  const double nan = std::nan(""), inf = INFINITY;
  for (auto [x, y] : {std::pair{nan, 1.5}, std::pair{-1.5, nan}, std::pair{nan, nan}}) {
    EXPECT_TRUE(std::isnan(f.height(x, y)));
    EXPECT_TRUE(std::isnan(f.height(float(x), float(y))));
    double n[3];
    f.normal(x, y, n);
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12);
    double z, gx, gy;
    f.height_gradient(x, y, z, gx, gy);
    EXPECT_TRUE(std::isnan(z));
    if (std::isnan(x)) {
      EXPECT_EQ(gx, 0.0);
    }
    if (std::isnan(y)) {
      EXPECT_EQ(gy, 0.0);
    }
    // the cull: a NaN anywhere is never near the ground; the range query reads in-range blocks
    EXPECT_FALSE(f.may_be_within(x, y, x + 0.1, y + 0.1, -10.0, 0.01));
    EXPECT_FALSE(f.may_be_within(-1.5, 1.5, -1.4, 1.6, nan, 0.01));
    const sim::HeightRange r = f.height_range(x, y, 0.0, 2.0);
    EXPECT_GE(r.lo, f.min_height());
    EXPECT_LE(r.hi, f.max_height());
    const auto c = f.cells_in_box(x, y, x, y);
    EXPECT_EQ(c.i0, std::isnan(x) ? 0 : c.i0);
    EXPECT_EQ(c.j0, std::isnan(y) ? 0 : c.j0);
    EXPECT_GE(c.i0, 0);
    EXPECT_GE(c.j0, 0);
  }
  // infinities clamp to the border vertices
  EXPECT_EQ(f.height(-inf, 1.0), f.height(-2.0, 1.0));
  EXPECT_EQ(f.height(inf, 1.0), f.height(-2.0 + 3.9, 1.0));
  EXPECT_EQ(f.height(-1.0, inf), f.height(-1.0, 1.0 + 2.9));
  const auto c = f.cells_in_box(-inf, -inf, inf, inf);
  EXPECT_EQ(c.i0, 0);
  EXPECT_EQ(c.j0, 0);
  EXPECT_EQ(c.i1, 38);
  EXPECT_EQ(c.j1, 28);
}
