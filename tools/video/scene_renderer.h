// One ANYmal D on a terrain field drawn by MuJoCo 2.2.2's renderer from Herd's MJCF export
// (robot::to_mjcf with its visual extras): the states come from Herd's simulator and are copied
// into mjData::qpos, then only mj_kinematics / mj_camlight run (MuJoCo never steps).
//
// - terrain: a square window of the field's vertices (window_half around the robot, the whole
//   field when smaller) as MuJoCo's hfield, heights scaled by the whole field's range; the window
//   moves along with the robot in steps of 2 m (the checker's period, so the pattern stays put)
//   and is uploaded again (mjr_uploadHField);
// - camera: mjCAMERA_FREE looking at the base from `distance` m at `elevation` deg, its azimuth
//   fixed in the world at the base's first heading + azimuth_offset deg (a turning robot turns
//   in the picture);
// - arrows 0.5 m above the base (IsaacLab's velocity markers): green the commanded planar velocity
//   in the heading frame, blue the base's measured planar velocity, 0.5 m per m/s;
// - text (mjr_overlay): the title at the top left, the command, the velocity and the time below.
#pragma once
#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/heightfield.h"
#include "sim/model.h"
#include "tools/support/mujoco_scene.h"

namespace tools {

struct RenderOptions {
  int width = 1280;  // pixels (IsaacLab's viewer default 1280 x 720); even, for yuv420p
  int height = 720;
  double window_half = 12.0;    // m: terrain drawn around the robot
  double distance = 3.5;        // m, camera to base
  double elevation = -20.0;     // deg
  double azimuth_offset = 60.0; // deg, from the base's first heading
};

// throws std::invalid_argument naming the option and its value
void check_render_options(const RenderOptions& o);

struct RenderFrame {
  const double* q = nullptr;                    // nq: base position, quaternion w x y z, joints
  std::optional<std::array<double, 3>> command; // vx, vy (m/s, heading frame), wz (rad/s)
  std::array<double, 3> lin_vel_world{};        // base linear velocity, world frame, m/s
  double wz = 0.0;                              // base yaw rate, rad/s
  double t = 0.0;                               // s
};

// base-frame vector v turned into the world by unit quaternion (w x y z)
std::array<double, 3> rotate_to_world(const double* quat, const std::array<double, 3>& v);

class SceneRenderer {
 public:
  // needs a current OpenGL context (tools::OffscreenGl); field is kept by reference
  SceneRenderer(const sim::Model& m, const sim::Heightfield& field, const RenderOptions& o, std::string title);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  int width() const { return opt_.width; }
  int height() const { return opt_.height; }
  // draws f; returns RGB24, width x height, bottom row first (OpenGL's order)
  const std::vector<std::uint8_t>& render(const RenderFrame& f);
  // world x, y of the terrain window's centre (tests)
  std::array<double, 2> window_center() const;

 private:
  void place_window(double x, double y);

  const sim::Heightfield& field_;
  RenderOptions opt_;
  std::string title_;
  MjModelPtr mj_;
  MjDataPtr d_;
  int terrain_geom_ = -1, light_ = -1;
  int ncol_ = 0, nrow_ = 0, i0_ = -1, j0_ = -1;  // the window: its size and first vertex
  int step_ = 1;                                  // window moves in multiples of this many vertices
  float zmin_ = 0.0f, zrange_ = 1.0f;
  bool have_azimuth_ = false;
  double azimuth_ = 0.0;
  mjvScene scn_;
  mjvCamera cam_;
  mjvOption vopt_;
  mjrContext con_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace tools
