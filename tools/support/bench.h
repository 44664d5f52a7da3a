// `herd bench`: Herd's batched engine (sim::Engine) and MuJoCo 2.2.2 measured in one process on the
// same workload, interleaved repetition by repetition, medians reported.
//
// The workload of one scene (make_bench_workload), shared by both engines:
// - the field: the training layout's field of the scene (terrain/layout.h: flat; rough level 3;
//   stairs_up level 2; no_contacts = flat with contact detection and solve switched off), and for
//   MuJoCo the same vertices as an hfield (tools/support/mujoco_scene.h) in a window over the spawns;
// - K prototype robots (K = min(envs, prototypes), 64 by default) dropped from 0.6 m above the highest
//   ground under their footprint at K spawns (flat: the origin; rough: uniform in 16 m x 16 m as in
//   training; stairs: uniform in 6 m x 6 m, the 3 m platform and the first five steps), level, at the
//   default joint angles, at rest; each engine settles its own K prototypes for settle_steps physics
//   steps (1 s) towards the default angles, then env e of N starts as prototype e % K (MuJoCo:
//   mj_copyData; Herd: Engine::reset with the prototype's q and v);
// - targets = default angles + U(-noise, noise) per joint and env, redrawn every `decimation` physics
//   steps (SPEC's stand pose plus noise), drawn once into a table of `patterns` draws per env that
//   both engines read (no random numbers inside the timed loops);
// - the same dt (0.005), gains (kp 80, kd 2), DC motor (sim::dc_motor_torque), friction (1).
//
// A cell (scene, envs N, threads T) runs `repeats` repetitions of each engine, alternating
// Herd/MuJoCo (fewer when an engine's repetitions sum past cell_budget: at least one); a repetition
// steps every env the same number of physics steps. That number is
// --steps when given, else it comes from a calibration run (one physics step per env for MuJoCo,
// one Engine::step for Herd; not part of the results) so that a repetition lasts about cell_seconds,
// and it is at least 1: MuJoCo at 16384 envs thus runs one step per env per repetition (~1-2 s).
// MuJoCo steps N independent mjData with T std::threads over a fixed partition (MuJoCo 2.2.2 has no
// batch API); Herd's physics runs as Engine::step calls of `decimation` (4) physics steps without
// the height scan (Herd's counts are multiples of 4), its blocks split over its own base::ThreadPool
// of T threads.
// Reported per cell and engine: median steps/s by wall clock and by process CPU time, min and max,
// contacts per env (robot-terrain contacts: MuJoCo's d->contact, Herd's active slots, at the end of
// each repetition, averaged), the mean base height above the ground under it. The ratio per core is
// (Herd steps/s / T) / (MuJoCo steps/s / T) of the wall-clock medians; the CPU-time ratio beside it.
// The policy step (Herd only): Engine with decimation 4, the 275-point height scan and zero actions.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/heightfield.h"
#include "sim/model.h"
#include "terrain/layout.h"
#include "tools/support/mujoco_scene.h"

