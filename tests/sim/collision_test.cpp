#include "sim/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "sim/collision_fcl.h"
#include "terrain/generators.h"

namespace {

using sim::Contact;
using sim::Heightfield;
using sim::Vec3;
using terrain::TerrainType;

constexpr double kR = robot::anymal_d_foot_radius;

Heightfield field(TerrainType t, int level, double half = 5.0) {
  terrain::GeneratorParams p;
  p.half_size = half;
  std::mt19937_64 rng(17 + 31 * level + int(t));
  return terrain::generate(p, t, level, rng);
}

// a one-sphere model: the FCL path's sphere (the oracle) and the fast path see the same geom
sim::Model sphere_model(double r) {
  sim::Model m;
  m.name = "sphere";
  m.nbody = 1;
  m.nq = 7;
  m.nv = 6;
  m.ngeom = 1;
  m.body_name = {"ball"};
  m.body_parent = {-1};
  m.body_pos = {sim::Vec3d{0, 0, 0}};
  m.body_rot = {sim::Mat3d{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  m.body_mass = {1.0};
  m.body_com = {sim::Vec3d{0, 0, 0}};
  m.body_inertia = {sim::Mat3d{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  m.geom_name = {"ball/0"};
  m.geom_type = {sim::GeomType::Sphere};
  m.geom_body = {0};
  m.geom_pos = {sim::Vec3d{0, 0, 0}};
  m.geom_rot = {sim::Mat3d{1, 0, 0, 0, 1, 0, 0, 0, 1}};
  m.geom_size = {sim::Vec3d{r, 0, 0}};
  return m;
}

double dist3(const Vec3<double>& a, const Vec3<double>& b) {
  const Vec3<double> d = a - b;
  return std::sqrt(sim::dot(d, d));
}

// sphere centres of the three kinds: anywhere, near grid vertices, on grid lines (stair edges and
// risers lie on grid lines); heights from 2 r below the surface to 1.5 margins above contact
Vec3<double> random_centre(const Heightfield& hf, std::mt19937_64& rng, int kind, double margin) {
  std::uniform_real_distribution<double> u(-4.0, 4.0), small(-0.03, 0.03), gap(-2.0 * kR, 1.5 * margin);
  double x = u(rng), y = u(rng);
  const double res = hf.res();
  if (kind == 1) {
    x = std::round(x / res) * res + small(rng);
    y = std::round(y / res) * res + small(rng);
  } else if (kind == 2) {
    x = std::round(x / res) * res + 1e-3 * small(rng);
  }
  return {x, y, double(hf.height(x, y)) + kR + gap(rng)};
}

struct Tally {
  int active = 0, below = 0;
};

// the fast path against the FCL path on n random poses of one field
Tally compare_with_fcl(const Heightfield& hf, int n, std::uint64_t seed, const std::string& what) {
  const sim::Model m = sphere_model(kR);
  sim::ContactParams p;
  sim::FclWorkspace fw(m, p, hf.res());
  const int cells = sim::sphere_block_cells(kR, p.max_margin, hf.res());
  std::mt19937_64 rng(seed);
  // the velocity-aware margin: every value from margin to max_margin
  std::uniform_real_distribution<double> um(p.margin, p.max_margin);
  Tally t;
  int failures = 0;
  for (int i = 0; i < n && failures < 5; ++i) {
    const double margin = i % 2 ? p.margin : um(rng);
    const Vec3<double> c = random_centre(hf, rng, i % 3, margin);
    Contact<double> fast;
    sim::sphere_heightfield_contact(hf, cells, c, kR, margin, fast);
    Contact<double> ref;
    sim::Pose<double> X{sim::identity3<double>(), c};
    const int got = sim::fcl_geom_contacts(m, p, fw, 0, X, hf, false, &ref, 1, margin);
    const bool ok_active = fast.active == (got == 1);
    bool ok = ok_active;
    if (ok && got == 1) {
      ok = dist3(fast.p, ref.p) < 1e-6 && dist3(fast.n, ref.n) < 1e-6 && std::fabs(fast.depth - ref.depth) < 1e-6;
      ++t.active;
      t.below += c.z < hf.height(c.x, c.y);
    }
    if (!ok) {
      ++failures;
      ADD_FAILURE() << what << " pose " << i << " c (" << c.x << ", " << c.y << ", " << c.z << "): fast active "
                    << fast.active << " depth " << fast.depth << " p (" << fast.p.x << ", " << fast.p.y << ", "
                    << fast.p.z << ") n (" << fast.n.x << ", " << fast.n.y << ", " << fast.n.z << "); fcl got " << got
                    << " depth " << ref.depth << " p (" << ref.p.x << ", " << ref.p.y << ", " << ref.p.z << ") n ("
                    << ref.n.x << ", " << ref.n.y << ", " << ref.n.z << ")";
    }
  }
  return t;
}

TEST(SphereFastPath, BlockCells) {
  EXPECT_EQ(sim::sphere_block_cells(kR, 0.01, 0.1), 2);
  EXPECT_EQ(sim::sphere_block_cells(kR, 0.01, 0.05), 3);
  EXPECT_EQ(sim::sphere_block_cells(0.05, 0.0, 0.1), 2);  // exactly one cell wide: still 2 blocks
  EXPECT_THROW(sim::sphere_block_cells(kR, 0.01, 0.005), std::invalid_argument);
  EXPECT_THROW(sim::sphere_block_cells(-1.0, 0.01, 0.1), std::invalid_argument);
}

// every terrain type at levels 1 and 3: 1e5 poses each (a third near vertices, a third on grid
// lines, where stair edges and risers are), centres below the surface included
TEST(SphereFastPath, MatchesFclOnEveryTerrain) {
  for (int level : {1, 3})
    for (TerrainType type : terrain::all_terrain_types()) {
      if (type == TerrainType::Flat && level == 1) continue;
      const Heightfield hf = field(type, level);
      const std::string what = std::string(terrain::terrain_type_name(type)) + " level " + std::to_string(level);
      const Tally t = compare_with_fcl(hf, 100000, 1000 + level * 10 + int(type), what);
      // the sampling reaches contacts and centres under the surface
      EXPECT_GT(t.active, 50000) << what;
      EXPECT_GT(t.below, 1000) << what;
    }
}

// a finer grid: the block grows from r / res at set-up (3 x 3 cells at 0.05 m)
TEST(SphereFastPath, MatchesFclOnFinerStairs) {
  terrain::GeneratorParams p;
  p.half_size = 5.0;
  p.resolution = 0.05;
  const Heightfield hf = terrain::pyramid_stairs_field(p, 0.2);
  compare_with_fcl(hf, 30000, 99, "stairs 0.05 m");
}

// flat ground and a slope: depth, normal and point by hand, centres above and below the surface
TEST(SphereFastPath, AnalyticFlatAndSlope) {
  const Heightfield flat = field(TerrainType::Flat, 0);
  const int cells = sim::sphere_block_cells(kR, 0.01, 0.1);
  for (double z : {0.04, kR, 0.01, 0.0, -0.01}) {
    Contact<double> c;
    sim::sphere_heightfield_contact(flat, cells, Vec3<double>{0.123, -0.456, z}, kR, 0.01, c);
    EXPECT_TRUE(c.active) << z;
    EXPECT_NEAR(c.depth, kR - z, 1e-12) << z;
    EXPECT_NEAR(c.n.z, 1.0, 1e-12) << z;
    EXPECT_NEAR(c.p.x, 0.123, 1e-12);
    EXPECT_NEAR(c.p.y, -0.456, 1e-12);
    EXPECT_NEAR(c.p.z, 0.0, 1e-12);
  }
  // slope_up level 3: gradient 0.4 on the face x > 1 (platform 2 m), |y| < x - 1
  const Heightfield slope = field(TerrainType::SlopeUp, 3);
  const double g = 0.4, s = std::sqrt(1 + g * g);
  for (double d : {0.02, 0.0, -0.015}) {  // signed distance of the centre to the plane
    const Vec3<double> foot{2.0, 0.05, 0.0};
    const Vec3<double> nrm{-g / s, 0.0, 1.0 / s};
    const Vec3<double> c = foot + Vec3<double>{0.0, 0.0, g * (foot.x - 1.0)} + d * nrm;
    Contact<double> ct;
    sim::sphere_heightfield_contact(slope, cells, c, kR, 0.01, ct);
    EXPECT_NEAR(ct.depth, kR - d, 1e-6) << d;
    EXPECT_LT(dist3(ct.n, nrm), 1e-6) << d;
    EXPECT_NEAR(ct.p.z, slope.height(ct.p.x, ct.p.y), 1e-6);
  }
}

TEST(SphereFastPath, FarAboveGivesNothing) {
  const sim::Model m = sphere_model(kR);
  sim::ContactParams p;
  sim::FclWorkspace fw(m, p, 0.1);
  for (TerrainType type : terrain::all_terrain_types()) {
    const Heightfield hf = field(type, 3);
    for (double lift : {0.0101, 0.05, 1.0}) {
      const Vec3<double> c{0.7, -1.9, double(hf.max_height()) + kR + lift};
      Contact<double> fast;
      sim::sphere_heightfield_contact(hf, 2, c, kR, p.margin, fast);
      EXPECT_FALSE(fast.active) << terrain::terrain_type_name(type) << " lift " << lift;
      Contact<double> ref;
      EXPECT_LE(sim::fcl_geom_contacts(m, p, fw, 0, {sim::identity3<double>(), c}, hf, lift > 0.5, &ref, 1), 0);
    }
  }
}

// ANYmal D standing: base height that puts the lowest foot centre at r above flat ground
struct Anymal {
  sim::Model m = robot::load_anymal_d();
  sim::ContactParams p;
  sim::ContactLayout layout{m, p};
  std::vector<double> q = std::vector<double>(m.nq, 0.0);
  Anymal() {
    q[3] = 1.0;
    const std::vector<double> j = robot::anymal_d_default_joint_angles(m);
    for (int i = 0; i < m.njnt; ++i) q[7 + i] = j[i];
  }
  // foot centre heights at the base height z
  double lowest_foot(double z) {
    q[2] = z;
    sim::Kinematics<double> k(m);
    sim::forward_kinematics(m, k, q.data());
    double lo = 1e9;
    for (int g : layout.sphere_geoms) lo = std::min(lo, sim::geom_pose(m, k, g).p.z);
    return lo;
  }
};

TEST(DetectContacts, AnymalStandsOnFourFeet) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Flat, 0);
  const double z = 1.0 - (a.lowest_foot(1.0) - kR);
  a.q[2] = z;
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, hf.res());
  sim::Kinematics<double> k(a.m);
  sim::forward_kinematics(a.m, k, a.q.data());
  std::vector<Contact<double>> slots(a.layout.nslot);
  sim::detect_contacts(a.m, a.layout, a.p, ws, k, hf, slots.data());
  ASSERT_EQ(a.layout.sphere_geoms.size(), 4u);
  ASSERT_EQ(a.layout.sphere_contacts, 4);
  for (int f = 0; f < 4; ++f) {
    const int s = a.layout.sphere_slot(f);
    EXPECT_TRUE(slots[s].active) << s;
    EXPECT_NEAR(slots[s].depth, 0.0, 2e-3) << s;
    EXPECT_NEAR(slots[s].n.z, 1.0, 1e-12);
    EXPECT_EQ(slots[s].geom, a.layout.sphere_geoms[f]);
    EXPECT_EQ(a.m.body_name[slots[s].body].substr(3), "SHANK");
    // flat ground has no further face
    for (int j = 1; j < a.layout.sphere_contacts; ++j) {
      EXPECT_FALSE(slots[s + j].active) << s + j;
      EXPECT_EQ(slots[s + j].geom, a.layout.sphere_geoms[f]);
    }
  }
  for (int s = a.layout.sphere_slots; s < a.layout.nslot; ++s) {
    EXPECT_FALSE(slots[s].active) << s;
    EXPECT_EQ(slots[s].body, -1);
  }
  // only the shanks' and thighs' lower geoms are near the ground at all: most are culled
  EXPECT_EQ(ws.body_found, 0);
  EXPECT_GT(ws.culled, 0);
  // the FCL-only path agrees
  std::vector<Contact<double>> ref(a.layout.nslot);
  sim::detect_contacts_fcl(a.m, a.layout, a.p, ws, k, hf, ref.data());
  for (int s = 0; s < a.layout.nslot; ++s) {
    EXPECT_EQ(ref[s].active, slots[s].active) << s;
    if (s < a.layout.sphere_slots && slots[s].active) {
      EXPECT_NEAR(ref[s].depth, slots[s].depth, 1e-9);
    }
  }
}

TEST(DetectContacts, AnymalOnItsBackTouchesWithTheBase) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Flat, 0);
  // upside down: rotation by pi about x; the lowest base point 5 mm under the ground
  a.q[3] = 0.0;
  a.q[4] = 1.0;
  a.q[2] = 1.0;
  sim::Kinematics<double> k(a.m);
  sim::forward_kinematics(a.m, k, a.q.data());
  double lo = 1e9;
  for (int g = 0; g < a.m.ngeom; ++g)
    if (a.m.geom_body[g] == 0) {
      const sim::Pose<double> X = sim::geom_pose(a.m, k, g);
      lo = std::min(lo, X.p.z - sim::geom_aabb_half_extents(a.m, g, X.R).z);
    }
  a.q[2] = 1.0 - lo - 0.005;
  sim::forward_kinematics(a.m, k, a.q.data());
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, hf.res());
  std::vector<Contact<double>> slots(a.layout.nslot);
  sim::detect_contacts(a.m, a.layout, a.p, ws, k, hf, slots.data());
  for (int s = 0; s < a.layout.sphere_slots; ++s) EXPECT_FALSE(slots[s].active) << "foot slot " << s;
  ASSERT_TRUE(slots[a.layout.sphere_slots].active);
  for (int s = a.layout.sphere_slots; s < a.layout.nslot; ++s) {
    if (!slots[s].active) continue;
    EXPECT_EQ(slots[s].body, 0) << "slot " << s << " geom " << a.m.geom_name[slots[s].geom];
    EXPECT_NEAR(slots[s].n.z, 1.0, 1e-6);
    EXPECT_LE(slots[s].depth, 0.005 + 1e-6);
  }
  EXPECT_NEAR(slots[a.layout.sphere_slots].depth, 0.005, 1e-6);
}

