// `herd play`: a trained policy on one fixed command (legged_gym's play.py): N envs side by side on
// the run's first terrain (or a chosen one) with the mean action, observation noise and pushes off;
// the tracking statistics of every simulated second, and env 0's states for an observer (a video).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "rl/locomotion.h"
#include "terrain/layout.h"

namespace rl {

// a fixed task: one signed command
class FixedCommandSource : public rl::TaskSource {
 public:
  FixedCommandSource(const std::array<double, 3>& cmd, terrain::TerrainKey key);
  int next_task(int) override { return 0; }
  rl::TaskInfo task_info(int task) const override;

 private:
  rl::TaskInfo info_;
};

// env 0 after one policy step
struct PlayFrame {
  int step = 0;           // 1 after the first policy step
  double t = 0.0;         // s
  std::vector<double> q;  // generalized position (nq)
  rl::StepTrace trace;    // command, base velocity (base frame), termination
};

// sees env 0 of a play (herd play --video renders it)
class PlayObserver {
 public:
  virtual ~PlayObserver() = default;
  // before the first step: the robot, the terrain field played on and the policy period (s)
  virtual void begin(const sim::Model& model, const sim::Heightfield& field, terrain::TerrainKey key,
                     double policy_dt) = 0;
  virtual void frame(const PlayFrame& f) = 0;
};

struct PlayOptions {
  std::array<double, 3> command{};  // vx, vy (m/s), wz (rad/s)
  int num_envs = 16;
  double seconds = 10.0;            // simulated
  int steps = 0;                    // policy steps; > 0 replaces seconds (a video's length)
  uint64_t seed = 1;                // spawns
  std::ostream* out = nullptr;      // the table, one row per second (nullptr: silent)
  // the ground (default: the run's first terrain type at its terrain level)
  std::optional<terrain::TerrainKey> terrain;
  PlayObserver* observer = nullptr;  // env 0 after every policy step (nullptr: none)
};

// means over the envs and policy steps of one simulated second (the last one may be shorter)
struct PlaySecond {
  double t = 0.0;                       // s, at its end
  double vx = 0.0, vy = 0.0, wz = 0.0;  // base velocity, base frame
  double err_vxy = 0.0, err_wz = 0.0;   // |command - velocity|
  double height = 0.0;                  // base above the ground, m
  long falls = 0;                       // terminations in the second (a count)
};

// plays checkpoint ckpt of the run in run_dir
std::vector<PlaySecond> play_run(const std::string& run_dir, const std::string& ckpt, const PlayOptions& o);

}  // namespace rl
