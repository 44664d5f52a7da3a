// Herd's step against MuJoCo 2.2.2 (issue 3, Validation): ANYmal D dropped from 0.6 m and held at the
// default pose by the DC motor, same model, same terrain (the field exported as a MuJoCo hfield), same
// gains, friction 1. Herd: rl::RolloutEnvs (sim::step in float, the path training uses); MuJoCo:
// tools::MujocoScene with MuJoCo's default soft contacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "rl/runner/rollout.h"
#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/kinematics.h"
#include "terrain/generators.h"
#include "tools/support/mujoco_scene.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// the figures of one drop: base height above the drop point's terrain at 1 s and 3 s, the feet's
// mean horizontal drift per second from 1 s to 3 s, and whether it stands at 3 s
struct Drop {
  double z1 = 0.0, z3 = 0.0;
  double creep = 0.0;  // m/s
  double sink = 0.0;   // deepest foot at 1 s: terrain height under the foot centre - its lowest point, m
  bool stands = false;
};

struct Spot {
  double x = 0.0, y = 0.0;
};

// drop height reference: the highest terrain under the robot's footprint (1.2 m x 0.8 m around the
// base), so a drop at a step edge starts with every foot above the surface
double ground_under(const sim::Heightfield& f, Spot s) {
  double h = -1e9;
  for (double dx = -0.6; dx <= 0.6; dx += 0.05)
    for (double dy = -0.4; dy <= 0.4; dy += 0.05) h = std::max(h, f.height(s.x + dx, s.y + dy));
  return h;
}

// standing: base at least 0.3 m above the terrain under it, tilted less than 30 degrees
bool upright(double base_height, double up_z) { return base_height > 0.3 && up_z > std::cos(M_PI / 6); }

// feet as (x, y, z) x 4: mean horizontal drift per second over the 2 s between p1 and p3
double creep_of(const std::vector<double>& p1, const std::vector<double>& p3) {
  double c = 0.0;
  for (int f = 0; f < 4; ++f) c += std::hypot(p3[3 * f] - p1[3 * f], p3[3 * f + 1] - p1[3 * f + 1]) / 4.0 / 2.0;
  return c;
}
double sink_of(const sim::Heightfield& hf, const std::vector<double>& p) {
  double s = -1e9;
  for (int f = 0; f < 4; ++f)
    s = std::max(s, hf.height(p[3 * f], p[3 * f + 1]) - (p[3 * f + 2] - robot::anymal_d_foot_radius));
  return s;
}

Drop herd_drop(const sim::Heightfield& f, Spot s, double kp, double kd) {
  rl::RolloutConfig c;
  c.kp = kp;
  c.kd = kd;
  rl::RolloutEnvs envs(anymal(), c, f, 1);
  const double g = ground_under(f, s);
  envs.reset(0, s.x, s.y, g + 0.6);
  const std::vector<float> zero(anymal().njnt, 0.0f);
  sim::Kinematics<double> k(anymal());
  auto feet = [&] {
    const auto& q = envs.state(0).q;
    std::vector<double> qd(q.begin(), q.end());
    sim::forward_kinematics(anymal(), k, qd.data());
    std::vector<double> p;
    for (int geom : robot::anymal_d_foot_geoms(anymal())) {
      const sim::Pose<double> X = sim::geom_pose(anymal(), k, geom);
      p.insert(p.end(), {X.p.x, X.p.y, X.p.z});
    }
    return p;
  };
  Drop d;
  for (int i = 0; i < 50; ++i) envs.policy_step(zero.data());  // 1 s
  d.z1 = envs.state(0).q[2] - g;
  const std::vector<double> p1 = feet();
  for (int i = 0; i < 100; ++i) envs.policy_step(zero.data());  // 3 s
  d.z3 = envs.state(0).q[2] - g;
  const std::vector<double> p3 = feet();
  d.creep = creep_of(p1, p3);
  d.sink = sink_of(f, p1);
  const auto& q = envs.state(0).q;
  d.stands = upright(envs.base_height(0), 1.0 - 2.0 * (q[4] * q[4] + q[5] * q[5])) && !envs.fallen_ever(0);
  return d;
}

