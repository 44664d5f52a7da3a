// herd bench, run as a user would (popen of $HERD_BIN) on a tiny configuration: the JSON's schema and
// its sanity (never a speed: the machine is shared, and speed belongs to benchmarks)
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "tests/support/herd_run.h"

namespace {

using test_support::HerdRun;
using test_support::herd;

std::string temp_path(const char* stem) {
  return std::string("/tmp/") + stem + "_" + std::to_string(getpid()) + ".json";
}

const nlohmann::json* find(const nlohmann::json& list, const std::string& engine, const std::string& scene, int threads) {
  for (const auto& r : list)
    if (r["engine"] == engine && r["scene"] == scene && r["threads"] == threads) return &r;
  return nullptr;
}

}  // namespace

TEST(CmdBench, TinyRunWritesResultsRatiosPolicyAndMemory) {
  const std::string path = temp_path("herd_bench_test");
  const HerdRun r = herd("bench --scenes flat,no_contacts --envs 16 --threads 1,2 --steps 20 --repeats 2 "
                         "--prototypes 4 --policy-envs 16 --profile --json " + path, false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("ratio/core"), std::string::npos) << r.out;  // the printed table
  std::ifstream f(path);
  ASSERT_TRUE(f) << path;
  const nlohmann::json j = nlohmann::json::parse(f);
  std::remove(path.c_str());

  // results: both engines, both scenes, both thread counts
  const auto& results = j.at("results");
  ASSERT_EQ(results.size(), 8u) << results.dump(1);
  for (const auto& c : results) {
    for (const char* key : {"engine", "scene", "envs", "threads", "steps_per_s", "contacts_per_env", "steps_per_cpu_s",
                            "base_z_mean", "steps_per_env", "repetitions"})
      EXPECT_TRUE(c.contains(key)) << key << " in " << c.dump();
    EXPECT_TRUE(c["engine"] == "herd" || c["engine"] == "mujoco") << c.dump();
    EXPECT_EQ(c["envs"].get<int>(), 16);
    EXPECT_EQ(c["steps_per_env"].get<int>(), 20);
    const double sps = c["steps_per_s"].get<double>();
    EXPECT_TRUE(std::isfinite(sps) && sps > 0.0) << c.dump();
    ASSERT_EQ(c["repetitions"].size(), 2u);
    for (const auto& rep : c["repetitions"]) {
      EXPECT_EQ(rep["env_steps"].get<long long>(), 16 * 20);
      EXPECT_GT(rep["wall_s"].get<double>(), 0.0);
    }
  }
  for (const char* engine : {"herd", "mujoco"})
    for (int t : {1, 2}) {
      // a standing robot on flat ground: its four feet touch, its base stays ~0.5 m up
      const auto* flat = find(results, engine, "flat", t);
      ASSERT_NE(flat, nullptr) << engine << " " << t;
      EXPECT_GE((*flat)["contacts_per_env"].get<double>(), 3.5) << flat->dump();
      EXPECT_LE((*flat)["contacts_per_env"].get<double>(), 8.0) << flat->dump();
      EXPECT_GT((*flat)["base_z_mean"].get<double>(), 0.4) << flat->dump();
      EXPECT_LT((*flat)["base_z_mean"].get<double>(), 0.65) << flat->dump();
      // contacts off: nothing touches, the robot falls
      const auto* none = find(results, engine, "no_contacts", t);
      ASSERT_NE(none, nullptr) << engine << " " << t;
      EXPECT_EQ((*none)["contacts_per_env"].get<double>(), 0.0) << none->dump();
      EXPECT_LT((*none)["base_z_mean"].get<double>(), 0.0) << none->dump();
    }

  // ratios: herd / mujoco per core, recomputed from the results
  const auto& ratios = j.at("ratios");
  ASSERT_EQ(ratios.size(), 4u) << ratios.dump(1);
  for (const auto& x : ratios) {
    const int t = x["threads"].get<int>();
    const auto* h = find(results, "herd", x["scene"], t);
    const auto* m = find(results, "mujoco", x["scene"], t);
    ASSERT_TRUE(h && m) << x.dump();
    EXPECT_EQ(x["envs"].get<int>(), 16);
    const double expect = ((*h)["steps_per_s"].get<double>() / t) / ((*m)["steps_per_s"].get<double>() / t);
    EXPECT_NEAR(x["herd_over_mujoco_per_core"].get<double>(), expect, 1e-9 * expect) << x.dump();
    const double cpu = (*h)["steps_per_cpu_s"].get<double>() / (*m)["steps_per_cpu_s"].get<double>();
    EXPECT_NEAR(x["herd_over_mujoco_cpu"].get<double>(), cpu, 1e-9 * cpu) << x.dump();
  }

  // Herd's policy step on the scene with contacts only (20 physics steps = 5 policy steps)
  const auto& policy = j.at("policy_steps");
  ASSERT_EQ(policy.size(), 2u) << policy.dump(1);
  std::set<int> threads;
  for (const auto& p : policy) {
    EXPECT_EQ(p["scene"], "flat");
    EXPECT_EQ(p["envs"].get<int>(), 16);
    EXPECT_EQ(p["steps_per_env"].get<int>(), 5);
    EXPECT_GT(p["env_steps_per_s"].get<double>(), 0.0);
    EXPECT_NEAR(p["physics_steps_per_s"].get<double>(), 4.0 * p["env_steps_per_s"].get<double>(),
                1e-9 * p["physics_steps_per_s"].get<double>());
    threads.insert(p["threads"].get<int>());
  }
  EXPECT_EQ(threads, (std::set<int>{1, 2}));
  // one profiled repetition per scene: stage shares sum to 1; contacts off means no FCL call
  const auto& profile = j.at("profile");
  ASSERT_EQ(profile.size(), 2u) << profile.dump(1);
  for (const auto& p : profile) {
    EXPECT_EQ(p["envs"].get<int>(), 16);
    EXPECT_EQ(p["env_steps"].get<long long>(), 16 * 20);
    double share = 0.0;
    for (const char* stage : {"actuation", "kinematics", "contacts", "mass", "bias", "solve", "integrate", "outputs"}) {
      ASSERT_TRUE(p["stages"].contains(stage)) << stage << " in " << p.dump();
      share += p["stages"][stage]["share"].get<double>();
    }
    EXPECT_NEAR(share, 1.0, 1e-9) << p.dump();
    if (p["scene"] == "no_contacts") EXPECT_EQ(p["fcl_calls_per_env_step"].get<double>(), 0.0);
  }
  EXPECT_GT(j.at("memory").at("herd_bytes_per_env").get<double>(), 0.0);
  EXPECT_GT(j.at("memory").at("mujoco_bytes_per_env").get<double>(), 0.0);
  EXPECT_GE(j.at("lanes").get<int>(), 1);
}

