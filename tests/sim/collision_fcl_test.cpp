#include "sim/collision_fcl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/kinematics.h"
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

// the separation tests before FCL change no contact: ANYmal D's body geoms at random near-ground
// poses (base height, attitude and joints perturbed around the stand) on every terrain type give
// the same merged contacts with and without the prefilter, and the prefilter skips FCL calls
TEST(FclPath, PrefilterKeepsEveryContact) {
  const sim::Model m = robot::load_anymal_d();
  const sim::ContactParams p;
  const sim::ContactLayout layout(m, p);
  std::vector<double> q0(m.nq, 0.0);
  q0[3] = 1.0;
  const std::vector<double> j0 = robot::anymal_d_default_joint_angles(m);
  for (int i = 0; i < m.njnt; ++i) q0[7 + i] = j0[i];
  sim::Kinematics<double> k(m);
  sim::forward_kinematics(m, k, q0.data());
  double lo = 1e9;
  for (int g : layout.sphere_geoms) lo = std::min(lo, sim::geom_pose(m, k, g).p.z);
  const double stand = robot::anymal_d_foot_radius - lo;
  struct Case {
    TerrainType type;
    int level;
  };
  const Case cases[] = {{TerrainType::Flat, 0},      {TerrainType::StairsUp, 2},  {TerrainType::StairsUp, 3},
                        {TerrainType::StairsDown, 2}, {TerrainType::StairsDown, 3}, {TerrainType::SlopeUp, 3},
                        {TerrainType::SlopeDown, 3},  {TerrainType::Rough, 3}};
  constexpr int kPosesPerCase = 400;
  long total_contacts = 0, total_with = 0, total_without = 0;
  for (const Case& cs : cases) {
    terrain::GeneratorParams gp;
    gp.half_size = 5.0;
    std::mt19937_64 trng(5 + cs.level);
    const Heightfield hf = terrain::generate(gp, cs.type, cs.level, trng);
    const sim::CollisionWorkspace cw(m, layout, p, hf.res());
    sim::FclWorkspace with(m, p, hf.res()), without(m, p, hf.res());
    without.prefilter = false;
    std::mt19937_64 rng(17 + int(cs.type) * 4 + cs.level);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const std::string what = std::string(terrain::terrain_type_name(cs.type)) + " level " + std::to_string(cs.level);
    long contacts = 0;
    for (int n = 0; n < kPosesPerCase; ++n) {
      std::vector<double> q = q0;
      q[0] = 3.5 * u(rng);
      q[1] = 3.5 * u(rng);
      q[2] = stand + double(hf.height(q[0], q[1])) + 0.06 * u(rng) - 0.02;
      const double yaw = M_PI * u(rng), roll = 0.3 * u(rng), pitch = 0.3 * u(rng);
      const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cr = std::cos(roll / 2), sr = std::sin(roll / 2);
      const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
      q[3] = cr * cp * cy + sr * sp * sy;
      q[4] = sr * cp * cy - cr * sp * sy;
      q[5] = cr * sp * cy + sr * cp * sy;
      q[6] = cr * cp * sy - sr * sp * cy;
      for (int i = 0; i < m.njnt; ++i) q[7 + i] += 0.6 * u(rng);
      sim::forward_kinematics(m, k, q.data());
      for (int g : cw.body_geoms) {
        const Pose<double> X = sim::geom_pose(m, k, g);
        Contact<double> a[sim::kMaxGeomContacts], b[sim::kMaxGeomContacts];
        const int na = sim::fcl_geom_contacts(m, p, with, g, X, hf, true, a, sim::kMaxGeomContacts);
        const int nb = sim::fcl_geom_contacts(m, p, without, g, X, hf, true, b, sim::kMaxGeomContacts);
        ASSERT_EQ(na, nb) << what << " pose " << n << " geom " << m.geom_name[g];
        for (int i = 0; i < na; ++i) {
          const std::string at = what + " pose " + std::to_string(n) + " geom " + m.geom_name[g] + " contact " +
                                 std::to_string(i);
          EXPECT_LE(norm(a[i].p - b[i].p), 1e-12) << at;
          EXPECT_LE(norm(a[i].n - b[i].n), 1e-12) << at;
          EXPECT_NEAR(a[i].depth, b[i].depth, 1e-12) << at;
          EXPECT_EQ(a[i].body, b[i].body) << at;
          EXPECT_EQ(a[i].geom, b[i].geom) << at;
        }
        contacts += std::max(na, 0);
      }
    }
    std::printf("%-22s contacts %6ld  FCL calls with the prefilter %6ld, without %6ld\n", what.c_str(), contacts,
                with.narrow_calls, without.narrow_calls);
    EXPECT_LE(with.narrow_calls, without.narrow_calls) << what;
    total_contacts += contacts, total_with += with.narrow_calls, total_without += without.narrow_calls;
  }
  // the poses reach the ground, FCL is called, and the prefilter saves calls
  EXPECT_GT(total_contacts, 1000);
  EXPECT_GT(total_without, 1000);
  EXPECT_LT(total_with, total_without);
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