// ANYmal near rough ground (level 3) with noisy joint angles, 2000 poses: detection in double and in
// float on the same pose, fn(a, trial, double slots, float slots) per pose
template <class F>
void rough_poses_double_and_float(F&& fn) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Rough, 3);
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, hf.res());
  sim::Kinematics<double> kd(a.m);
  sim::Kinematics<float> kf(a.m);
  std::vector<Contact<double>> sd(a.layout.nslot);
  std::vector<Contact<float>> sf(a.layout.nslot);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double z0 = 1.0 - (a.lowest_foot(1.0) - kR);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> q = a.q;
    q[0] = 3.0 * u(rng);
    q[1] = 3.0 * u(rng);
    q[2] = z0 + double(hf.height(q[0], q[1])) + 0.03 * u(rng);
    for (int i = 0; i < a.m.njnt; ++i) q[7 + i] += 0.2 * u(rng);
    std::vector<float> qf(q.begin(), q.end());
    sim::forward_kinematics(a.m, kd, q.data());
    sim::forward_kinematics(a.m, kf, qf.data());
    sim::detect_contacts(a.m, a.layout, a.p, ws, kd, hf, sd.data());
    sim::detect_contacts(a.m, a.layout, a.p, ws, kf, hf, sf.data());
    fn(a, trial, sd, sf);
  }
}

