#include "terrain/mjcf_hfield.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <random>

#include "terrain/generators.h"

namespace {

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "herd_terrain_mjcf_test";
  std::filesystem::create_directories(dir);
  return dir;
}

// MuJoCo's surface height at (x, y): a ray straight down onto the static hfield geom
double mujoco_height(const mjModel* m, mjData* d, double x, double y) {
  const mjtNum from[3] = {x, y, 100.0}, dir[3] = {0.0, 0.0, -1.0};
  int geom = -1;
  const mjtNum dist = mj_ray(m, d, from, dir, nullptr, 1, -1, &geom);
  EXPECT_EQ(geom, 0);
  return 100.0 - dist;
}

// load the exported scene in MuJoCo 2.2.2 and compare heights at random points, at vertices
// and on both sides of cell diagonals against Heightfield::height
void check_in_mujoco(const sim::Heightfield& f, const std::string& name, double tol) {
  const auto xml = temp_dir() / (name + ".xml");
  terrain::write_mjcf_scene(f, xml.string());
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml.string().c_str(), nullptr, err, sizeof err);
  ASSERT_NE(m, nullptr) << err;
  ASSERT_EQ(m->nhfield, 1);
  EXPECT_EQ(m->hfield_nrow[0], f.ny());
  EXPECT_EQ(m->hfield_ncol[0], f.nx());
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const double x = f.origin_x() + (0.02 + 0.96 * U(rng)) * f.size_x();
    const double y = f.origin_y() + (0.02 + 0.96 * U(rng)) * f.size_y();
    ASSERT_NEAR(mujoco_height(m, d, x, y), f.height(x, y), tol) << name << " at " << x << ", " << y;
  }
  // points a quarter cell either side of a diagonal: they tell the diagonal apart
  for (int k = 0; k < 100; ++k) {
    const int i = 1 + int(U(rng) * (f.nx() - 3)), j = 1 + int(U(rng) * (f.ny() - 3));
    for (auto [u, v] : {std::pair{0.75, 0.25}, std::pair{0.25, 0.75}, std::pair{0.0, 0.0}}) {
      const double x = f.origin_x() + (i + u) * f.res(), y = f.origin_y() + (j + v) * f.res();
      ASSERT_NEAR(mujoco_height(m, d, x, y), f.height(x, y), tol) << name << " cell " << i << ", " << j;
    }
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

}  // namespace

TEST(MjcfHfield, RoughMatchesMuJoCo) {
  terrain::GeneratorParams p;
  p.half_size = 4.0;
  std::mt19937_64 rng(3);
  check_in_mujoco(terrain::random_uniform_field(p, 0.1, rng), "rough", 1e-5);
}

TEST(MjcfHfield, StairsMatchMuJoCo) {
  terrain::GeneratorParams p;
  p.half_size = 5.0;
  check_in_mujoco(terrain::pyramid_stairs_field(p, -0.2), "stairs", 1e-5);
}

// a constant field (MuJoCo needs a positive elevation range) sits at its height
TEST(MjcfHfield, FlatAtOffsetHeight) {
  std::vector<float> h(21 * 11, 0.25f);
  const sim::Heightfield f(21, 11, 0.1, 1.0, -3.0, h);  // off-centre, not square
  check_in_mujoco(f, "flat", 1e-6);
}

// a rough field whose random values tell rows from columns: a wrong orientation fails
TEST(MjcfHfield, RowsAreY) {
  std::vector<float> h(31 * 17);
  for (int j = 0; j < 17; ++j)
    for (int i = 0; i < 31; ++i) h[j * 31 + i] = float(0.01 * i + 0.1 * j * j);
  check_in_mujoco(sim::Heightfield(31, 17, 0.1, -1.5, 0.0, h), "ramp", 1e-5);
}
