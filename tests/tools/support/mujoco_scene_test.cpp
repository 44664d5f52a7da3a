// The MuJoCo reference scene: Herd's ANYmal D on Herd's heightfield, Herd's DC motor, no self-collision.
#include "tools/support/mujoco_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>

#include "robot/anymal_d.h"
#include "terrain/generators.h"

namespace {

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

terrain::GeneratorParams small_field(double half = 6.0) {
  terrain::GeneratorParams g;
  g.half_size = half;
  return g;
}

// MuJoCo's surface height at (x, y): a ray straight down onto the terrain geom
double mujoco_height(const tools::MujocoScene& sc, const mjData* d, double x, double y) {
  const mjtNum from[3] = {x, y, 50.0}, dir[3] = {0.0, 0.0, -1.0};
  int geom = -1;
  const mjtNum dist = mj_ray(sc.model(), d, from, dir, nullptr, 1, -1, &geom);
  EXPECT_EQ(geom, sc.terrain_geom());
  return 50.0 - dist;
}

TEST(MujocoScene, RoughWindowIsHerdsSurface) {
  std::mt19937_64 rng(3);
  const sim::Heightfield f = terrain::generate(small_field(), terrain::TerrainType::Rough, 3, rng);
  tools::MujocoSceneOptions o;
  o.window_half = 3.0;
  o.center_x = 1.0;
  o.center_y = -0.5;
  tools::MujocoScene sc(anymal(), &f, o);
  auto d = sc.make_data();
  sc.reset(d.get(), 100.0, 100.0, 5.0);  // robot out of the rays' way
  std::uniform_real_distribution<double> ux(-1.9, 3.9), uy(-3.4, 2.4);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double x = ux(rng), y = uy(rng);
    worst = std::max(worst, std::abs(mujoco_height(sc, d.get(), x, y) - f.height(x, y)));
  }
  // hfield_data is float normalized to the height range (0.1 m): ~1e-8 m
  EXPECT_LT(worst, 1e-6);
}

TEST(MujocoScene, OnlyRobotTerrainPairsCollide) {
  const sim::Heightfield f = terrain::flat_field(small_field(2.0));
  tools::MujocoScene sc(anymal(), &f);
  const mjModel* m = sc.model();
  ASSERT_EQ(m->ngeom, anymal().ngeom + 1);
  for (int a = 0; a < m->ngeom; ++a)
    for (int b = a + 1; b < m->ngeom; ++b) {
      const bool pair = (m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a]);
      const bool terrain = a == sc.terrain_geom() || b == sc.terrain_geom();
      EXPECT_EQ(pair, terrain) << "geoms " << a << ", " << b;
    }
  for (int g = 0; g < m->ngeom; ++g) EXPECT_EQ(m->geom_friction[3 * g], 1.0);
  EXPECT_EQ(m->opt.timestep, 0.005);
  EXPECT_EQ(m->opt.solver, mjSOL_NEWTON);
  EXPECT_EQ(m->opt.cone, mjCONE_PYRAMIDAL);
}

TEST(MujocoScene, StepAppliesHerdsMotor) {
  const sim::Heightfield f = terrain::flat_field(small_field(2.0));
  tools::MujocoSceneOptions o;
  o.kp = 300.0;
  o.kd = 5.0;
  tools::MujocoScene sc(anymal(), &f, o);
  auto d = sc.make_data();
  sc.reset(d.get(), 0.0, 0.0, 0.6);
  for (int k = 0; k < 20; ++k) sc.step(d.get());
  std::vector<double> target = sc.default_angles();
  target[1] += 0.3;
  std::vector<double> q(d->qpos + 7, d->qpos + 19), qd(d->qvel + 6, d->qvel + 18);
  sc.step(d.get(), target.data());
  for (int j = 0; j < 12; ++j)
    EXPECT_EQ(d->qfrc_applied[6 + j], sim::dc_motor_torque(o.motor, 300.0, 5.0, target[j], q[j], qd[j])) << j;
  for (int k = 0; k < 6; ++k) EXPECT_EQ(d->qfrc_applied[k], 0.0);
}