// float runs the same stage to ~1e-5 of double: ANYmal near rough ground, noisy joint angles
TEST(DetectContacts, FloatAgreesWithDouble) {
  int compared = 0;
  rough_poses_double_and_float([&](const Anymal& a, int trial, const std::vector<Contact<double>>& sd,
                                   const std::vector<Contact<float>>& sf) {
    for (int f = 0; f < 4; ++f) {
      const int s = a.layout.sphere_slot(f);  // the first slots (the second: SecondSlotFloatAgreesWithDouble)
      // away from the activation threshold both must agree on activity
      if (std::fabs(sd[s].depth + a.p.margin) > 1e-4) {
        EXPECT_EQ(bool(sf[s].active), sd[s].active) << trial;
      }
      if (!(sd[s].active && sf[s].active)) continue;
      ++compared;
      EXPECT_NEAR(sf[s].depth, sd[s].depth, 2e-5) << trial << " slot " << s;
      EXPECT_LT(dist3({sf[s].p.x, sf[s].p.y, sf[s].p.z}, sd[s].p), 2e-5) << trial << " slot " << s;
      EXPECT_LT(dist3({sf[s].n.x, sf[s].n.y, sf[s].n.z}, sd[s].n), 1e-3) << trial << " slot " << s;
    }
  });
  EXPECT_GT(compared, 3000);
}

