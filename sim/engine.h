// The batched engine: N envs of one Model stepped in SIMD blocks (one lane = one env), one policy
// step per call (decimation physics steps of sim/step.h's stages, every stage over sim::Lane).
//
// Storage is AoSoA (sim/aosoa.h): ceil(N / W) blocks of State<Lane> / Params<Lane>; the last block
// is padded with copies of a resting env whose lanes are computed and never read. Blocks are split
// across a base::ThreadPool by its fixed partition, and no lane reads another lane, so env i's result
// does not depend on N, on its neighbours or on the thread count. Lane i of a block equals the scalar
// float path (sim::step<float>) on env i bit for bit.
//
// Per policy step and per env, the engine applies the joint targets through the DC motor
// (Params' kp, kd per env), runs decimation physics steps with contacts against the env's field, and
// gathers what a locomotion task reads: base and joint state, joint torques, contact forces per body,
// foot contact and air time, and the terrain heights under a yaw-aligned scan pattern. No heap
// allocation in step() after the first call.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/heightfield.h"
#include "sim/model.h"
#include "sim/state.h"
#include "sim/step.h"

namespace base {
class ThreadPool;
}

namespace sim {

struct EngineConfig {
  SimParams sim;                       // dt, solver, contact detection, gravity, motor limits
  int decimation = 4;                  // physics steps per step() call (policy dt = decimation dt)
  int threads = 1;                     // threads of the engine's own pool, without a given one (>= 1)
  double foot_contact_threshold = 1.0; // N: a foot is in contact when its sphere slots' force exceeds it
  bool contacts = true;                // false: no detection and no contact solve (benchmarks)
  bool profile = false;                // time every stage of step() (Engine::profile(); benchmarks)
  // scan pattern, points (x, y) in the base's yaw frame (m); empty: no scan
  std::vector<std::array<double, 2>> scan_points;
};

// throws std::invalid_argument naming the field and the value
void check_engine_config(const EngineConfig& c);

// wall time of step()'s stages summed over the thread parts (seconds), with EngineConfig::profile
// (steady clock, ~20 ns a mark, 8 marks per block physics step; read it as shares of the step)
struct EngineProfile {
  double actuation = 0.0;   // DC motor torques
  double kinematics = 0.0;  // added base mass, forward kinematics
  double contacts = 0.0;    // detection: sphere fast path, body cull, FCL for the near-ground body geoms
  double mass = 0.0;        // CRBA + LTDL factor
  double bias = 0.0;        // RNEA, v*
  double solve = 0.0;       // Jacobian, Delassus, PGS, velocity update, contact forces
  double integrate = 0.0;   // q <- q (+) dt v
  double outputs = 0.0;     // foot/body force outputs, air time, state copies, height scan
  long block_steps = 0;     // block physics steps timed (each = kLaneWidth env steps)
  long fcl_calls = 0;       // body geoms (of one lane each) handed to FCL
};

struct EngineImpl;

class Engine {
 public:
  // every field handed to set_field() must have resolution field_res (the collision scratch is
  // sized for it); the feet are the Model's sphere geoms in geom order (ANYmal D: LF, RF, LH, RH).
  // The blocks are stepped on pool (it must outlive the engine; c.threads is not used)
  Engine(const Model& m, const EngineConfig& c, int num_envs, double field_res, base::ThreadPool& pool);
  // as above on a pool of the engine's own with c.threads threads (tests, benchmarks)
  Engine(const Model& m, const EngineConfig& c, int num_envs, double field_res);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  int num_envs() const;
  int num_blocks() const;
  int num_feet() const;  // sphere geoms
  const Model& model() const;
  const EngineConfig& config() const;

  // ---- per-env set-up (between steps) ----
  void set_field(int e, const Heightfield* hf);       // the terrain env e stands on (not owned)
  void set_params(int e, const Params<float>& p);     // friction, added base mass, gains
  Params<float> params(int e) const;
  // q (nq), v (nv); clears the warm start, the foot air times and the outputs of env e
  void reset(int e, const float* q, const float* v);
  // overwrite the base velocity (world linear, base angular) keeping everything else (pushes)
  void set_base_velocity(int e, const std::array<float, 3>& lin_world, const std::array<float, 3>& ang_base);

  // ---- the step ----
  // targets: num_envs x njnt joint position targets (row e = env e), held over the decimation steps
  void step(const float* targets);

  // ---- outputs of the last step() (or of the last reset for that env) ----
  const float* q(int e) const;             // nq, after the last physics step
  const float* v(int e) const;             // nv
  const float* joint_torque(int e) const;  // njnt: motor torques of the last physics step
  // per body (nbody): the largest |force| over the decimation steps of the body's non-sphere slots
  // (base, thigh and shank boxes/cylinders), N
  const float* body_force_max(int e) const;
  // per foot (num_feet): |sum of the forces of the foot's sphere slots| at the last physics step, N
  const float* foot_force(int e) const;
  // per foot: in contact at the last physics step (force above the threshold)
  const std::uint8_t* foot_contact(int e) const;
  // per foot: seconds in the air so far (0 while in contact); touchdowns in the last step() and the
  // summed air time (s) those touchdowns ended (legged_gym's feet_air_time at physics rate)
  const float* foot_air_time(int e) const;
  const std::uint8_t* foot_touchdowns(int e) const;
  const float* foot_touchdown_air(int e) const;
  // terrain surface height (world z, m) under each scan point, at the base pose after the step
  const float* scan_heights(int e) const;
  // active contact slots at the last physics step
  int contacts(int e) const;

  // ---- resume ----
  // every env's State, Params and foot air-time state as a section blob (base/sections.h); load_state
  // reads it back or throws std::runtime_error naming the section (env) and field, engine unchanged
  std::string save_state() const;
  void load_state(std::string_view blob);

  // heap bytes of State + scratch per env (blocks / N)
  std::size_t bytes_per_env() const;

  // the stage times since construction or the last clear_profile() (zero unless config().profile)
  EngineProfile profile() const;
  void clear_profile();

 private:
  Engine(const Model& m, const EngineConfig& c, int num_envs, double field_res, base::ThreadPool* pool);
  std::unique_ptr<EngineImpl> impl_;
};

}  // namespace sim