namespace tools {

enum class BenchScene { Flat, Rough, Stairs, NoContacts };
// flat, rough, stairs, no_contacts
const std::vector<BenchScene>& all_bench_scenes();
const char* bench_scene_name(BenchScene s);
// inverse of bench_scene_name; throws std::invalid_argument naming the value and the valid names
BenchScene parse_bench_scene(const std::string& name);

struct BenchOptions {
  std::vector<BenchScene> scenes = all_bench_scenes();
  std::vector<int> envs = {1, 64, 1024, 4096, 16384};
  std::vector<int> threads = {1, 2};
  int repeats = 5;             // timed repetitions per engine and cell (medians reported)
  double cell_seconds = 0.3;   // aimed wall time of one repetition, s (when steps == 0)
  double cell_budget = 15.0;   // s: an engine stops repeating in a cell once its repetitions sum
                               // past this (at least one repetition)
  int steps = 0;               // physics steps per env per repetition; 0: from cell_seconds
  int max_steps = 20000;       // cap of the calibrated steps per env per repetition
  int settle_steps = 200;      // untimed physics steps of the prototypes after the drop (1 s)
  int prototypes = 64;         // distinct settled robots (K)
  int patterns = 8;            // target draws per env in the shared table
  double noise = 0.1;          // rad, target noise half width
  int decimation = 4;          // physics steps a target is held (and the policy step's decimation)
  std::vector<int> policy_envs = {4096, 16384};  // Herd's policy step at these N (empty: none)
  std::uint64_t seed = 1;      // fields, spawns and the target table
  bool profile = false;        // also one profiled repetition of Herd per scene (largest N, 1 thread)
};

// the defaults above (the full run) and --quick: envs {1, 64, 4096}, 3 repetitions of ~0.1 s within
// 1.5 s per engine and cell, 16 prototypes, policy step at 4096 envs
BenchOptions full_bench_options();
BenchOptions quick_bench_options();
// throws std::invalid_argument naming the field (as its CLI flag) and the value
void check_bench_options(const BenchOptions& o);

// one scene's shared workload (see the top of this file)
struct BenchWorkload {
  BenchScene scene = BenchScene::Flat;
  terrain::TerrainKey key;
  bool contacts = true;
  sim::Heightfield field;
  double window_half = 10.0;                // MuJoCo hfield window around the origin, m (every scene)
  std::vector<terrain::Spawn> spawns;       // K prototypes: x, y and the footprint ground z
  double drop_height = 0.6;                 // m above spawns[k].z
  std::vector<double> default_angles;       // njnt
  int njnt = 0;
  int max_envs = 0;
  int patterns = 0;
  int decimation = 4;
  std::vector<float> targets_f;             // patterns x max_envs x njnt
  std::vector<double> targets_d;            // the same values as double
  // targets of all envs for the round (physics step / decimation): max_envs x njnt
  const float* targets_float(long long round) const;
  const double* targets_double(long long round) const;
};

BenchWorkload make_bench_workload(const sim::Model& m, BenchScene scene, const BenchOptions& o, int max_envs);

// one timed repetition
struct BenchTiming {
  double wall_s = 0.0;
  double cpu_s = 0.0;        // process CPU time (all threads)
  long long env_steps = 0;   // envs x physics steps (policy: envs x policy steps)
};

// wall and process CPU clocks
double wall_seconds();
double cpu_seconds();

// one engine's measurements of one cell
struct BenchCell {
  std::string engine;        // "herd" | "mujoco"
  BenchScene scene = BenchScene::Flat;
  int envs = 0, threads = 0;
  int steps_per_env = 0;     // physics steps per env per repetition
  std::vector<BenchTiming> reps;
  double contacts_per_env = 0.0;
  double base_z_mean = 0.0;  // base height above the ground under it at the last repetition, m
  long long warnings = 0;    // MuJoCo's warnings over the cell (0 for Herd)
  double steps_per_s() const;      // median over reps of env_steps / wall_s
  double steps_per_cpu_s() const;  // median of env_steps / cpu_s
  double steps_per_s_min() const;
  double steps_per_s_max() const;
};

struct BenchRatio {
  BenchScene scene = BenchScene::Flat;
  int envs = 0, threads = 0;
  double herd_over_mujoco_per_core = 0.0;  // (herd / threads) / (mujoco / threads), wall-clock medians
  double herd_over_mujoco_cpu = 0.0;       // herd / mujoco steps per CPU second
};
// one ratio per (scene, envs, threads) that has both engines, in the order of the herd cells
std::vector<BenchRatio> bench_ratios(const std::vector<BenchCell>& cells);

struct BenchPolicyCell {
  BenchScene scene = BenchScene::Flat;
  int envs = 0, threads = 0;
  int steps_per_env = 0;     // policy steps per env per repetition
  std::vector<BenchTiming> reps;
  double env_steps_per_s() const;      // policy env steps per wall second (median)
  double env_steps_per_cpu_s() const;
};

// where Herd's physics time goes: sim::EngineProfile of one repetition (an engine of its own with
// EngineConfig::profile, so the timed cells carry no timer overhead)
struct BenchProfileCell {
  BenchScene scene = BenchScene::Flat;
  int envs = 0, threads = 1;
  long long env_steps = 0;                      // physics env steps profiled
  std::vector<std::pair<std::string, double>> stages;  // stage name, seconds (summed over threads)
  long fcl_calls = 0;                           // body geoms handed to FCL
};

struct BenchReport {
  BenchOptions options;
  bool quick = false;
  std::vector<BenchCell> cells;
  std::vector<BenchRatio> ratios;
  std::vector<BenchPolicyCell> policy;
  std::vector<BenchProfileCell> profile;
  std::size_t herd_bytes_per_env = 0;    // sim::Engine::bytes_per_env (State + scratch)
  int herd_bytes_envs = 0;               // ... of the engine with this many envs
  bool herd_bytes_policy = false;        // ... the policy-step engine (decimation 4, scan)
  std::size_t mujoco_bytes_per_env = 0;  // sizeof(mjData) + its buffer + its stack
  int lanes = 0;                         // sim::kLaneWidth
  double seconds = 0.0;                  // the whole run, wall clock
};

// ---- MuJoCo's side (bench.cpp; Herd's side is local to bench_herd.cpp) ----

// the scene of a workload: its field as an hfield in window_half, contacts on or off, defaults
// otherwise (dt 0.005, kp 80, kd 2, mu 1)
MujocoScene make_bench_mujoco_scene(const sim::Model& m, const BenchWorkload& w);

// a copy of the scene's mjModel whose mjData fits many envs in memory: njmax 100 (a standing ANYmal D
// uses at most 68 constraint rows), nconmax 50 (17), nstack 20000 mjtNums (1600) instead of MuJoCo
// 2.2.2's sizes for this model (500, 100, 1343800: 14 MB per mjData, 230 GB for 16384 envs). Only
// capacities change; an overflow is a MuJoCo warning, counted per cell (BenchCell::warnings).
MjModelPtr make_bench_mj_model(const MujocoScene& scene);
// one physics step of d on the bench model: Herd's DC motor towards q_target (njnt) into
// qfrc_applied (MujocoScene::motor_torques), then mj_step
void bench_mj_step(const MujocoScene& scene, const mjModel* model, mjData* d, const double* q_target);
// the K prototypes dropped at w.spawns and settled for settle_steps towards the default angles
std::vector<MjDataPtr> settle_mujoco_prototypes(const MujocoScene& scene, const mjModel* model,
                                                const BenchWorkload& w, int settle_steps);
// heap bytes of one env: sizeof(mjData) + its main buffer + its stack
std::size_t mujoco_bytes_per_env(const mjData* d);

// mjData for up to `size` envs, allocated once per run (mj_makeData costs ~1 ms per env here, mostly
// page faults) and shared by every scene: the bench models of all scenes differ only in hfield
// heights and the contact flag (every scene has the same hfield window), so their mjData layouts are
// the same; check() proves it by comparing every size field of mjModel (nq .. nbuffer)
class MujocoPool {
 public:
  MujocoPool(const mjModel* model, int size);
  int size() const { return int(data_.size()); }
  mjData* data(int e) const { return data_[e].get(); }
  // throws std::logic_error when model's sizes differ from those the pool was allocated for
  void check(const mjModel* model) const;