// the second slots in float and double on rough ground: where both are active they agree to
// ~1e-5; their activity may differ only where the acceptance rule's thresholds (5 degrees, 1 mm,
// 1e-5 m above the first face) or the first slot's choice between two equally close faces flip
// (a discontinuity of the rule, not an error of either path)
TEST(DetectContacts, SecondSlotFloatAgreesWithDouble) {
  int both = 0, differ = 0, active = 0;
  rough_poses_double_and_float([&](const Anymal& a, int trial, const std::vector<Contact<double>>& sd,
                                   const std::vector<Contact<float>>& sf) {
    for (int f = 0; f < 4; ++f) {
      const int s = a.layout.sphere_slot(f, 1);
      active += sd[s].active;
      // the same first contact (not a tie between two faces) and away from the activation threshold
      const int s0 = a.layout.sphere_slot(f);
      if (dist3({sf[s0].p.x, sf[s0].p.y, sf[s0].p.z}, sd[s0].p) > 1e-4 || std::fabs(sd[s].depth + a.p.margin) < 1e-4)
        continue;
      differ += bool(sf[s].active) != sd[s].active;
      if (!(sd[s].active && sf[s].active)) continue;
      ++both;
      EXPECT_NEAR(sf[s].depth, sd[s].depth, 2e-5) << trial << " slot " << s;
      EXPECT_LT(dist3({sf[s].p.x, sf[s].p.y, sf[s].p.z}, sd[s].p), 2e-5) << trial << " slot " << s;
      EXPECT_LT(dist3({sf[s].n.x, sf[s].n.y, sf[s].n.z}, sd[s].n), 1e-3) << trial << " slot " << s;
    }
  });
  // measured (17:20 UTC): 631 active, 620 compared, 10 differ in activity
  std::printf("second slots: %d active (double), %d compared, %d differ in activity\n", active, both, differ);
  EXPECT_GT(both, 500);
  EXPECT_LE(differ, both / 50);
}