// MuJoCo's friction: its defaults (pyramidal cone, soft: the feet slip under load), or Herd's model
// (the elliptic Coulomb cone with MuJoCo's noslip post-solve: friction that holds without creep;
// normal contact stays MuJoCo's soft default)
enum class MjFriction { Default, Coulomb };

// dt: MuJoCo's step (the motor is applied every step)
Drop mujoco_drop(const sim::Heightfield& f, Spot s, double kp, double kd, MjFriction fr = MjFriction::Default,
                 double dt = 0.005) {
  tools::MujocoSceneOptions o;
  o.dt = dt;
  o.kp = kp;
  o.kd = kd;
  o.window_half = 4.0;
  o.center_x = s.x;
  o.center_y = s.y;
  tools::MujocoScene sc(anymal(), &f, o);
  if (fr == MjFriction::Coulomb) {
    // mjOption is plain data of the scene's own mjModel (MujocoScene has no option for it)
    mjModel* mm = const_cast<mjModel*>(sc.model());
    mm->opt.cone = mjCONE_ELLIPTIC;
    mm->opt.noslip_iterations = 20;
  }
  auto d = sc.make_data();
  const double g = ground_under(f, s);
  sc.reset(d.get(), s.x, s.y, g + 0.6);
  auto feet = [&] {
    std::vector<double> p;
    for (int geom : sc.foot_geoms())
      p.insert(p.end(), {d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1], d->geom_xpos[3 * geom + 2]});
    return p;
  };
  // the base body touching the terrain (MuJoCo's contacts of body 1)
  bool base_touched = false;
  auto run = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      sc.step(d.get());
      for (int c = 0; c < d->ncon; ++c) {
        const int b1 = sc.model()->geom_bodyid[d->contact[c].geom1], b2 = sc.model()->geom_bodyid[d->contact[c].geom2];
        base_touched |= (b1 == sc.mj_body(0) || b2 == sc.mj_body(0)) && d->contact[c].dist < 0.0;
      }
    }
  };
  Drop r;
  const int per_second = int(std::lround(1.0 / dt));
  run(per_second);
  r.z1 = d->qpos[2] - g;
  const std::vector<double> p1 = feet();
  run(2 * per_second);
  r.z3 = d->qpos[2] - g;
  const std::vector<double> p3 = feet();
  r.creep = creep_of(p1, p3);
  r.sink = sink_of(f, p1);
  const double h = d->qpos[2] - f.height(d->qpos[0], d->qpos[1]);
  r.stands = upright(h, 1.0 - 2.0 * (d->qpos[4] * d->qpos[4] + d->qpos[5] * d->qpos[5])) && !base_touched;
  return r;
}

void report(const char* what, const Drop& h, const Drop& m) {
  std::printf("%s: herd z(1 s) %.4f z(3 s) %.4f creep %.4f m/s sink %.4f %s | mujoco z(1 s) %.4f z(3 s) %.4f "
              "creep %.4f m/s sink %.4f %s\n",
              what, h.z1, h.z3, h.creep, h.sink, h.stands ? "stands" : "falls", m.z1, m.z3, m.creep, m.sink,
              m.stands ? "stands" : "falls");
  ::testing::Test::RecordProperty("herd_z1", std::to_string(h.z1));
  ::testing::Test::RecordProperty("mujoco_z1", std::to_string(m.z1));
  ::testing::Test::RecordProperty("herd_creep", std::to_string(h.creep));
  ::testing::Test::RecordProperty("mujoco_creep", std::to_string(m.creep));
}

terrain::GeneratorParams field_params() {
  terrain::GeneratorParams g;
  g.half_size = 6.0;
  return g;
}

