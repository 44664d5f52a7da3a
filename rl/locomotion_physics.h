// The physics behind the locomotion task: N envs of ANYmal D stepped by Herd's simulator.
//
// This is the one place that knows how envs are stepped. One step() call advances every env by one
// policy step (decimation physics steps through the DC motor, threads inside) and gathers what the
// task reads per env: base and joint state, joint torques, the largest base contact force, the
// thigh/shank bodies in contact, and the feet's touchdowns with the air time they ended. The API is
// the subset of sim::Engine (sim/engine.h) the task needs. LocomotionConfig::physics picks the
// stepper: the engine (SIMD lanes, the default) or the scalar float path per env (its reference).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "rl/locomotion.h"
#include "sim/heightfield.h"
#include "sim/model.h"

namespace rl {

struct PhysicsImpl;

class Physics {
 public:
  // every field handed to set_field must have resolution field_res; the envs are stepped on pool,
  // which must outlive the physics
  Physics(const sim::Model& m, const LocomotionConfig& c, int num_envs, base::ThreadPool& pool, double field_res);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  int num_envs() const;
  int nq() const;
  int nv() const;

  // ---- per-env set-up (between steps) ----
  void set_field(int e, const sim::Heightfield* hf);
  const sim::Heightfield* field(int e) const;
  // friction and added base mass (domain randomization); the motor gains come from the config
  void set_params(int e, float mu, float added_base_mass);
  // env e's friction and added base mass as set
  std::array<float, 2> params(int e) const;
  // q (nq) at zero velocity; clears the warm start, the feet's air time and the outputs of env e
  void reset(int e, const float* q);
  // overwrite the base's world linear velocity, keeping everything else (pushes)
  void set_base_velocity(int e, const std::array<float, 3>& lin_world);

  // ---- one policy step of every env: targets num_envs x 12 (row e = env e) ----
  void step(const float* targets);

  // ---- outputs of the last step (or of the last reset of that env) ----
  const float* q(int e) const;             // nq
  const float* v(int e) const;             // nv: base linear (world), base angular (base frame), joints
  const float* joint_torque(int e) const;  // 12: motor torques of the last physics step
  float base_force(int e) const;           // N: largest non-foot contact force on the base, over the substeps
  int collisions(int e) const;             // thigh/shank bodies with a contact force above the threshold
  int touchdowns(int e) const;             // feet that touched down during the step
  float touchdown_air(int e) const;        // s: the summed air time those touchdowns ended
  std::array<bool, 4> foot_contact(int e) const;  // LF, RF, LH, RH in contact at the last physics step

  // every env's physics state as a section blob (base/sections.h); load_state throws
  // std::runtime_error on a blob of another layout or size, or a non-finite value
  std::string save_state() const;
  void load_state(std::string_view blob);

 private:
  std::unique_ptr<PhysicsImpl> impl_;
};

}  // namespace rl
