// The physics behind the locomotion task: N envs of ANYmal D stepped by Herd's simulator.
//
// This is the one place that knows how envs are stepped. Today it loops the scalar float path per
// env (stage_kinematics -> detect_contacts -> step_given_contacts, sim/step.h); the batched SIMD
// engine (sim/engine.h) replaces the body of substep() and the storage here, nothing else.
// Per-thread scratch (StepWorkspace, CollisionWorkspace) is sized once; per-env State and Params.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "rl/locomotion.h"
#include "sim/heightfield.h"
#include "sim/model.h"

namespace rl {

// what the task needs from one physics step's contacts
struct ContactSummary {
  double base_force = 0.0;              // N: largest contact force on the base body
  std::array<bool, 4> foot_contact{};   // LF, RF, LH, RH: foot force above the threshold
  int collisions = 0;                   // thigh/shank bodies with a non-foot contact force above the threshold
};

struct PhysicsImpl;

class Physics {
 public:
  Physics(const sim::Model& m, const LocomotionConfig& c, int num_envs, int num_threads);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  struct EnvParams {
    float mu = 1.0f;
    float added_base_mass = 0.0f;
  };
  EnvParams& params(int e);
  // sizes the collision scratch for fields of this resolution (every field must have it)
  void prepare(double field_res);

  // base at (x, y, z) with yaw, joints at q_joint, zero velocity, no warm start; env e on field hf
  void reset(int e, double x, double y, double z, double yaw, const double* q_joint, const sim::Heightfield* hf);
  // one physics step of env e on thread t (t < num_threads) towards the joint targets
  ContactSummary substep(int t, int e, const double* target);

  const double* q(int e) const;             // nq (double copy of the float state)
  const double* v(int e) const;             // nv
  const double* joint_torque(int e) const;  // 12: the last step's motor torques
  const sim::Heightfield* field(int e) const;
  void add_base_velocity(int e, double dvx, double dvy);
  void set_base_velocity(int e, const std::array<double, 3>& v);
  void set_base_position(int e, const std::array<double, 3>& p);

  // appends every env's State and params; load reads them back from blob at `at` (advances it)
  void save(std::string& out) const;
  void load(const std::string& blob, size_t& at, const std::vector<const sim::Heightfield*>& fields);

 private:
  std::unique_ptr<PhysicsImpl> impl_;
};

}  // namespace rl
