// MuJoCo 2.2.2 as the reference simulator of Herd's robot on Herd's terrain: one mjModel of ANYmal D
// on a heightfield, Herd's own DC motor applied through qfrc_applied, and a multi-env runner that
// measures MuJoCo's steps/s (the MuJoCo half of `herd bench`).
//
// The scene (robot::to_mjcf with its hfield placeholder):
// - the robot: Herd's sim::Model written as MJCF (q and v index for index the same as Herd's);
//   robot geoms contype 1, conaffinity 0 and the terrain contype 1, conaffinity 1, so only
//   robot-terrain pairs collide (no self-collision; each env is its own world anyway);
// - the terrain: the field's vertices inside a square window around a centre (the whole field when
//   the window is not smaller), as an <hfield> whose samples are copied into hfield_data after
//   loading. The same vertices, the same diagonal: the same surface as sim::Heightfield (the terrain
//   helper's tests/terrain/mjcf_hfield_test.cpp checks it with mj_ray);
// - MuJoCo's default solver and contact parameters (Newton, pyramidal cone, solref 0.02 1, solimp
//   0.9 0.95 0.001), friction mu on every geom (MuJoCo mixes by max: the contact gets mu), dt 0.005,
//   semi-implicit Euler;
// - the actuator: tau = sim::dc_motor_torque(q*, q, qdot) into qfrc_applied of the 12 joint dofs
//   before every mj_step, so MuJoCo and Herd drive the robot with the very same function.
#pragma once
#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/actuator.h"
#include "sim/heightfield.h"
#include "sim/model.h"
#include "terrain/layout.h"

namespace tools {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// loads MJCF text through a temporary file; throws std::runtime_error with MuJoCo's message
MjModelPtr load_mjcf_string(const std::string& xml);

struct MujocoSceneOptions {
  double dt = 0.005;          // s
  double mu = 1.0;            // sliding friction of every geom (terrain and robot)
  double kp = 80.0;           // DC motor gains (SPEC 1 defaults)
  double kd = 2.0;
  sim::DcMotorParams motor;   // limits (saturation, effort, vmax); its kp/kd are ignored
  bool contacts = true;       // false: <flag contact="disable"/> (the ~210k steps/s figure)
  double window_half = 8.0;   // m: the hfield holds the field's vertices within this half size of
                              // (center_x, center_y); <= 0 or larger than the field: all of it
  double center_x = 0.0;
  double center_y = 0.0;
  bool plane = false;         // without a field: a ground plane at z = 0 as the terrain geom
};

class MujocoScene {
 public:
  // robot model m on field (nullptr: the plane z = 0 when options.plane, else no terrain at all); throws std::invalid_argument on a bad
  // option (naming it) and std::runtime_error when MuJoCo rejects the scene
  MujocoScene(const sim::Model& m, const sim::Heightfield* field, const MujocoSceneOptions& o = {});

  const mjModel* model() const { return mj_.get(); }
  const sim::Model& herd_model() const { return herd_; }
  const MujocoSceneOptions& options() const { return opt_; }
  // default joint angles (SPEC 1), Herd's joint order = MuJoCo's
  const std::vector<double>& default_angles() const { return q_default_; }
  // MuJoCo geom ids of the four feet (LF, RF, LH, RH) and of the terrain (-1 without terrain)
  const std::vector<int>& foot_geoms() const { return foot_geoms_; }
  int terrain_geom() const { return terrain_geom_; }
  // MuJoCo body id of each Herd body (the base is 1: 0 is MuJoCo's world)
  int mj_body(int herd_body) const { return herd_body + 1; }

  MjDataPtr make_data() const;
  // base at (x, y, z), level (identity quaternion), joints at the default angles, all at rest
  void reset(mjData* d, double x, double y, double z) const;
  // one physics step towards joint targets q_target (njnt; nullptr = the default angles): the DC
  // motor into qfrc_applied, then mj_step
  void step(mjData* d, const double* q_target = nullptr) const;
  // torques the DC motor applies at d's state towards q_target (njnt)
  void motor_torques(const mjData* d, const double* q_target, double* tau) const;

 private:
  sim::Model herd_;
  MujocoSceneOptions opt_;
  MjModelPtr mj_;
  std::vector<double> q_default_;
  std::vector<int> foot_geoms_;
  int terrain_geom_ = -1;
};

// contacts of the robot with the terrain in d, and the sum of their normal forces (N)
int robot_terrain_contacts(const MujocoScene& scene, const mjData* d, double* normal_force_sum = nullptr);

// ---- the runner: M independent envs (each its own mjData) on one mjModel ----

struct MujocoBenchOptions {
  int envs = 64;            // independent mjData
  int steps = 1000;         // timed physics steps per env
  int settle_steps = 200;   // untimed steps after the drop (1 s), so the robots stand when timed
  int threads = 1;          // 1 or more: each thread steps its own share of the envs
  double noise = 0.1;       // rad: targets = default + U(-noise, noise), redrawn every policy step
  int decimation = 4;       // physics steps per policy step (the target is held in between)
  double drop_height = 0.6; // m above the spawn point
  std::uint64_t seed = 1;
};

struct MujocoBenchResult {
  double seconds = 0.0;           // wall time of the timed steps
  long long env_steps = 0;        // envs x steps
  double steps_per_s = 0.0;       // env_steps / seconds
  double contacts_per_env = 0.0;  // mean robot-terrain contacts per env over the timed steps
  double base_z_mean = 0.0;       // mean base height above its spawn point at the end, m
};

// spawns (x, y, z of the surface) are cycled over the envs; empty = all at the window's centre on
// z = terrain height there (or 0 without terrain). Throws std::invalid_argument on a bad option.
MujocoBenchResult run_mujoco_bench(const MujocoScene& scene, const std::vector<terrain::Spawn>& spawns,
                                   const MujocoBenchOptions& o);

}  // namespace tools
