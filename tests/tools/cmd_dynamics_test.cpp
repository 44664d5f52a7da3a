// herd dynamics, run as a process: JSON lines in, qacc (and M) out; bad lines name line and field.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "sim/dynamics.h"

namespace {

struct Result {
  int status = -1;     // exit code
  std::string output;  // stdout and stderr together
};

// runs `herd <args>` with `input` on stdin
Result herd(const std::string& args, const std::string& input) {
  const char* bin = std::getenv("HERD_BIN");
  if (!bin) throw std::runtime_error("HERD_BIN is not set (run through ctest)");
  char path[] = "/tmp/herd_dynamics_in_XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file");
  if (write(fd, input.data(), input.size()) != static_cast<ssize_t>(input.size())) {
    close(fd);
    throw std::runtime_error("cannot write the temporary file");
  }
  close(fd);
  std::string cmd = std::string("'") + bin + "' " + args + " < " + path + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  int st = pclose(p);
  std::remove(path);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

struct Line {
  std::vector<double> q, v, tau;
  std::string json() const { return nlohmann::json{{"q", q}, {"v", v}, {"tau", tau}}.dump(); }
};

Line random_line(const sim::Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Line l;
  l.q.resize(m.nq);
  for (double& x : l.q) x = u(rng);
  double n = std::sqrt(l.q[3] * l.q[3] + l.q[4] * l.q[4] + l.q[5] * l.q[5] + l.q[6] * l.q[6]);
  for (int k = 3; k < 7; ++k) l.q[k] /= n;
  l.v.resize(m.nv);
  for (double& x : l.v) x = u(rng);
  l.tau.resize(m.nv);
  for (double& x : l.tau) x = 10.0 * u(rng);
  return l;
}

double rel_error(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0, r = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    d += (a[i] - b[i]) * (a[i] - b[i]);
    r += b[i] * b[i];
  }
  return std::sqrt(d / r);
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

}  // namespace

// good lines (with empty lines between) give the library's qacc and M, one output line each
TEST(CmdDynamics, MatchesTheLibrary) {
  sim::Model m = robot::load_anymal_d();
  std::mt19937_64 rng(7);
  Line a = random_line(m, rng), b = random_line(m, rng);
  Result r = herd("dynamics --mass-matrix", a.json() + "\n\n  \n" + b.json() + "\n");
  ASSERT_EQ(r.status, 0) << r.output;
  auto out = lines_of(r.output);
  ASSERT_EQ(out.size(), 2u) << r.output;
  int k = 0;
  for (const Line* l : {&a, &b}) {
    auto j = nlohmann::json::parse(out[k++]);
    std::vector<double> qacc = j.at("qacc").get<std::vector<double>>();
    std::vector<double> M = j.at("M").get<std::vector<double>>();
    ASSERT_EQ(qacc.size(), static_cast<size_t>(m.nv));
    ASSERT_EQ(M.size(), static_cast<size_t>(m.nv * m.nv));
    // the CLI renormalizes the (already unit) quaternion: equal to rounding
    EXPECT_LE(rel_error(qacc, sim::forward_dynamics(m, l->q, l->v, l->tau)), 1e-13);
    EXPECT_LE(rel_error(M, sim::mass_matrix(m, l->q)), 1e-13);
  }
  // without --mass-matrix only qacc
  Result plain = herd("dynamics", a.json() + "\n");
  ASSERT_EQ(plain.status, 0) << plain.output;
  auto j = nlohmann::json::parse(lines_of(plain.output).at(0));
  EXPECT_TRUE(j.contains("qacc"));
  EXPECT_FALSE(j.contains("M"));
}

