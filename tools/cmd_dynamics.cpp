// herd dynamics: forward dynamics (and optionally the mass matrix) of a robot for JSON lines on stdin,
// so that other programs (MuJoCo scripts, notebooks) can check Herd's dynamics.
//   in:  {"q":[nq], "v":[nv], "tau":[nv]}      one object per line; empty lines are skipped
//   out: {"qacc":[nv]}  (+ "M":[nv*nv] row-major with --mass-matrix), one line per input line
// Coordinates are MuJoCo's (sim/model.h). The base quaternion q[3:7] must have unit norm within
// 1e-6 and is then normalized; further from unit it is an error. Any error stops the run with the
// line number and the field. JSON has no NaN or Infinity literals and a number beyond double range
// (1e999) is a parse error naming the literal; non-finite values are checked once more anyway, and an
// output that is not finite (v = 1e300 overflows the Coriolis terms) is an error naming the line.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "sim/dynamics.h"
#include "tools/command.h"
#include "tools/support/dynamics_input.h"

namespace {

struct DynamicsArgs {
  std::string urdf;
  std::vector<std::string> freeze;
  bool mass_matrix = false;
};

void run(const DynamicsArgs& a) {
  for (const auto& j : a.freeze)
    if (j.empty()) throw std::runtime_error("--freeze: empty joint name");
  sim::Model m = robot::load_urdf(a.urdf.empty() ? robot::anymal_d_urdf_path() : a.urdf, a.freeze);
  std::string text;
  long line = 0;
  while (std::getline(std::cin, text)) {
    ++line;
    const std::optional<tools::DynamicsInput> in = tools::parse_dynamics_line(text, m.nq, m.nv, line);
    if (!in) continue;
    nlohmann::json out;
    const std::vector<double> qacc = sim::forward_dynamics(m, in->q, in->v, in->tau);
    tools::check_dynamics_output(qacc, "qacc", line);
    out["qacc"] = qacc;
    if (a.mass_matrix) {
      const std::vector<double> M = sim::mass_matrix(m, in->q);
      tools::check_dynamics_output(M, "M", line);
      out["M"] = M;
    }
    std::string s = out.dump() + "\n";
    std::fwrite(s.data(), 1, s.size(), stdout);
    std::fflush(stdout);
  }
}

const bool registered = tools::register_command(
    "dynamics", "forward dynamics (qacc, optionally M) of JSON lines {\"q\",\"v\",\"tau\"} read on stdin",
    [](CLI::App& sub) {
      auto a = std::make_shared<DynamicsArgs>();
      sub.add_option("--urdf", a->urdf, "robot description (default: Herd's ANYmal D)");
      sub.add_option("--freeze", a->freeze, "joints held at 0 and lumped, comma-separated")->delimiter(',');
      sub.add_flag("--mass-matrix", a->mass_matrix, "add \"M\": the nv x nv mass matrix, row-major");
      sub.callback([a] { run(*a); });
    });

}  // namespace