TEST(DetectContacts, RejectsAWorkspaceOfAnotherResolution) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Flat, 0);
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, 0.05);
  sim::Kinematics<double> k(a.m);
  sim::forward_kinematics(a.m, k, a.q.data());
  std::vector<Contact<double>> slots(a.layout.nslot);
  EXPECT_THROW(sim::detect_contacts(a.m, a.layout, a.p, ws, k, hf, slots.data()), std::invalid_argument);
  EXPECT_THROW(sim::CollisionWorkspace(a.m, a.layout, a.p, 0.0), std::invalid_argument);
}


// the shared body slots' priority rule on made-up contacts: the base's (shallowest of all) is kept
// when deeper leg contacts fill the slots, then each body's deepest, then the deepest of the rest
TEST(KeepBodySlots, BaseFirstThenEachBody) {
  std::vector<Contact<double>> c;
  auto add = [&](int body, double depth) { c.push_back(Contact<double>{{0, 0, 0}, {0, 0, 1}, depth, body, 0, true}); };
  for (int i = 0; i < 10; ++i) add(3, 0.05 + 0.001 * i);  // one shank: 10 deep contacts
  add(2, 0.002);                                         // its thigh, shallow
  add(0, 0.001);                                         // the base, shallowest
  std::vector<char> flag(c.size());
  const int kept = sim::keep_body_slots(c.data(), int(c.size()), 8, flag.data());
  ASSERT_EQ(kept, 8);
  int base = 0, thigh = 0, shank = 0;
  for (int i = 0; i < kept; ++i) {
    base += c[i].body == 0;
    thigh += c[i].body == 2;
    shank += c[i].body == 3;
    if (i > 0) {
      EXPECT_GE(c[i - 1].depth, c[i].depth) << "kept slots are deepest first";
    }
  }
  EXPECT_EQ(base, 1);
  EXPECT_EQ(thigh, 1);
  EXPECT_EQ(shank, 6);
  EXPECT_NEAR(c[0].depth, 0.059, 1e-12);  // the deepest shank contacts are the ones kept
  EXPECT_EQ(c[7].body, 0);
  // fewer contacts than slots: all kept, deepest first
  std::vector<Contact<double>> few(c.end() - 3, c.end());
  EXPECT_EQ(sim::keep_body_slots(few.data(), 3, 8, flag.data()), 3);
}

// ANYmal D with its base 1 mm into flat ground and its legs (default pose) deep in it: the legs'
// contacts are far deeper and more than the 8 body slots, yet the base keeps a slot (the task's
// termination reads it), as does every touching leg body; the FCL-only path follows the same rule
TEST(DetectContacts, BaseKeepsASlotWhenLegsFillThem) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Flat, 0);
  a.q[2] = 1.0;
  sim::Kinematics<double> k(a.m);
  sim::forward_kinematics(a.m, k, a.q.data());
  double lo = 1e9;
  for (int g = 0; g < a.m.ngeom; ++g)
    if (a.m.geom_body[g] == 0) {
      const sim::Pose<double> X = sim::geom_pose(a.m, k, g);
      lo = std::min(lo, X.p.z - sim::geom_aabb_half_extents(a.m, g, X.R).z);
    }
  a.q[2] = 1.0 - lo - 0.001;
  sim::forward_kinematics(a.m, k, a.q.data());
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, hf.res());
  std::vector<Contact<double>> slots(a.layout.nslot), ref(a.layout.nslot);
  sim::detect_contacts(a.m, a.layout, a.p, ws, k, hf, slots.data());
  sim::detect_contacts_fcl(a.m, a.layout, a.p, ws, k, hf, ref.data());
  ASSERT_GT(ws.body_found, a.layout.body_slots) << "the legs must overfill the body slots";
  for (const auto* out : {&slots, &ref}) {
    int base = 0;
    std::vector<int> bodies;
    double shallowest_leg = 1e9;
    for (int s = a.layout.sphere_slots; s < a.layout.nslot; ++s) {
      const Contact<double>& c = (*out)[s];
      ASSERT_TRUE(c.active) << s;
      if (c.body == 0) {
        ++base;
        EXPECT_NEAR(c.depth, 0.001, 1e-6);
      } else {
        shallowest_leg = std::min(shallowest_leg, c.depth);
      }
      if (std::find(bodies.begin(), bodies.end(), c.body) == bodies.end()) bodies.push_back(c.body);
    }
    EXPECT_EQ(base, 1);
    EXPECT_GT(shallowest_leg, 0.01) << "without the rule the base's 1 mm would be cut";
    // the 8 leg bodies (thighs, shanks) all touch: base + 7 of them fill the 8 slots
    EXPECT_EQ(int(bodies.size()), a.layout.body_slots);
  }
}

