// herd rollout: N robots dropped at the stand pose on one terrain, stepped by Herd's physics step
// (rl/runner/rollout.h, the code path training uses), one JSON line of aggregates per policy step;
// --video records one of them as an MP4 (videos/rollout/ unless --video_dir).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/memory.h"
#include "rl/runner/rollout.h"
#include "robot/anymal_d.h"
#include "terrain/layout.h"
#include "terrain/generators.h"
#include "tools/command.h"
#include "tools/video/video_recorder.h"

namespace {

struct Options {
  std::string terrain;
  int level = 0;
  int envs = 16;
  double seconds = 1.0;
  std::string action = "zero";
  std::uint64_t seed = 1;
  int env = -1;
  std::vector<std::string> overrides;
  bool video = false;
  int video_length = 200;
  std::string video_dir = "videos/rollout";
  bool seconds_given = false, video_length_given = false, video_dir_given = false;
};

void run(const Options& o) {
  rl::RolloutConfig c;
  for (const std::string& kv : o.overrides) rl::apply_override(c, kv);
  rl::RolloutRun r;
  r.key = terrain::normalize({terrain::parse_terrain_type(o.terrain), o.level});
  r.envs = o.envs;
  r.seconds = o.seconds;
  r.action = rl::parse_rollout_action(o.action);
  r.seed = o.seed;
  if (o.envs < 1) throw std::invalid_argument("--envs " + std::to_string(o.envs) + " must be >= 1");
  if (!(o.seconds > 0.0) || o.seconds > 1e6)
    throw std::invalid_argument("--seconds " + std::to_string(o.seconds) + " must be in (0, 1e6]");
  if (o.env < -1 || o.env >= o.envs)
    throw std::invalid_argument("--env " + std::to_string(o.env) + " is not in [0, " + std::to_string(o.envs) + ")");
  if ((o.video_length_given || o.video_dir_given) && !o.video)
    throw std::invalid_argument(std::string(o.video_length_given ? "--video_length" : "--video_dir") + " needs --video");
  if (o.video && o.seconds_given)
    throw std::invalid_argument("--seconds and --video both set the length: with --video give --video_length (policy steps)");
  if (o.video) {
    if (o.video_length < 1) throw std::invalid_argument("--video_length " + std::to_string(o.video_length) + " must be >= 1");
    r.seconds = o.video_length * c.decimation * c.sim.dt;
  }
  const sim::Model m = robot::load_anymal_d();
  // --envs against the memory this process may still take, before the envs are allocated
  if (const std::optional<double> avail = base::available_memory()) {
    const double need = rl::RolloutEnvs::bytes_per_env(m, c) * o.envs;
    if (need > *avail)
      throw std::invalid_argument(fmt::format("--envs {}: needs about {} MB, more than the {} MB available (MemAvailable, ulimit -v)",
                                              o.envs, std::llround(need / 1e6), std::llround(*avail / 1e6)));
  }
  const terrain::TerrainSet set(terrain::LayoutParams{}, {r.key}, o.seed);
  std::unique_ptr<tools::VideoRecorder> video;
  const int video_env = o.env >= 0 ? o.env : 0;
  if (o.video) {
    const char* ground = terrain::terrain_type_name(r.key.type);
    const std::string name = std::string(ground) + "_level" + std::to_string(r.key.level) + "_" + o.action + "_seed" +
                             std::to_string(o.seed) + "_env" + std::to_string(video_env) + ".mp4";
    const std::string title = "herd rollout  |  " + std::string(ground) + " level " + std::to_string(r.key.level) +
                              "  |  " + o.action + " actions, env " + std::to_string(video_env);
    video = std::make_unique<tools::VideoRecorder>(m, set.field(r.key), (std::filesystem::path(o.video_dir) / name).string(),
                                                   1.0 / (c.decimation * c.sim.dt), tools::RenderOptions{}, title);
  }
  rl::run_rollout(m, c, set, r, [&](const rl::StepStats& s, const rl::RolloutEnvs& envs) {
    if (video) {
      const sim::State<float>& st = envs.state(video_env);
      const std::vector<double> q(st.q.begin(), st.q.end());
      tools::RenderFrame f;
      f.q = q.data();
      f.lin_vel_world = {st.v[0], st.v[1], st.v[2]};
      f.wz = st.v[5];
      f.t = s.t;
      video->add(f);
    }
    nlohmann::json j;
    j["t"] = s.t;
    j["base_z_mean"] = s.base_z_mean;
    j["base_z_min"] = s.base_z_min;
    j["contacts_mean"] = s.contacts_mean;
    j["normal_force_mean"] = s.normal_force_mean;
    j["max_penetration"] = s.max_penetration;
    j["max_foot_penetration"] = s.max_foot_penetration;
    j["nan_count"] = s.nan_count;
    j["fallen"] = s.fallen;
    j["fallen_ever"] = s.fallen_ever;
    if (o.env >= 0) {
      const auto& q = envs.state(o.env).q;
      j["env"] = o.env;
      j["base_pos"] = {q[0], q[1], q[2]};
      j["base_quat"] = {q[3], q[4], q[5], q[6]};
    }
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  });
  if (video) {
    video->finish();
    std::fprintf(stderr, "video: %s (%d frames, %s)\n", video->path().c_str(), video->frames(), video->encoder().c_str());
  }
}

const bool registered = tools::register_command(
    "rollout",
    "step N robots from the stand pose with Herd's physics; one JSON line of aggregates per policy step",
    [](CLI::App& sub) {
      auto o = std::make_shared<Options>();
      sub.add_option("--terrain", o->terrain, "flat | stairs_up | stairs_down | slope_up | slope_down | rough")
          ->required();
      sub.add_option("--level", o->level, "terrain level 0..3 (default 0)");
      sub.add_option("--envs", o->envs, "number of robots (default 16)");
      sub.add_option("--seconds", o->seconds, "simulated time, s (default 1)");
      sub.add_option("--action", o->action, "zero (hold the default pose) | random (uniform in [-1, 1])");
      sub.add_option("--seed", o->seed, "seed of the terrain, the spawns and the actions (default 1)");
      sub.add_option("--env", o->env, "also print this env's base position and quaternion");
      sub.add_option("overrides", o->overrides,
                     "key=value settings: dt, solver.iterations, solver.erp, solver.slop, contact.margin, "
                     "contact.body_slots, contact.sphere_contacts, gravity.x|y|z, motor.saturation|effort|vmax, kp, kd, mu, "
                     "added_base_mass, decimation, action_scale, spawn_height, fall_height, fall_tilt");
      sub.add_flag("--video", o->video, "record env --env (default 0) as an MP4 (MuJoCo's renderer on the CPU, ffmpeg)");
      sub.add_option("--video_length", o->video_length, "with --video: policy steps recorded, the rollout's length (default 200)");
      sub.add_option("--video_dir", o->video_dir, "with --video: the folder of the MP4 (default videos/rollout)");
      sub.callback([o, &sub] {
        Options opt = *o;
        opt.seconds_given = sub.count("--seconds") > 0;
        opt.video_length_given = sub.count("--video_length") > 0;
        opt.video_dir_given = sub.count("--video_dir") > 0;
        run(opt);
      });
    });

}  // namespace
