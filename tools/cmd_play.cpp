// herd play: run a trained policy on a fixed command and print tracking statistics per second of
// simulated time (legged_gym's play.py); --video records env 0 as an MP4 under <run>/videos/play/
// (IsaacLab's play.py --video). Observation noise and pushes are off.
//   herd play --load_run R [--checkpoint C] --command vx,vy,wz [--seconds 10] [--num_envs 16]
//             [--terrain T --level L] [--video [--video_length 200]]
#include <array>
#include <climits>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "rl/runner/play.h"
#include "rl/runner/run_folder.h"
#include "terrain/generators.h"
#include "tools/command.h"
#include "tools/video/video_recorder.h"

namespace {

struct Options {
  std::string load_run, experiment = "flat", logs = "logs", command, terrain;
  int checkpoint = -1, num_envs = 16, level = -1;
  double seconds = 10.0;
  uint64_t seed = 1;
  bool video = false;
  int video_length = 200;
  bool seconds_given = false, video_length_given = false;
};

// env 0 of the play into an MP4 under <run>/videos/play/ (IsaacLab's layout), one file per
// checkpoint, ground and command
class PlayVideo : public rl::PlayObserver {
 public:
  PlayVideo(const std::string& run_dir, const std::string& ckpt, const std::array<double, 3>& command)
      : dir_(std::filesystem::path(run_dir) / "videos" / "play"),
        stem_(std::filesystem::path(ckpt).stem().string()),
        run_(std::filesystem::path(run_dir).filename().string()),
        command_(command) {}
  void begin(const sim::Model& model, const sim::Heightfield& field, terrain::TerrainKey key, double dt) override {
    const char* ground = terrain::terrain_type_name(key.type);
    const std::string name = fmt::format("{}_{}_level{}_vx{:.2f}_vy{:.2f}_wz{:.2f}.mp4", stem_, ground, key.level,
                                         command_[0], command_[1], command_[2]);
    const std::string title = fmt::format("{} / {}  |  {} level {}", run_, stem_, ground, key.level);
    rec_ = std::make_unique<tools::VideoRecorder>(model, field, (dir_ / name).string(), 1.0 / dt,
                                                  tools::RenderOptions{}, title);
  }
  void frame(const rl::PlayFrame& f) override {
    tools::RenderFrame r;
    r.q = f.q.data();
    r.command = f.trace.command;
    r.lin_vel_world = tools::rotate_to_world(f.q.data() + 3, f.trace.lin_vel_b);
    r.wz = f.trace.ang_vel_b[2];
    r.t = f.t;
    rec_->add(r);
  }
  tools::VideoRecorder* recorder() { return rec_.get(); }

 private:
  std::filesystem::path dir_;
  std::string stem_, run_;
  std::array<double, 3> command_;
  std::unique_ptr<tools::VideoRecorder> rec_;
};

std::array<double, 3> parse_command(const std::string& text) {
  std::array<double, 3> c{};
  std::stringstream ss(text);
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    if (i >= 3) throw std::invalid_argument("--command '" + text + "': expected vx,vy,wz (three numbers)");
    try {
      size_t used = 0;
      c[i] = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(c[i])) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::invalid_argument("--command '" + text + "': '" + item + "' is not a number");
    }
    ++i;
  }
  if (i != 3) throw std::invalid_argument("--command '" + text + "': expected vx,vy,wz (three numbers)");
  return c;
}

void run(const Options& o) {
  rl::PlayOptions po;
  po.command = parse_command(o.command);
  if (o.num_envs < 1) throw std::invalid_argument("--num_envs must be >= 1");
  if (!(o.seconds > 0) || o.seconds > 1e6) throw std::invalid_argument("--seconds " + fmt::format("{}", o.seconds) + " must be in (0, 1e6]");
  if (o.level != -1 && o.terrain.empty()) throw std::invalid_argument("--level " + std::to_string(o.level) + " needs --terrain");
  if (!o.terrain.empty()) po.terrain = terrain::normalize({terrain::parse_terrain_type(o.terrain), std::max(o.level, 0)});
  if (o.video_length_given && !o.video) throw std::invalid_argument("--video_length needs --video");
  if (o.video && o.seconds_given)
    throw std::invalid_argument("--seconds and --video both set the length: with --video give --video_length (policy steps)");
  po.num_envs = o.num_envs;
  po.seconds = o.seconds;
  po.seed = o.seed;
  po.out = &std::cout;
  const std::string dir = rl::find_run(o.logs, o.experiment, o.load_run);
  const std::string ckpt = rl::find_checkpoint(dir, o.checkpoint);
  std::unique_ptr<PlayVideo> video;
  if (o.video) {
    video = std::make_unique<PlayVideo>(dir, ckpt, po.command);
    po.observer = video.get();
    po.steps = o.video_length;
  }
  rl::play_run(dir, ckpt, po);
  if (video) {
    tools::VideoRecorder& rec = *video->recorder();
    rec.finish();
    std::cout << "video: " << rec.path() << " (" << rec.frames() << " frames, " << rec.encoder() << ")\n";
  }
}

const bool registered = tools::register_command("play", "run a trained policy on a fixed command, tracking statistics per second", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/ (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt (default: the newest)")->check(CLI::Range(0, INT_MAX));
  sub.add_option("--command", o->command, "vx,vy,wz: the velocity command (m/s, m/s, rad/s)")->required();
  sub.add_option("--experiment", o->experiment, "experiment folder under the logs")->capture_default_str();
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.add_option("--seconds", o->seconds, "simulated seconds")->capture_default_str();
  sub.add_option("--num_envs", o->num_envs, "envs run side by side (statistics are their means)")
      ->capture_default_str()
      ->check(CLI::Range(1, INT_MAX));
  sub.add_option("--seed", o->seed, "seed of spawns")->capture_default_str();
  sub.add_option("--terrain", o->terrain, "flat | stairs_up | stairs_down | slope_up | slope_down | rough (default: the run's)");
  sub.add_option("--level", o->level, "terrain level 0..3 with --terrain (default 0)")->check(CLI::Range(0, 3));
  sub.add_flag("--video", o->video, "record env 0 as an MP4 in <run>/videos/play/ (MuJoCo's renderer on the CPU, ffmpeg)");
  sub.add_option("--video_length", o->video_length, "with --video: policy steps recorded, the play's length")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  sub.callback([o, &sub] {
    Options opt = *o;
    opt.seconds_given = sub.count("--seconds") > 0;
    opt.video_length_given = sub.count("--video_length") > 0;
    run(opt);
  });
});

}  // namespace