// a bad third line (after a good one and an empty one) stops the run naming line 3 and the field
TEST(CmdDynamics, BadLinesNameLineAndField) {
  sim::Model m = robot::load_anymal_d();
  std::mt19937_64 rng(8);
  Line good = random_line(m, rng);
  auto with = [&](auto edit) {
    nlohmann::json j = nlohmann::json::parse(good.json());
    edit(j);
    return j.dump();
  };
  struct Case {
    std::string line, needle;
  };
  std::vector<Case> cases = {
      {with([](auto& j) { j.erase("tau"); }), "missing field 'tau'"},
      {with([](auto& j) { j["v"].erase(0); }), "field 'v' has 17 values, expected 18"},
      {with([](auto& j) { j["q"].push_back(0.0); }), "field 'q' has 20 values, expected 19"},
      {with([](auto& j) { j["tau"][4] = "1.0"; }), "field 'tau'[4] is not a number"},
      {with([](auto& j) { j["q"][8] = true; }), "field 'q'[8] is not a number"},
      {with([](auto& j) { j["v"][2] = nullptr; }), "field 'v'[2] is not a number"},
      {with([](auto& j) { j["v"] = 3.0; }), "field 'v' is not an array"},
      {with([](auto& j) { j["q"][3] = 1.1; }), "field 'q'[3:7] (base quaternion) has norm"},
      {with([](auto& j) { j["extra"] = 1; }), "unknown field 'extra'"},
      {"[1, 2, 3]", "expected a JSON object"},
      {"{\"q\": [1, 2", "not valid JSON"},
      {"{\"q\": [NaN]}", "not valid JSON"},  // JSON has no NaN literal
      // finite input whose accelerations overflow (main printed "qacc":[null,...] and exited 0)
      {with([](auto& j) { for (auto& x : j["v"]) x = 1e300; }), "'qacc'["},
  };
  // a number beyond double range (it would read as infinity) is refused by the JSON parser
  std::string inf = with([](auto& j) { j["v"][0] = 12345.5; });
  inf.replace(inf.find("12345.5"), 7, "1e999");
  cases.push_back({inf, "not valid JSON"});
  for (const Case& c : cases) {
    Result r = herd("dynamics", good.json() + "\n\n" + c.line + "\n" + good.json() + "\n");
    EXPECT_NE(r.status, 0) << c.line;
    EXPECT_NE(r.output.find("herd: error: stdin line 3: " + c.needle), std::string::npos)
        << "input: " << c.line << "\noutput: " << r.output;
    // the good first line was answered before the error, the fourth never
    EXPECT_EQ(lines_of(r.output).size(), 2u) << r.output;
  }
}

// a quaternion off unit norm by less than the tolerance is normalized, not rejected
TEST(CmdDynamics, NormalizesANearlyUnitQuaternion) {
  sim::Model m = robot::load_anymal_d();
  std::mt19937_64 rng(9);
  Line l = random_line(m, rng);
  Line scaled = l;
  for (int k = 3; k < 7; ++k) scaled.q[k] *= 1.0 + 5e-7;
  Result r = herd("dynamics", scaled.json() + "\n");
  ASSERT_EQ(r.status, 0) << r.output;
  auto qacc = nlohmann::json::parse(lines_of(r.output).at(0)).at("qacc").get<std::vector<double>>();
  EXPECT_LE(rel_error(qacc, sim::forward_dynamics(m, l.q, l.v, l.tau)), 1e-12);
}

// a missing robot description is an error, not a silent default
TEST(CmdDynamics, MissingUrdfIsAnError) {
  Result r = herd("dynamics --urdf /nonexistent/robot.urdf", "");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("/nonexistent/robot.urdf"), std::string::npos) << r.output;
}

// --urdf and --freeze: the upstream description with the payload frozen gives the shipped model's qacc
TEST(CmdDynamics, UpstreamUrdfWithFrozenPayload) {
  std::string urdf = std::string(HERD_SHARED_DIR) + "/robots/anymal_d/anymal.urdf";
  if (!std::ifstream(urdf)) GTEST_SKIP() << urdf << " is absent";
  sim::Model m = robot::load_anymal_d();
  std::mt19937_64 rng(10);
  Line l = random_line(m, rng);
  std::string freeze;
  for (const auto& j : robot::anymal_d_frozen_joints()) freeze += (freeze.empty() ? "" : ",") + j;
  Result r = herd("dynamics --urdf '" + urdf + "' --freeze " + freeze, l.json() + "\n");
  ASSERT_EQ(r.status, 0) << r.output;
  auto qacc = nlohmann::json::parse(lines_of(r.output).at(0)).at("qacc").get<std::vector<double>>();
  EXPECT_LE(rel_error(qacc, sim::forward_dynamics(m, l.q, l.v, l.tau)), 1e-12);
  // without the freeze the upstream model has two more joints: the sizes follow the model
  Result unfrozen = herd("dynamics --urdf '" + urdf + "'", l.json() + "\n");
  EXPECT_NE(unfrozen.status, 0);
  EXPECT_NE(unfrozen.output.find("field 'q' has 19 values, expected 21"), std::string::npos) << unfrozen.output;
}