// a diverged env (NaN pose) gets inactive slots, no crash, no FCL call on garbage
TEST(DetectContacts, NanPoseGivesNoContacts) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Rough, 3);
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, hf.res());
  std::vector<Contact<float>> slots(a.layout.nslot);
  sim::Kinematics<float> k(a.m);
  for (int which : {0, 1, 2, 3, 7}) {
    std::vector<float> q(a.q.begin(), a.q.end());
    q[2] = 0.5f;
    q[which] = std::nanf("");
    std::vector<float> v(a.m.nv, 0.0f);
    sim::forward_kinematics(a.m, k, q.data(), v.data());
    sim::detect_contacts(a.m, a.layout, a.p, ws, k, hf, slots.data());
    // a NaN base pose: nothing touches; a NaN joint (LF_HAA): the LF foot does not, and every
    // contact left (the other legs) is finite
    for (int s = 0; s < a.layout.nslot; ++s) {
      if (which < 7 || s == 0) {
        EXPECT_FALSE(slots[s].active) << "q[" << which << "] NaN, slot " << s;
      }
      if (slots[s].active) {
        EXPECT_TRUE(std::isfinite(slots[s].depth) && std::isfinite(slots[s].p.x) && std::isfinite(slots[s].n.z));
      }
    }
    if (which < 7) {
      EXPECT_EQ(ws.fcl_calls, 0) << "q[" << which << "] NaN";
    }
  }
}

// beyond the grid the surface is the border continued: a sphere 5 mm into that continued ground
// half a metre outside the field gets depth 5 mm and the upward normal from both paths (not the
// distance to the grid's edge)
TEST(SphereFastPath, OutsideTheGridSeesTheBorderContinued) {
  const sim::Model m = sphere_model(kR);
  sim::ContactParams p;
  sim::FclWorkspace fw(m, p, 0.1);
  const Heightfield hf = field(TerrainType::SlopeUp, 3);  // border height 0.4 x (5 - 1) = 1.6 m
  const int cells = sim::sphere_block_cells(kR, p.max_margin, hf.res());
  for (auto [x, y] : {std::pair{5.5, 0.3}, std::pair{-0.2, -5.7}, std::pair{6.0, 6.0}}) {
    const double h = hf.height(x, y);
    EXPECT_NEAR(h, 1.6, 1e-5);
    const Vec3<double> c{x, y, h + kR - 0.005};
    Contact<double> fast, ref;
    sim::sphere_heightfield_contact(hf, cells, c, kR, p.margin, fast);
    ASSERT_EQ(sim::fcl_geom_contacts(m, p, fw, 0, {sim::identity3<double>(), c}, hf, true, &ref, 1), 1);
    for (const Contact<double>* ct : {&fast, &ref}) {
      EXPECT_TRUE(ct->active);
      EXPECT_NEAR(ct->depth, 0.005, 1e-6) << x << ", " << y;
      EXPECT_NEAR(ct->n.z, 1.0, 1e-6);
      EXPECT_NEAR(ct->p.x, x, 1e-6);
      EXPECT_NEAR(ct->p.y, y, 1e-6);
      EXPECT_NEAR(ct->p.z, h, 1e-5);
    }
  }
}

// the velocity-aware margin: a foot 3 cm above the ground is no contact at rest and a speculative
// one (gap 3 cm) when it falls at 3 m/s: min(0.01 + 0.01 x 3, 0.05) = 0.04 m; capped at max_margin
TEST(DetectContacts, FastFeetGetTheirContactEarlier) {
  Anymal a;
  const Heightfield hf = field(TerrainType::Flat, 0);
  const double z = 1.0 - (a.lowest_foot(1.0) - kR) + 0.03;
  a.q[2] = z;
  sim::CollisionWorkspace ws(a.m, a.layout, a.p, hf.res());
  sim::Kinematics<double> k(a.m);
  std::vector<Contact<double>> slots(a.layout.nslot), ref(a.layout.nslot);
  for (double vz : {0.0, -3.0, -30.0}) {
    std::vector<double> v(a.m.nv, 0.0);
    v[2] = vz;
    sim::forward_kinematics(a.m, k, a.q.data(), v.data());
    const int low = a.layout.sphere_geoms[0];
    const double expect = std::min(a.p.margin + a.p.speculative_time * std::fabs(vz), a.p.max_margin);
    EXPECT_NEAR(sim::sphere_margin(a.m, a.p, k, low), expect, 1e-12);
    sim::detect_contacts(a.m, a.layout, a.p, ws, k, hf, slots.data());
    sim::detect_contacts_fcl(a.m, a.layout, a.p, ws, k, hf, ref.data());
    int active = 0;
    for (int f = 0; f < 4; ++f) {
      const int s = a.layout.sphere_slot(f);
      active += slots[s].active;
      EXPECT_EQ(ref[s].active, slots[s].active);
      if (slots[s].active) {
        EXPECT_NEAR(ref[s].depth, slots[s].depth, 1e-9);
      }
    }
    EXPECT_EQ(active, vz == 0.0 ? 0 : 4) << "vz " << vz;
  }
}
}  // namespace