TEST(StandMujoco, FlatKp80) {
  const sim::Heightfield f = terrain::flat_field(field_params());
  const Drop h = herd_drop(f, {}, 80.0, 2.0), m = mujoco_drop(f, {}, 80.0, 2.0);
  report("flat kp 80 kd 2", h, m);
  EXPECT_NEAR(h.z1, m.z1, 0.015);
  EXPECT_TRUE(h.stands);
  EXPECT_TRUE(m.stands);
  // MuJoCo's soft contacts creep (the issue: ~2 cm/s); a Coulomb contact with mu = 1 holds the feet
  EXPECT_GT(m.creep, 0.01);
  EXPECT_LT(h.creep, 0.002);
}

TEST(StandMujoco, FlatKp300) {
  const sim::Heightfield f = terrain::flat_field(field_params());
  const Drop h = herd_drop(f, {}, 300.0, 5.0), m = mujoco_drop(f, {}, 300.0, 5.0);
  report("flat kp 300 kd 5", h, m);
  EXPECT_NEAR(h.z1, m.z1, 0.015);
  EXPECT_TRUE(h.stands);
  EXPECT_LT(h.creep, 0.002);
}

// Rough ground, levels 1 and 3, three drop spots each. Against MuJoCo's defaults Herd stands higher
// by up to 6.9 cm (14:38 UTC; 16:00 UTC: level 1 (0, 0) Herd 0.527 m, MuJoCo 0.492; level 3
// (1.3, -0.7) 0.518 vs 0.449). Why (measured 15:50 UTC): not chaos (under 2-5 mm shifts of the
// drop point Herd moves at most 1.4 cm and MuJoCo's defaults at most 2.5 cm, less than the
// 3.5-6.9 cm gaps) and not the solve (Herd with 100 PGS sweeps instead of 30 gives the same heights
// to 0.1 mm): MuJoCo's default
// pyramidal soft friction lets the feet slip outward while they take the landing's load, more on
// rough ground's slanted facets; with MuJoCo's elliptic cone and its noslip pass (Coulomb friction
// that holds, Herd's model) MuJoCo stands within 0.1-1.1 cm of Herd at five of the six drops. The
// sixth, level 3 at (0, 0), stays 2.2 cm apart: MuJoCo's own 5 ms step is off there (at 1 ms it
// stands 0.54 cm from Herd: RoughWedgedFoot below). So the Coulomb reference is MuJoCo at 1 ms, its
// converged answer (the other five drops move <= 0.21 cm with MuJoCo's dt).
void rough_drop(int level, Spot s, bool expect_agree) {
  std::mt19937_64 rng(7 + level);
  const sim::Heightfield f = terrain::generate(field_params(), terrain::TerrainType::Rough, level, rng);
  const Drop h = herd_drop(f, s, 80.0, 2.0), m = mujoco_drop(f, s, 80.0, 2.0, MjFriction::Coulomb, 0.001);
  const Drop md = mujoco_drop(f, s, 80.0, 2.0);
  const std::string what = "rough level " + std::to_string(level) + " at (" + std::to_string(s.x) + ", " +
                           std::to_string(s.y) + ") kp 80";
  report((what + ", MuJoCo Coulomb at 1 ms").c_str(), h, m);
  std::printf("  MuJoCo defaults: z(1 s) %.4f\n", md.z1);
  if (expect_agree) {
    EXPECT_NEAR(h.z1, m.z1, 0.015) << what;
  }
  EXPECT_EQ(h.stands, m.stands) << what;
  EXPECT_TRUE(h.stands) << what;
  EXPECT_LT(h.creep, 0.01) << what;
}