 private:
  std::vector<int> sizes_;
  std::vector<MjDataPtr> data_;
};

// the first N mjData of the pool on the bench model, env e reset to prototype e % K (qpos, qvel and
// the solver's warm start copied), stepped towards the workload's targets
class MujocoBenchEnvs {
 public:
  MujocoBenchEnvs(const MujocoScene& scene, const mjModel* model, const BenchWorkload& w,
                  const std::vector<MjDataPtr>& prototypes, const MujocoPool& pool, int envs);
  int size() const { return n_; }
  // `steps` physics steps of every env, T threads each stepping its fixed share of the envs
  BenchTiming run(int steps, int threads);
  double contacts_per_env() const;  // robot-terrain contacts now, mean over the envs
  double base_z_mean() const;       // base height above the ground under it, mean over the envs
  long long warnings() const;       // MuJoCo warnings (contact/constraint/stack full, bad qacc) so far
  const mjData* data(int e) const { return pool_.data(e); }

 private:
  const MujocoScene& scene_;
  const mjModel* model_;
  const BenchWorkload& w_;
  const MujocoPool& pool_;
  int n_ = 0;
  long long step_ = 0;  // physics steps so far (the target round is step_ / decimation)
};

// median of xs (the mean of the two middle values for an even count); 0 for none
double median(std::vector<double> xs);

// the whole benchmark; progress (may be empty) gets one line per measured cell
BenchReport run_bench(const sim::Model& m, const BenchOptions& o, bool quick,
                      const std::function<void(const std::string&)>& progress);

// `results` {engine, scene, envs, threads, steps_per_s, contacts_per_env, ...}, `ratios` {scene, envs,
// threads, herd_over_mujoco_per_core, ...}, `policy_steps`, `memory`, `options`
nlohmann::json bench_json(const BenchReport& r);
// the printed tables
std::string bench_table(const BenchReport& r);

}  // namespace tools
