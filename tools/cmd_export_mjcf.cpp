// herd export-mjcf: write a robot (default: Herd's ANYmal D) as MuJoCo MJCF, for MuJoCo as a reference.
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/mjcf.h"
#include "robot/urdf.h"
#include "tools/command.h"

namespace {

struct ExportArgs {
  std::string urdf;
  std::vector<std::string> freeze;
  std::string out;
  std::string integrator = "Euler";
  double timestep = 0.005;
  bool no_contacts = false;
  bool no_limits = false;
  bool self_collision = false;
  bool floor = false;
};

void run(const ExportArgs& a) {
  for (const auto& j : a.freeze)
    if (j.empty()) throw std::runtime_error("--freeze: empty joint name");
  sim::Model m = robot::load_urdf(a.urdf.empty() ? robot::anymal_d_urdf_path() : a.urdf, a.freeze);
  robot::MjcfOptions o;
  o.timestep = a.timestep;
  o.integrator = robot::parse_mjcf_integrator(a.integrator);
  o.contacts = !a.no_contacts;
  o.joint_limits = !a.no_limits;
  o.self_collision = a.self_collision;
  o.floor = a.floor;
  std::string xml = robot::to_mjcf(m, o);
  if (a.out.empty() || a.out == "-") {
    std::fwrite(xml.data(), 1, xml.size(), stdout);
    return;
  }
  std::ofstream f(a.out, std::ios::binary);
  if (!f) throw std::runtime_error("--out: cannot open '" + a.out + "' for writing");
  f << xml;
  f.close();
  if (!f) throw std::runtime_error("--out: cannot write '" + a.out + "'");
}

const bool registered = tools::register_command(
    "export-mjcf", "write a robot (default: Herd's ANYmal D) as MuJoCo MJCF", [](CLI::App& sub) {
      auto a = std::make_shared<ExportArgs>();
      sub.add_option("--urdf", a->urdf, "robot description (default: Herd's ANYmal D)");
      sub.add_option("--freeze", a->freeze, "joints held at 0 and lumped, comma-separated")->delimiter(',');
      sub.add_option("--out", a->out, "output file (default: stdout)");
      sub.add_option("--integrator", a->integrator, "MuJoCo integrator: Euler | RK4")->capture_default_str();
      sub.add_option("--timestep", a->timestep, "MuJoCo timestep, s")->capture_default_str();
      sub.add_flag("--no-contacts", a->no_contacts, "disable contacts (<flag contact=\"disable\"/>)");
      sub.add_flag("--no-limits", a->no_limits, "disable joint limits (<flag limit=\"disable\"/>)");
      sub.add_flag("--self-collision", a->self_collision, "let the robot's geoms collide with each other");
      sub.add_flag("--floor", a->floor, "add a ground plane at z = 0");
      sub.callback([a] { run(*a); });
    });

}  // namespace