TEST(StandMujoco, RoughLevel1) {
  for (Spot s : {Spot{0.0, 0.0}, Spot{1.3, -0.7}, Spot{-2.1, 1.6}}) rough_drop(1, s, true);
}
TEST(StandMujoco, RoughLevel3) {
  for (Spot s : {Spot{1.3, -0.7}, Spot{-2.1, 1.6}}) rough_drop(3, s, true);
}
// Herd 0.468 m, MuJoCo (Coulomb friction) 0.490 m at its 5 ms step, MuJoCo defaults 0.480 m at 1 s.
// Measured 17 Dec 23:40 UTC (per foot every 5 ms): not a Herd contact bug and not chaos (1 mm drop
// shifts move z(1 s) <= 1.3 mm in either engine). MuJoCo at its 5 ms step is not converged in dt:
// Herd 0.4684 / 0.4684 / 0.4681 / 0.4679 m at dt 5 / 2.5 / 1 / 0.5 ms, MuJoCo (Coulomb) 0.4901 /
// 0.4747 / 0.4738 / 0.4742 m. At 5 ms MuJoCo's RH foot, wedged in a V groove (faces n_x -0.37 and
// +0.38), loses its contact for one step at 0.170 s (gap 0.1 mm, MuJoCo's margin 0), the loaded leg
// drives it 1.05 cm into the ground in 5 ms (577 N, 6 prism contacts, three tilted -y by 0.45-0.6
// where the faces tilt 0.04-0.14), and it slides 4.4 cm down the groove. Herd and MuJoCo at 1 ms
// keep it in the groove; on the rebound it lifts off (0.45-0.47 s), lands on a 45.3 deg facet (tan > mu 1)
// and slides into the hollow: RH foot at 1 s Herd (-0.604, -0.303, 0.046), MuJoCo 1 ms (-0.586,
// -0.293, 0.047), 5 ms (-0.508, -0.352, 0.085). Against MuJoCo at 1 ms this drop agrees (0.54 cm; 3 s:
// 0.4637 vs 0.4671); the other five rough drops move <= 0.21 cm with MuJoCo's dt.
TEST(StandMujoco, RoughWedgedFoot) { rough_drop(3, Spot{0.0, 0.0}, true); }

// level 2 and 3 stairs, up and down: on the platform, and half on the first step edge (base over the
// edge at 1.5 m: the platform is 3 m wide), straight and at 45 degrees across the corner.
// A drop's outcome counts only where it is well posed for the reference: MuJoCo's outcome is the
// same with the drop point moved 2 cm either way along x and along y. The stairs_up level 2 edge
// (1.5, 0) is not (measured 16:10 UTC, both engines): 1 cm further out both fall, 1 cm further in
// both stand; exactly at 1.5 m MuJoCo stands crouched and Herd falls: the spot sits on the
// stand/fall boundary, where the outcome is decided by millimetres, not by the contact model.
// Every drop must stay finite in Herd (robots tumbling down the stairs leave the 6 m field: the
// border continued, sim/collision.h; before that fix two drops went non-finite).
TEST(StandMujoco, StairsStandOrFallAlike) {
  int compared = 0, skipped = 0;
  for (auto type : {terrain::TerrainType::StairsUp, terrain::TerrainType::StairsDown})
    for (int level : {2, 3}) {
      std::mt19937_64 rng(1);
      const sim::Heightfield f = terrain::generate(field_params(), type, level, rng);
      for (Spot s : {Spot{0.0, 0.0}, Spot{1.5, 0.0}, Spot{0.0, -1.5}, Spot{1.5, 1.5}}) {
        const Drop h = herd_drop(f, s, 80.0, 2.0), m = mujoco_drop(f, s, 80.0, 2.0);
        const std::string what = std::string(terrain::terrain_type_name(type)) + " level " + std::to_string(level) +
                                 " at (" + std::to_string(s.x) + ", " + std::to_string(s.y) + ")";
        report(what.c_str(), h, m);
        EXPECT_TRUE(std::isfinite(h.z3)) << what;
        bool well_posed = true;
        for (Spot d : {Spot{0.02, 0.0}, Spot{-0.02, 0.0}, Spot{0.0, 0.02}, Spot{0.0, -0.02}})
          well_posed &= mujoco_drop(f, {s.x + d.x, s.y + d.y}, 80.0, 2.0).stands == m.stands;
        if (!well_posed) {
          std::printf("  not well posed (MuJoCo's outcome changes within 2 cm): not compared\n");
          ++skipped;
          continue;
        }
        ++compared;
        EXPECT_EQ(h.stands, m.stands) << what;
      }
    }
  std::printf("stairs: %d drops compared, %d on a stand/fall boundary\n", compared, skipped);
  EXPECT_GE(compared, 13);
}

}  // namespace
