// herd rollout, run as a user would (popen of $HERD_BIN)
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/herd_run.h"

namespace {

using test_support::HerdRun;
using test_support::herd;

std::vector<nlohmann::json> lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) v.push_back(nlohmann::json::parse(line));
  return v;
}

}  // namespace

TEST(CmdRollout, OneJsonLinePerPolicyStepWithTheKeys) {
  const HerdRun r = herd("rollout --terrain flat --envs 3 --seconds 0.5 --action zero --env 1", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto js = lines(r.out);
  ASSERT_EQ(js.size(), 25u) << r.out;  // 0.5 s / 0.02 s
  for (const char* key : {"t", "base_z_mean", "base_z_min", "contacts_mean", "normal_force_mean", "max_penetration",
                          "nan_count", "fallen", "env", "base_pos", "base_quat"})
    EXPECT_TRUE(js.back().contains(key)) << key;
  EXPECT_NEAR(js[0]["t"].get<double>(), 0.02, 1e-9);
  EXPECT_NEAR(js.back()["t"].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(js.back()["base_pos"].size(), 3u);
  EXPECT_EQ(js.back()["base_quat"].size(), 4u);
  // dropped from 0.6 m and held: standing on its feet after 0.5 s, nothing fallen or non-finite
  EXPECT_GT(js.back()["base_z_min"].get<double>(), 0.4);
  EXPECT_GE(js.back()["contacts_mean"].get<double>(), 4.0);
  EXPECT_EQ(js.back()["nan_count"].get<int>(), 0);
  EXPECT_EQ(js.back()["fallen"].get<int>(), 0);
  EXPECT_NEAR(js.back()["base_pos"][2].get<double>(), js.back()["base_z_mean"].get<double>(), 0.05);
}

TEST(CmdRollout, WithoutEnvNoEnvKeys) {
  const HerdRun r = herd("rollout --terrain rough --level 1 --envs 2 --seconds 0.04 --action random --seed 3", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto js = lines(r.out);
  ASSERT_EQ(js.size(), 2u);
  EXPECT_FALSE(js[0].contains("base_pos"));
}

TEST(CmdRollout, OverridesApplyAndUnknownKeyIsNamed) {
  const HerdRun ok = herd("rollout --terrain flat --envs 1 --seconds 0.04 kp=300 kd=5 solver.iterations=50 mu=0.8", false);
  EXPECT_EQ(ok.status, 0) << ok.out;
  const HerdRun bad = herd("rollout --terrain flat --envs 1 --seconds 0.04 no_such_key=3");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("no_such_key"), std::string::npos) << bad.out;
  const HerdRun nan = herd("rollout --terrain flat --envs 1 --seconds 0.04 kp=abc");
  EXPECT_NE(nan.status, 0);
  EXPECT_NE(nan.out.find("kp"), std::string::npos) << nan.out;
  const HerdRun range = herd("rollout --terrain flat --envs 1 --seconds 0.04 solver.iterations=0");
  EXPECT_NE(range.status, 0);
  EXPECT_NE(range.out.find("solver.iterations"), std::string::npos) << range.out;
  // the hang and out-of-memory overrides (on main: killed after the time limit)
  for (const char* kv : {"solver.iterations=100000000", "contact.body_slots=100000000"}) {
    const HerdRun big = test_support::herd_limited(std::string("rollout --terrain flat --envs 1 --seconds 0.04 ") + kv, 120, 4000);
    EXPECT_NE(big.status, 0) << kv;
    EXPECT_NE(big.out.find(std::string(kv).substr(0, std::string(kv).find('=')) + " = 100000000.000000 (must be"),
              std::string::npos) << big.out;
  }
  const HerdRun action = herd("rollout --terrain flat --envs 1 --seconds 0.04 --action dance");
  EXPECT_NE(action.status, 0);
  EXPECT_NE(action.out.find("dance"), std::string::npos) << action.out;
}