namespace {

// a field of 21 x 21 vertices at 0.1 m, origin (-1, -1), height f(x) of the vertex's x
template <class F>
Heightfield x_profile(F f) {
  std::vector<float> h(21 * 21);
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 21; ++i) h[j * 21 + i] = float(f(-1.0 + 0.1 * i));
  return Heightfield(21, 21, 0.1, -1.0, -1.0, h);
}

// the fast path with two contacts per sphere, in S, on the centre c (margin 0.01)
template <class S>
std::array<Contact<S>, 2> two_contacts(const Heightfield& hf, const Vec3<double>& c) {
  std::array<Contact<S>, 2> out;
  const int cells = sim::sphere_block_cells(kR, 0.05, hf.res());
  sim::sphere_heightfield_contacts(hf, cells, Vec3<S>{S(c.x), S(c.y), S(c.z)}, S(kR), S(0.01), 2, out.data());
  return out;
}

// the two contacts are the expected faces' (depth d, normal n, in either order)
template <class S>
void expect_faces(const std::array<Contact<S>, 2>& out, const Vec3<double> (&n)[2], const double (&d)[2], double tol,
                  const std::string& what) {
  ASSERT_TRUE(out[0].active && out[1].active) << what;
  const Vec3<double> n0{double(out[0].n.x), double(out[0].n.y), double(out[0].n.z)};
  const int first = dist3(n0, n[0]) < dist3(n0, n[1]) ? 0 : 1;
  for (int j = 0; j < 2; ++j) {
    const int e = j == 0 ? first : 1 - first;
    const Vec3<double> nj{double(out[j].n.x), double(out[j].n.y), double(out[j].n.z)};
    EXPECT_LT(dist3(nj, n[e]), tol) << what << " slot " << j;
    EXPECT_NEAR(double(out[j].depth), d[e], tol) << what << " slot " << j;
  }
}

template <class S>
void concave_and_planar(double tol) {
  // a V-groove along y (faces z = 0.5 |x|): a sphere pressed 5 mm into both faces
  const Heightfield groove = x_profile([](double x) { return 0.5 * std::fabs(x); });
  const double s = std::sqrt(1.25);
  const Vec3<double> nv[2] = {{-0.5 / s, 0.0, 1.0 / s}, {0.5 / s, 0.0, 1.0 / s}};
  const double dv[2] = {0.005, 0.005};
  expect_faces(two_contacts<S>(groove, {0.0, 0.03, (kR - 0.005) * s}), nv, dv, tol, "V-groove");
  // off-centre: 2 mm into the x > 0 face, 1 mm gap to the other (within the margin)
  {
    // the centre's signed distances to the faces: d+ = (z - 0.5 x) / s, d- = (z + 0.5 x) / s
    const double dp = kR - 0.002, dm = kR + 0.001;
    const double z = s * (dp + dm) / 2.0, x = s * (dm - dp);
    const double d2[2] = {0.002, -0.001};
    expect_faces(two_contacts<S>(groove, {x, -0.27, z}), nv, d2, tol, "V-groove off-centre");
  }
  // the foot of a stair riser: tread z = 0 for x <= 0, riser z = 2 x up to the tread z = 0.2 at x >= 0.1;
  // a sphere 3 mm into the lower tread and 4 mm into the riser
  const Heightfield stair = x_profile([](double x) { return x > 0.05 ? 0.2 : 0.0; });
  const double s5 = std::sqrt(5.0);
  const double cz = kR - 0.003, cxr = (cz - s5 * (kR - 0.004)) / 2.0;
  const Vec3<double> ns[2] = {{0.0, 0.0, 1.0}, {-2.0 / s5, 0.0, 1.0 / s5}};
  const double ds[2] = {0.003, 0.004};
  expect_faces(two_contacts<S>(stair, {cxr, 0.41, cz}), ns, ds, tol, "stair riser foot");
  // one contact where there is no second face: flat ground, a slope, the stair's convex top edge
  const Heightfield flat = field(TerrainType::Flat, 0);
  const Heightfield slope = field(TerrainType::SlopeUp, 3);  // gradient 0.4 on x > 1, |y| < x - 1
  const double g = 0.4, sg = std::sqrt(1 + g * g);
  const Vec3<double> on_slope = Vec3<double>{2.0, 0.05, g * 1.0} + (kR - 0.004) * Vec3<double>{-g / sg, 0.0, 1.0 / sg};
  const std::pair<const Heightfield*, Vec3<double>> single[] = {
      {&flat, {0.123, -0.456, kR - 0.004}},
      {&slope, on_slope},
      {&stair, {0.11, 0.2, 0.2 + kR - 0.002}},   // on the upper tread, 1 cm from its edge
      {&stair, {0.12, 0.2, 0.2 + kR + 0.002}},   // a 2 mm gap there
  };
  for (const auto& [hf, c] : single) {
    const std::array<Contact<S>, 2> out = two_contacts<S>(*hf, c);
    EXPECT_TRUE(out[0].active) << c.x << " " << c.z;
    EXPECT_FALSE(out[1].active) << c.x << " " << c.z << ": second depth " << out[1].depth;
  }
  // the first slot is sphere_heightfield_contact's, bit for bit
  Contact<S> one;
  sim::sphere_heightfield_contact(stair, sim::sphere_block_cells(kR, 0.05, 0.1), Vec3<S>{S(cxr), S(0.41), S(cz)},
                                  S(kR), S(0.01), one);
  const std::array<Contact<S>, 2> two = two_contacts<S>(stair, {cxr, 0.41, cz});
  EXPECT_EQ(one.depth, two[0].depth);
  EXPECT_EQ(one.n.x, two[0].n.x);
  EXPECT_EQ(one.p.z, two[0].p.z);
}

}  // namespace