TEST(CmdBench, BadFlagsAreErrorsNamingFlagAndValue) {
  struct Case {
    const char* args;
    const char* flag;
    const char* value;
  };
  const Case cases[] = {
      {"--envs 0", "--envs", "0"},
      {"--envs 16,abc", "--envs", "abc"},
      {"--envs 16,,4", "--envs", "16,,4"},
      {"--threads 0", "--threads", "0"},
      {"--scenes flat,moon", "--scenes", "moon"},
      {"--repeats 0", "--repeats", "0"},
      {"--steps -3", "--steps", "-3"},
      {"--cell-seconds nan", "--cell-seconds", "nan"},
      {"--noise 5", "--noise", "5"},
      {"--policy-envs 0", "--policy-envs", "0"},
      {"--seed x1", "--seed", "x1"},
  };
  // a tiny valid run; each case replaces one flag's value
  const std::pair<const char*, const char*> base[] = {{"--scenes", "flat"},  {"--envs", "1"},  {"--threads", "1"},
                                                      {"--steps", "1"},      {"--repeats", "1"}, {"--policy-envs", "none"}};
  for (const Case& c : cases) {
    std::string args = "bench";
    bool replaced = false;
    for (const auto& [flag, value] : base) {
      const bool mine = std::string(flag) == c.flag;
      replaced = replaced || mine;
      args += std::string(" ") + flag + " " + (mine ? std::string(c.args).substr(std::string(c.flag).size() + 1) : value);
    }
    if (!replaced) args += std::string(" ") + c.args;
    const HerdRun r = herd(args);
    EXPECT_NE(r.status, 0) << args << ": " << r.out;
    EXPECT_NE(r.out.find(c.flag), std::string::npos) << args << ": " << r.out;
    EXPECT_NE(r.out.find(c.value), std::string::npos) << args << ": " << r.out;
  }
  const HerdRun bad_json = herd("bench --scenes flat --envs 1 --threads 1 --steps 1 --json /nonexistent_dir/x.json");
  EXPECT_NE(bad_json.status, 0) << bad_json.out;
  EXPECT_NE(bad_json.out.find("/nonexistent_dir/x.json"), std::string::npos) << bad_json.out;
}

// herd bench --ppo on a tiny rollout: a row per network, backend and thread count with the keys,
// positive and finite; the FMA loop's figure for each thread count
TEST(CmdBench, PpoRowsPerBackendAndThreads) {
  const std::string path = temp_path("herd_bench_ppo_test");
  const HerdRun r = herd("bench --ppo --ppo-networks flat --threads 1,2 --ppo-envs 64 --ppo-epochs 1 --repeats 1 --json " +
                         path, false);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("FMA loop"), std::string::npos) << r.out;
  std::ifstream f(path);
  ASSERT_TRUE(f) << path;
  const nlohmann::json j = nlohmann::json::parse(f);
  std::remove(path.c_str());
  const auto& rows = j.at("ppo");
  ASSERT_EQ(rows.size(), 4u) << rows.dump(1);
  std::set<std::pair<std::string, int>> seen;
  for (const auto& row : rows) {
    EXPECT_EQ(row.at("network"), "flat");
    seen.insert({row.at("backend").get<std::string>(), row.at("threads").get<int>()});
    for (const char* k : {"update_s", "gflops", "peak_fraction", "gemm_s", "gemm_gflops", "gemm_peak_fraction"}) {
      const double v = row.at(k).get<double>();
      EXPECT_TRUE(std::isfinite(v) && v > 0) << k << " = " << v;
    }
  }
  EXPECT_EQ(seen, (std::set<std::pair<std::string, int>>{{"eigen", 1}, {"eigen", 2}, {"onednn", 1}, {"onednn", 2}}));
  ASSERT_EQ(j.at("fma_peak").size(), 2u);
  EXPECT_GT(j.at("fma_peak")[0].at("gflops").get<double>(), 0);
  // a bad backend is named
  const HerdRun bad = herd("bench --ppo --ppo-backends cublas");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("cublas"), std::string::npos) << bad.out;
}
