#include "sim/collision_fcl.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "terrain/generators.h"

namespace {

using sim::Contact;
using sim::Heightfield;
using sim::Mat3;
using sim::Pose;
using sim::Vec3;
using terrain::TerrainType;

constexpr int kBox = 0, kCyl = 1, kSphere = 2;
constexpr double kHx = 0.2, kHy = 0.1, kHz = 0.05;  // box half extents
constexpr double kCr = 0.05, kCh = 0.1;              // cylinder radius, half length
constexpr double kSr = 0.03;                         // sphere radius

// one body holding a box, a cylinder and a sphere
sim::Model shapes_model() {
  sim::Model m;
  m.name = "shapes";
  m.nbody = 1;
  m.nq = 7;
  m.nv = 6;
  m.ngeom = 3;
  m.body_name = {"body"};
  m.body_parent = {-1};
  m.body_pos = {sim::Vec3d{0, 0, 0}};
  const sim::Mat3d eye{1, 0, 0, 0, 1, 0, 0, 0, 1};
  m.body_rot = {eye};
  m.body_mass = {1.0};
  m.body_com = {sim::Vec3d{0, 0, 0}};
  m.body_inertia = {eye};
  m.geom_name = {"body/0", "body/1", "body/2"};
  m.geom_type = {sim::GeomType::Box, sim::GeomType::Cylinder, sim::GeomType::Sphere};
  m.geom_body = {0, 0, 0};
  m.geom_pos = {sim::Vec3d{0, 0, 0}, sim::Vec3d{0, 0, 0}, sim::Vec3d{0, 0, 0}};
  m.geom_rot = {eye, eye, eye};
  m.geom_size = {sim::Vec3d{kHx, kHy, kHz}, sim::Vec3d{kCr, kCh, 0}, sim::Vec3d{kSr, 0, 0}};
  return m;
}

Heightfield field(TerrainType t, int level) {
  terrain::GeneratorParams p;
  p.half_size = 5.0;
  std::mt19937_64 rng(3 + level);
  return terrain::generate(p, t, level, rng);
}

Mat3<double> rot_x(double a) {
  return {{1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}};
}
Mat3<double> rot_y(double a) {
  return {{std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)}};
}
double norm(const Vec3<double>& a) { return std::sqrt(sim::dot(a, a)); }

struct Fixture {
  sim::Model m = shapes_model();
  sim::ContactParams p;
  sim::FclWorkspace ws{m, p, 0.1};
  Contact<double> out[sim::kMaxGeomContacts];
  int run(int g, const Pose<double>& X, const Heightfield& hf, bool cull = true) {
    return sim::fcl_geom_contacts(m, p, ws, g, X, hf, cull, out, sim::kMaxGeomContacts);
  }
};

// every contact: the expected normal, depth at most the expected one, the deepest equal to it,
// the point on the surface
void expect_contacts(const Fixture& f, int n, const Heightfield& hf, double depth, const Vec3<double>& nrm,
                     const std::string& what) {
  ASSERT_GE(n, 1) << what;
  EXPECT_NEAR(f.out[0].depth, depth, 1e-6) << what;
  for (int i = 0; i < n; ++i) {
    EXPECT_LT(norm(f.out[i].n - nrm), 1e-6) << what << " contact " << i;
    EXPECT_LE(f.out[i].depth, depth + 1e-6) << what << " contact " << i;
    EXPECT_NEAR(f.out[i].p.z, hf.height(f.out[i].p.x, f.out[i].p.y), 1e-6) << what << " contact " << i;
    EXPECT_GE(f.out[i].geom, 0);
  }
  // the merge rule: kept contacts are apart (or face different ways)
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j)
      EXPECT_TRUE(norm(f.out[i].p - f.out[j].p) >= sim::kMergeDistance || sim::dot(f.out[i].n, f.out[j].n) <= sim::kMergeNormalDot)
          << what << " contacts " << i << ", " << j;
}

