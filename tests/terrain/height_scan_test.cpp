#include "terrain/height_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

// h = a + b x + c y on [-10, 10]^2
sim::Heightfield plane(double a, double b, double c) {
  const int n = 201;
  std::vector<float> h(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) h[j * n + i] = float(a + b * (-10 + 0.1 * i) + c * (-10 + 0.1 * j));
  return sim::Heightfield(n, n, 0.1, -10.0, -10.0, std::move(h));
}

}  // namespace

// 25 x 11 points, x fastest, from (-1.2, -0.5) to (1.2, 0.5) (IsaacLab GridPatternCfg "xy")
TEST(HeightScan, PatternAndOrder) {
  const terrain::HeightScan scan;
  ASSERT_EQ(scan.nx(), 25);
  ASSERT_EQ(scan.ny(), 11);
  ASSERT_EQ(scan.num_points(), 275);
  EXPECT_NEAR(scan.point_x(0), -1.2, 1e-12);
  EXPECT_NEAR(scan.point_y(0), -0.5, 1e-12);
  EXPECT_NEAR(scan.point_x(1), -1.1, 1e-12);
  EXPECT_NEAR(scan.point_y(1), -0.5, 1e-12);
  EXPECT_NEAR(scan.point_x(24), 1.2, 1e-12);
  EXPECT_NEAR(scan.point_x(25), -1.2, 1e-12);
  EXPECT_NEAR(scan.point_y(25), -0.4, 1e-12);
  EXPECT_NEAR(scan.point_x(274), 1.2, 1e-12);
  EXPECT_NEAR(scan.point_y(274), 0.5, 1e-12);
  EXPECT_NEAR(scan.point_x(137), 0.0, 1e-12);  // the centre point
  EXPECT_NEAR(scan.point_y(137), 0.0, 1e-12);
  terrain::HeightScanParams bad;
  bad.resolution = 0.0;
  EXPECT_THROW(terrain::HeightScan{bad}, std::invalid_argument);
}

// flat ground: base at 0.6 m -> 0.6 - 0 - 0.5 = 0.1 everywhere; clipped at +-1
TEST(HeightScan, FlatGroundAndClip) {
  const auto f = plane(0.0, 0.0, 0.0);
  const terrain::HeightScan scan;
  std::vector<double> out(275);
  scan.scan(f, 1.0, -2.0, 0.6, 0.7, out.data());
  for (double v : out) EXPECT_NEAR(v, 0.1, 1e-12);
  scan.scan(f, 1.0, -2.0, 3.0, 0.0, out.data());
  for (double v : out) EXPECT_EQ(v, 1.0);
  scan.scan(f, 1.0, -2.0, -2.0, 0.0, out.data());
  for (double v : out) EXPECT_EQ(v, -1.0);
}

// a slope h = 0.2 x - 0.1 y: known values, with the pattern turned by the yaw
TEST(HeightScan, SlopeWithYaw) {
  const auto f = plane(0.05, 0.2, -0.1);
  const terrain::HeightScan scan;
  const double bx = 2.0, by = 1.0, bz = 1.0;
  std::vector<double> out(275);
  for (double yaw : {0.0, std::numbers::pi / 2, -2.3}) {
    scan.scan(f, bx, by, bz, yaw, out.data());
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (int p = 0; p < 275; ++p) {
      const double px = scan.point_x(p), py = scan.point_y(p);
      const double x = bx + c * px - s * py, y = by + s * px + c * py;
      EXPECT_NEAR(out[p], bz - (0.05 + 0.2 * x - 0.1 * y) - 0.5, 1e-6);
    }
  }
  // yaw 90 deg: the scan's +x row looks along world +y, where the ground falls
  scan.scan(f, bx, by, bz, std::numbers::pi / 2, out.data());
  const int front = 5 * 25 + 24, back = 5 * 25 + 0;  // y = 0 row, x = +1.2 and -1.2
  EXPECT_NEAR(out[front] - out[back], 0.1 * 2.4, 1e-6);
}

// float scalar gives the double answer to float precision
TEST(HeightScan, FloatMatchesDouble) {
  const auto f = plane(0.0, 0.13, 0.07);
  const terrain::HeightScan scan;
  std::vector<double> d(275);
  std::vector<float> s(275);
  scan.scan(f, 0.3, -0.4, 0.9, 0.4, d.data());
  scan.scan(f, 0.3f, -0.4f, 0.9f, 0.4f, s.data());
  for (int p = 0; p < 275; ++p) EXPECT_NEAR(s[p], d[p], 1e-5);
}

// a batch of two envs on different fields, rows in env order
TEST(HeightScan, Batch) {
  const auto f0 = plane(0.0, 0.0, 0.0), f1 = plane(0.3, 0.0, 0.0);
  const sim::Heightfield* fields[2] = {&f0, &f1};
  const double pos[6] = {0.0, 0.0, 0.6, 5.0, 5.0, 0.6};
  const double yaw[2] = {0.0, 1.0};
  const terrain::HeightScan scan;
  std::vector<float> out(2 * 275);
  scan.scan_batch(fields, pos, yaw, 2, out.data());
  for (int p = 0; p < 275; ++p) {
    EXPECT_NEAR(out[p], 0.1f, 1e-6f);
    EXPECT_NEAR(out[275 + p], -0.2f, 1e-6f);
  }
}

TEST(HeightScan, YawOfQuaternion) {
  for (double yaw : {0.0, 0.5, -2.0, 3.0}) {
    // pure yaw, then a yaw combined with a small roll: the yaw is kept
    EXPECT_NEAR(terrain::yaw_of_quat(std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)), yaw, 1e-12);
    const double r = 0.1;  // q = qz(yaw) * qx(r)
    const double w = std::cos(yaw / 2) * std::cos(r / 2), x = std::cos(yaw / 2) * std::sin(r / 2);
    const double y = std::sin(yaw / 2) * std::sin(r / 2), z = std::sin(yaw / 2) * std::cos(r / 2);
    EXPECT_NEAR(terrain::yaw_of_quat(w, x, y, z), yaw, 1e-12);
  }
}
