// herd dynamics: forward dynamics (and optionally the mass matrix) of a robot for JSON lines on stdin,
// so that other programs (MuJoCo scripts, notebooks) can check Herd's dynamics.
//   in:  {"q":[nq], "v":[nv], "tau":[nv]}      one object per line; empty lines are skipped
//   out: {"qacc":[nv]}  (+ "M":[nv*nv] row-major with --mass-matrix), one line per input line
// Coordinates are MuJoCo's (sim/model.h). The base quaternion q[3:7] must have unit norm within
// 1e-6 and is then normalized; further from unit it is an error. Any error stops the run with the
// line number and the field. JSON has no NaN or Infinity literals and a number beyond double range
// (1e999) is a parse error naming the literal; non-finite values are checked once more anyway.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "sim/dynamics.h"
#include "tools/command.h"

namespace {

constexpr double quat_norm_tolerance = 1e-6;

struct DynamicsArgs {
  std::string urdf;
  std::vector<std::string> freeze;
  bool mass_matrix = false;
};

[[noreturn]] void fail(long line, const std::string& what) {
  throw std::runtime_error("stdin line " + std::to_string(line) + ": " + what);
}

// field `key` of `obj`: an array of n finite numbers
std::vector<double> read_vector(const nlohmann::json& obj, const char* key, int n, long line) {
  auto it = obj.find(key);
  if (it == obj.end()) fail(line, std::string("missing field '") + key + "'");
  if (!it->is_array()) fail(line, std::string("field '") + key + "' is not an array");
  if (it->size() != static_cast<size_t>(n))
    fail(line, std::string("field '") + key + "' has " + std::to_string(it->size()) + " values, expected " +
                   std::to_string(n));
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    const auto& e = (*it)[i];
    std::string where = std::string("field '") + key + "'[" + std::to_string(i) + "]";
    if (!e.is_number()) fail(line, where + " is not a number: " + e.dump());
    x[i] = e.get<double>();
    if (!std::isfinite(x[i])) fail(line, where + " is not finite: " + e.dump());
  }
  return x;
}

void run(const DynamicsArgs& a) {
  for (const auto& j : a.freeze)
    if (j.empty()) throw std::runtime_error("--freeze: empty joint name");
  sim::Model m = robot::load_urdf(a.urdf.empty() ? robot::anymal_d_urdf_path() : a.urdf, a.freeze);
  std::string text;
  long line = 0;
  while (std::getline(std::cin, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json in;
    try {
      in = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // syntax errors and number overflow
      fail(line, std::string("not valid JSON: ") + e.what());
    }
    if (!in.is_object()) fail(line, "expected a JSON object {\"q\":[...], \"v\":[...], \"tau\":[...]}");
    for (const auto& [key, value] : in.items())
      if (key != "q" && key != "v" && key != "tau") fail(line, "unknown field '" + key + "'");
    std::vector<double> q = read_vector(in, "q", m.nq, line);
    std::vector<double> v = read_vector(in, "v", m.nv, line);
    std::vector<double> tau = read_vector(in, "tau", m.nv, line);
    // base quaternion: unit within the tolerance, then normalized
    double n = std::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
    if (!(std::abs(n - 1.0) <= quat_norm_tolerance))
      fail(line, "field 'q'[3:7] (base quaternion) has norm " + std::to_string(n) + ", expected 1 within 1e-6");
    for (int k = 3; k < 7; ++k) q[k] /= n;

    nlohmann::json out;
    out["qacc"] = sim::forward_dynamics(m, q, v, tau);
    if (a.mass_matrix) out["M"] = sim::mass_matrix(m, q);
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