TEST(MujocoScene, BadOptionIsNamed) {
  tools::MujocoSceneOptions o;
  o.mu = -1.0;
  try {
    tools::MujocoScene sc(anymal(), nullptr, o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mu"), std::string::npos) << e.what();
  }
}

TEST(MujocoScene, RunnerStandsTheEnvsOnTheirFeet) {
  const sim::Heightfield f = terrain::flat_field(small_field(2.0));
  tools::MujocoScene sc(anymal(), &f);
  tools::MujocoBenchOptions o;
  o.envs = 4;
  o.steps = 40;
  o.threads = 2;
  const tools::MujocoBenchResult r = tools::run_mujoco_bench(sc, {}, o);
  EXPECT_EQ(r.env_steps, 160);
  // four feet on the ground (MuJoCo may give a foot more than one contact point on an hfield)
  EXPECT_GE(r.contacts_per_env, 4.0);
  EXPECT_LT(r.contacts_per_env, 12.0);
  EXPECT_GT(r.base_z_mean, 0.45);
  EXPECT_LT(r.base_z_mean, 0.62);
}

}  // namespace

namespace {

// dropped from 0.6 m at the default pose, held there: base height at t = 1 s, and the feet's mean
// horizontal drift per second between t = 1 s and t = 3 s
struct Drop {
  double z1 = 0.0;
  double creep = 0.0;
};
Drop drop_and_hold(const tools::MujocoScene& sc) {
  auto d = sc.make_data();
  sc.reset(d.get(), 0.0, 0.0, 0.6);
  for (int k = 0; k < 200; ++k) sc.step(d.get());
  Drop r;
  r.z1 = d->qpos[2];
  std::vector<double> p0;
  for (int g : sc.foot_geoms()) p0.insert(p0.end(), {d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1]});
  for (int k = 0; k < 400; ++k) sc.step(d.get());
  for (size_t f = 0; f < sc.foot_geoms().size(); ++f) {
    const int g = sc.foot_geoms()[f];
    r.creep += std::hypot(d->geom_xpos[3 * g] - p0[2 * f], d->geom_xpos[3 * g + 1] - p0[2 * f + 1]) / 4.0 / 2.0;
  }
  return r;
}

// the issue's MuJoCo figures (issue 3, Validation): 0.533 m with kp 80, kd 2; 0.568 m with kp 300, kd 5.
// They are a ground plane's; the same flat ground as an hfield stands 4-7 mm higher (measured 0.5396
// and 0.5722 m: MuJoCo's hfield prism collisions give more, softer contacts than the plane), and the
// soft contacts creep ~2 cm/s at kp 80 either way (measured 2.4 plane, 2.1 hfield)
TEST(MujocoScene, StandHeightsOfTheIssue) {
  const sim::Heightfield f = terrain::flat_field(small_field(3.0));
  for (auto [kp, kd, want] : {std::tuple{80.0, 2.0, 0.533}, std::tuple{300.0, 5.0, 0.568}}) {
    tools::MujocoSceneOptions o;
    o.kp = kp;
    o.kd = kd;
    const Drop h = drop_and_hold(tools::MujocoScene(anymal(), &f, o));
    o.plane = true;
    const Drop p = drop_and_hold(tools::MujocoScene(anymal(), nullptr, o));
    std::printf("kp %g kd %g: hfield z(1 s) %.4f m creep %.4f m/s; plane z(1 s) %.4f m creep %.4f m/s\n", kp, kd,
                h.z1, h.creep, p.z1, p.creep);
    EXPECT_NEAR(p.z1, want, 0.003) << "kp " << kp;
    EXPECT_NEAR(h.z1, p.z1 + 0.0055, 0.003) << "kp " << kp;
    EXPECT_GT(p.creep, 0.005) << "kp " << kp;
  }
}

}  // namespace