TEST(FclPath, BoxAndCylinderOnFlatGround) {
  Fixture f;
  const Heightfield hf = field(TerrainType::Flat, 0);
  const Vec3<double> up{0, 0, 1};
  // axis-aligned box 1 cm deep, then tilted 0.3 rad about x with its lowest edge 1 cm deep
  int n = f.run(kBox, {sim::identity3<double>(), {0.13, -0.07, kHz - 0.01}}, hf);
  expect_contacts(f, n, hf, 0.01, up, "box flat");
  EXPECT_GE(n, 2);
  const Mat3<double> R = rot_x(0.3);
  const double ez = sim::geom_aabb_half_extents(f.m, kBox, R).z;
  n = f.run(kBox, {R, {0.13, -0.07, ez - 0.01}}, hf);
  expect_contacts(f, n, hf, 0.01, up, "box tilted");
  // upright cylinder, then lying along y
  n = f.run(kCyl, {sim::identity3<double>(), {0.31, 0.02, kCh - 0.008}}, hf);
  expect_contacts(f, n, hf, 0.008, up, "cylinder upright");
  n = f.run(kCyl, {rot_x(-M_PI / 2), {0.31, 0.02, kCr - 0.008}}, hf);
  expect_contacts(f, n, hf, 0.008, up, "cylinder lying");
  // a gap within the margin: speculative contacts at the four bottom corners; beyond it nothing;
  // far above: culled
  n = f.run(kBox, {sim::identity3<double>(), {0.13, -0.07, kHz + 0.005}}, hf);
  ASSERT_EQ(n, 4);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(f.out[i].depth, -0.005, 1e-9);
    EXPECT_LT(norm(f.out[i].n - up), 1e-9);
    EXPECT_NEAR(f.out[i].p.z, 0.0, 1e-9);
  }
  EXPECT_LE(f.run(kBox, {sim::identity3<double>(), {0.13, -0.07, kHz + 0.02}}, hf), 0);
  EXPECT_EQ(f.run(kBox, {sim::identity3<double>(), {0.13, -0.07, kHz + 0.02}}, hf, false), 0);
  // a tilted box 4 mm above the ground: gap contacts at the two corners of its lowest edge
  n = f.run(kBox, {R, {0.13, -0.07, ez + 0.004}}, hf);
  ASSERT_EQ(n, 2);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(f.out[i].depth, -0.004, 1e-9);
    EXPECT_LT(norm(f.out[i].n - up), 1e-9);
    EXPECT_NEAR(f.out[i].p.z, 0.0, 1e-9);
  }
  EXPECT_EQ(f.run(kBox, {sim::identity3<double>(), {0.13, -0.07, 1.0}}, hf), -1);
  EXPECT_EQ(f.run(kBox, {sim::identity3<double>(), {0.13, -0.07, 1.0}}, hf, false), 0);
}

TEST(FclPath, BoxAndCylinderOnASlope) {
  Fixture f;
  // slope_up level 3: h = 0.4 (x - 1) on the face x > 1, |y| < x - 1
  const Heightfield hf = field(TerrainType::SlopeUp, 3);
  const double g = 0.4, s = std::sqrt(1 + g * g);
  const Vec3<double> nrm{-g / s, 0, 1 / s};
  // axis-aligned box: its up-slope bottom corners (x + hx) are the deepest, 1 cm along the normal
  const double xc = 2.0;
  const double zb = g * (xc + kHx - 1.0) - 0.01 * s;
  int n = f.run(kBox, {sim::identity3<double>(), {xc, 0.03, zb + kHz}}, hf);
  expect_contacts(f, n, hf, 0.01, nrm, "box on slope");
  // box aligned with the slope (rotated by -atan g about y), 6 mm deep
  const Mat3<double> R = rot_y(-std::atan(g));
  const Vec3<double> foot{xc, 0.03, g * (xc - 1.0)};
  n = f.run(kBox, {R, foot + (kHz - 0.006) * nrm}, hf);
  expect_contacts(f, n, hf, 0.006, nrm, "aligned box on slope");
  // cylinder lying along y (across the gradient), 7 mm deep
  n = f.run(kCyl, {rot_x(-M_PI / 2), foot + (kCr - 0.007) * nrm}, hf);
  expect_contacts(f, n, hf, 0.007, nrm, "cylinder on slope");
  // the sphere (the fast path's oracle): centre 4 mm inside and 4 mm below the plane
  for (double d : {0.004, kSr + 0.004}) {
    n = f.run(kSphere, {sim::identity3<double>(), foot + (kSr - d) * nrm}, hf);
    ASSERT_EQ(n, 1);
    // float heights: 1e-7
    EXPECT_NEAR(f.out[0].depth, d, 1e-7);
    EXPECT_LT(norm(f.out[0].n - nrm), 1e-7);
    EXPECT_LT(norm(f.out[0].p - foot), 1e-7);
  }
}

