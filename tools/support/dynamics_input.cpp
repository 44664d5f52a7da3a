// herd dynamics' input line (tools/support/dynamics_input.h).
#include "tools/support/dynamics_input.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "base/format.h"

namespace tools {

namespace {

constexpr double quat_norm_tolerance = 1e-6;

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

}  // namespace

std::optional<DynamicsInput> parse_dynamics_line(const std::string& text, int nq, int nv, long line) {
  if (text.find_first_not_of(" \t\r") == std::string::npos) return std::nullopt;
  nlohmann::json in;
  try {
    in = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax errors and number overflow
    fail(line, std::string("not valid JSON: ") + e.what());
  }
  if (!in.is_object()) fail(line, "expected a JSON object {\"q\":[...], \"v\":[...], \"tau\":[...]}");
  for (const auto& [key, value] : in.items())
    if (key != "q" && key != "v" && key != "tau") fail(line, "unknown field '" + key + "'");
  DynamicsInput d;
  d.q = read_vector(in, "q", nq, line);
  d.v = read_vector(in, "v", nv, line);
  d.tau = read_vector(in, "tau", nv, line);
  // base quaternion: unit within the tolerance, then normalized
  const double n = std::sqrt(d.q[3] * d.q[3] + d.q[4] * d.q[4] + d.q[5] * d.q[5] + d.q[6] * d.q[6]);
  if (!(std::abs(n - 1.0) <= quat_norm_tolerance))
    fail(line, "field 'q'[3:7] (base quaternion) has norm " + std::to_string(n) + ", expected 1 within 1e-6");
  for (int k = 3; k < 7; ++k) d.q[k] /= n;
  return d;
}

void check_dynamics_output(const std::vector<double>& x, const char* field, long line) {
  for (size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]))
      fail(line, std::string("'") + field + "'[" + std::to_string(i) + "] = " + base::num(x[i]) +
                     " is not finite: the input's velocities or torques are beyond what double precision holds");
}

}  // namespace tools