// a sphere in a concave corner (a V-groove, the foot of a stair riser) gets two active contacts
// with the two face normals; on flat ground, a slope or a convex edge exactly one
TEST(SphereFastPath, ConcaveCornerGetsTwoContacts) {
  concave_and_planar<double>(1e-6);  // the field's heights are floats
  concave_and_planar<float>(2e-5);
}

// a NaN centre: both slots inactive; sphere_contacts outside 1..4 is an error
TEST(SphereFastPath, SecondContactNanAndBadCount) {
  const Heightfield hf = x_profile([](double x) { return 0.5 * std::fabs(x); });
  const std::array<Contact<double>, 2> out = two_contacts<double>(hf, {std::nan(""), 0.0, 0.03});
  EXPECT_FALSE(out[0].active);
  EXPECT_FALSE(out[1].active);
  Contact<double> c[5];
  for (int n : {0, 5})
    EXPECT_THROW(sim::sphere_heightfield_contacts(hf, 3, Vec3<double>{0.0, 0.0, 0.03}, kR, 0.01, n, c),
                 std::invalid_argument)
        << n;
}

// a pyramid pit (z = 0.5 (|x| + |y|): four planar faces meet at the origin): a sphere pressed 4 mm
// into all four gets four active contacts with the four face normals and equal depths; the first two
// slots are those of two contacts per sphere, bit for bit; with three slots the first three
template <class S>
void pit_contacts(double tol) {
  std::vector<float> h(21 * 21);
  for (int j = 0; j < 21; ++j)
    for (int i = 0; i < 21; ++i) h[j * 21 + i] = float(0.5 * (std::fabs(-1.0 + 0.1 * i) + std::fabs(-1.0 + 0.1 * j)));
  const Heightfield pit(21, 21, 0.1, -1.0, -1.0, h);
  const double s = std::sqrt(1.5);  // |(0.5, 0.5, 1)|: each face's distance scale
  const Vec3<S> c{S(0), S(0), S((kR - 0.004) * s)};
  const int cells = sim::sphere_block_cells(kR, 0.05, pit.res());
  Contact<S> four[4], two[2], three[3];
  sim::sphere_heightfield_contacts(pit, cells, c, S(kR), S(0.01), 4, four);
  sim::sphere_heightfield_contacts(pit, cells, c, S(kR), S(0.01), 2, two);
  sim::sphere_heightfield_contacts(pit, cells, c, S(kR), S(0.01), 3, three);
  int quadrants = 0;
  for (int j = 0; j < 4; ++j) {
    ASSERT_TRUE(four[j].active) << j;
    EXPECT_NEAR(double(four[j].depth), 0.004, tol) << j;
    // the normal of the face under quadrant (sx, sy) is (-0.5 sx, -0.5 sy, 1) / s
    const double nx = double(four[j].n.x) * s, ny = double(four[j].n.y) * s;
    EXPECT_NEAR(std::fabs(nx), 0.5, tol) << j;
    EXPECT_NEAR(std::fabs(ny), 0.5, tol) << j;
    EXPECT_NEAR(double(four[j].n.z) * s, 1.0, tol) << j;
    quadrants |= 1 << ((nx > 0) + 2 * (ny > 0));
  }
  EXPECT_EQ(quadrants, 15);  // one contact on each face
  for (int j = 0; j < 2; ++j) EXPECT_EQ(two[j].depth, four[j].depth) << j;
  for (int j = 0; j < 3; ++j) EXPECT_EQ(three[j].n.x, four[j].n.x) << j;
  // on flat ground the further slots stay inactive
  const Heightfield flat = x_profile([](double) { return 0.0; });
  sim::sphere_heightfield_contacts(flat, cells, Vec3<S>{S(0.03), S(0.02), S(kR - 0.004)}, S(kR), S(0.01), 4, four);
  EXPECT_TRUE(four[0].active);
  for (int j = 1; j < 4; ++j) EXPECT_FALSE(four[j].active) << j;
}

TEST(SphereFastPath, PyramidPitGetsFourContacts) {
  pit_contacts<double>(1e-6);
  pit_contacts<float>(2e-5);
}