// a cylinder lying along a stair's top edge, 5 mm into the tread: moving up 5 mm frees it, so the
// deepest contact is 5 mm up and no contact (feature or EPA) is deeper
TEST(FclPath, CylinderOnAStairEdge) {
  Fixture f;
  const Heightfield hf = field(TerrainType::StairsUp, 3);
  // the first riser along +x at y = 0.05: the cell where the height jumps; its top edge
  double ridge = 0.0, top = 0.0;
  for (int i = 0; i + 1 < hf.nx(); ++i) {
    const double x = hf.origin_x() + i * hf.res();
    if (x > 0.0 && hf.height(x + hf.res(), 0.05) > hf.height(x, 0.05) + 0.1) {
      ridge = x + hf.res();
      top = hf.height(ridge, 0.05);
      break;
    }
  }
  ASSERT_GT(ridge, 1.0);
  int n = f.run(kCyl, {rot_x(-M_PI / 2), {ridge, 0.05, top + kCr - 0.005}}, hf);
  ASSERT_GE(n, 1);
  EXPECT_NEAR(f.out[0].depth, 0.005, 1e-6);
  EXPECT_NEAR(f.out[0].n.z, 1.0, 1e-9);
  for (int i = 0; i < n; ++i) {
    EXPECT_LE(f.out[i].depth, 0.005 + 1e-6) << i;
    EXPECT_GT(f.out[i].n.z, 0.0) << i;
  }
  // 1 cm in front of the edge and 4 mm above the tread: no feature lies over a triangle within
  // the margin, FCL's distance gives the gap to the edge line, |axis - edge| - r, along that line
  const Vec3<double> axis{ridge - 0.01, 0.05, top + kCr + 0.004};
  n = f.run(kCyl, {rot_x(-M_PI / 2), axis}, hf);
  const Vec3<double> to_axis = axis - Vec3<double>{ridge, 0.05, top};
  const double gap = norm({to_axis.x, 0.0, to_axis.z}) - kCr;
  ASSERT_GE(n, 1);
  EXPECT_NEAR(f.out[0].depth, -gap, 1e-6);
  // FCL's GJK distance (libccd): the gap to 1e-6, its witness points to ~1e-4 m
  EXPECT_LT(norm(f.out[0].n - (1.0 / norm(to_axis)) * Vec3<double>{to_axis.x, 0.0, to_axis.z}), 5e-3);
  EXPECT_NEAR(f.out[0].p.x, ridge, 1e-4);
  EXPECT_NEAR(f.out[0].p.z, top, 1e-4);
}

// random rotation from a uniform quaternion
Mat3<double> random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  sim::Quat<double> q{n(rng), n(rng), n(rng), n(rng)};
  return sim::quat_to_mat(sim::normalized(q));
}

// the cull is conservative: whenever it rejects a geom, FCL without the cull finds nothing
TEST(FclPath, CullNeverDropsAContact) {
  Fixture f;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0), lift(-0.05, 0.4);
  for (TerrainType type : {TerrainType::Rough, TerrainType::StairsUp, TerrainType::StairsDown, TerrainType::SlopeUp}) {
    const Heightfield hf = field(type, 3);
    int culled = 0, touching = 0;
    for (int i = 0; i < 3000; ++i) {
      const int g = i % 3;
      Pose<double> X{random_rotation(rng), {u(rng), u(rng), 0.0}};
      const Vec3<double> e = sim::geom_aabb_half_extents(f.m, g, X.R);
      X.p.z = hf.height(X.p.x, X.p.y) + e.z + lift(rng);
      const int with = f.run(g, X, hf, true);
      const int without = f.run(g, X, hf, false);
      if (with < 0) {
        ++culled;
        EXPECT_EQ(without, 0) << terrain::terrain_type_name(type) << " pose " << i << " geom " << g;
      } else {
        EXPECT_EQ(with, without);
      }
      touching += without > 0;
    }
    // both outcomes occur
    EXPECT_GT(culled, 300) << terrain::terrain_type_name(type);
    EXPECT_GT(touching, 300) << terrain::terrain_type_name(type);
  }
}

TEST(FclPath, SortDeepestIsStable) {
  Contact<double> c[5];
  const double d[5] = {0.1, 0.3, 0.1, 0.2, 0.3};
  for (int i = 0; i < 5; ++i) {
    c[i] = Contact<double>{};
    c[i].depth = d[i];
    c[i].geom = i;
  }
  sim::sort_deepest(c, 5);
  const int order[5] = {1, 4, 3, 0, 2};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c[i].geom, order[i]);
}

}  // namespace
