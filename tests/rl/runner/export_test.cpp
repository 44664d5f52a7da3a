// herd export's ONNX file run by a real ONNX runtime (onnxruntime-node from npm, installed by the
// ctest fixture onnxruntime_node_setup): its actions equal Herd's deterministic actions to 1e-5 on
// 1000 observations, with and without the empirical normalizer; the deploy JSON's contents.
#include "rl/runner/export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "base/thread_pool.h"
#include "rl/runner/play.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/train_loop.h"
#include "robot/anymal_d.h"
#include "terrain/generators.h"
#include "tests/support/herd_run.h"
#include "tests/support/tiny_run.h"

namespace fs = std::filesystem;

namespace {

// where the fixture installed onnxruntime-node; "" with the reason in *why when it did not
std::string onnxruntime_dir(std::string* why) {
  const char* d = HERD_ONNXRUNTIME_DIR;
  if (test_support::shell("command -v node >/dev/null 2>&1").status != 0) {
    *why = "node is not installed (tools/herd.sh installs nodejs and npm)";
    return "";
  }
  if (!fs::exists(fs::path(d) / "node_modules" / "onnxruntime-node" / "package.json")) {
    std::ifstream log(fs::path(d) / "install.log");
    std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    if (!log) text = "no install log (ctest's fixture onnxruntime_node_setup installs it: ctest -R export)";
    *why = std::string("onnxruntime-node is not installed under ") + d + "; npm said: " +
           (text.size() > 600 ? text.substr(text.size() - 600) : text);
    return "";
  }
  return d;
}

// 500 observations of the run's policy walking (25 envs x 20 policy steps) and 500 of them
// perturbed by U(-0.5, 0.5) per entry, with Herd's deterministic actions on each
struct Samples {
  int num_obs = 0;
  std::vector<float> obs, actions;
};

Samples herd_samples(const std::string& dir, const std::string& ckpt) {
  const rl::TrainConfig cfg = rl::load_inference_config(dir);
  const terrain::TerrainKey key = terrain::normalize({terrain::parse_terrain_type(cfg.tasks.terrain.front()), cfg.tasks.terrain_level});
  rl::FixedCommandSource source({1.0, 0.2, 0.5}, key);
  const terrain::TerrainSet terrain(terrain::LayoutParams{}, {key}, cfg.seed);
  const sim::Model model = robot::load_anymal_d();
  base::ThreadPool pool(1);
  const int envs = 25;
  rl::Locomotion env(cfg.env, model, terrain, envs, 7, source, pool);
  auto ppo = rl::load_policy(cfg, envs, env.num_obs(), ckpt, pool);
  Samples s;
  s.num_obs = env.num_obs();
  const size_t n = size_t(s.num_obs) * envs;
  env.reset();
  std::vector<float> walked;
  for (int t = 0; t < 20; ++t) {
    const float* o = env.observations();
    walked.insert(walked.end(), o, o + n);
    const float* a = ppo->act_inference(o, envs);
    s.actions.insert(s.actions.end(), a, a + size_t(rl::kNumActions) * envs);
    env.step(a);
  }
  s.obs = walked;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (size_t b = 0; b < walked.size(); b += n) {
    std::vector<float> o(walked.begin() + long(b), walked.begin() + long(b + n));
    for (float& x : o) x += u(rng);
    const float* a = ppo->act_inference(o.data(), envs);
    s.obs.insert(s.obs.end(), o.begin(), o.end());
    s.actions.insert(s.actions.end(), a, a + size_t(rl::kNumActions) * envs);
  }
  return s;
}

// onnxruntime-node's actions for the samples' observations
// (files named after the test: ctest runs tests in parallel)
std::vector<float> onnxruntime_actions(const std::string& ort_dir, const std::string& model, const Samples& s,
                                       const std::string& name, std::string* session) {
  const std::string obs_file = testing::TempDir() + "/herd_export_obs_" + name + ".bin",
                    out_file = testing::TempDir() + "/herd_export_actions_" + name + ".bin";
  std::ofstream(obs_file, std::ios::binary).write(reinterpret_cast<const char*>(s.obs.data()), std::streamsize(s.obs.size() * 4));
  fs::remove(out_file);
  const test_support::HerdRun r = test_support::shell("NODE_PATH='" + ort_dir + "/node_modules' node '" HERD_SOURCE_DIR
                                                      "/tests/support/onnx_run.js' '" + model + "' '" + obs_file + "' " +
                                                      std::to_string(s.num_obs) + " '" + out_file + "' 2>&1");
  EXPECT_EQ(r.status, 0) << r.out;
  *session = r.out;
  std::ifstream in(out_file, std::ios::binary);
  std::vector<float> a(s.actions.size());
  in.read(reinterpret_cast<char*>(a.data()), std::streamsize(a.size() * 4));
  EXPECT_EQ(size_t(in.gcount()), a.size() * 4) << "onnxruntime wrote " << in.gcount() << " bytes";
  return a;
}

void expect_onnxruntime_matches_herd(const std::vector<std::string>& overrides, const std::string& name) {
  std::string why;
  const std::string ort = onnxruntime_dir(&why);
  if (ort.empty()) GTEST_SKIP() << "no ONNX runtime, the exported model is not run: " << why;
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_export_" + name, overrides);
  const std::string ckpt = rl::find_checkpoint(dir, -1);
  const rl::ExportResult r = rl::export_policy(dir, ckpt);
  EXPECT_EQ(r.onnx_path, (fs::path(dir) / "exported" / "policy.onnx").string());
  const Samples s = herd_samples(dir, ckpt);
  ASSERT_EQ(s.obs.size(), size_t(1000) * size_t(s.num_obs));
  std::string session;
  const std::vector<float> a = onnxruntime_actions(ort, r.onnx_path, s, name, &session);
  EXPECT_NE(session.find(R"({"inputs":["obs"],"outputs":["actions"],"dims":[1000,12]})"), std::string::npos) << session;
  double worst = 0, largest = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, double(std::abs(a[i] - s.actions[i])));
    largest = std::max(largest, double(std::abs(s.actions[i])));
  }
  std::printf("max |onnxruntime - herd| = %.3g over %zu actions (largest |action| %.3g)\n", worst, a.size(), largest);
  EXPECT_LE(worst, 1e-5) << "largest |action| " << largest;
  EXPECT_GT(largest, 0.01);  // the policy is not a constant zero
}

TEST(Export, OnnxRuntimeMatchesHerdWithNormalizer) {
  expect_onnxruntime_matches_herd({"ppo.empirical_normalization=true", "max_iterations=2", "ppo.actor_hidden=[32,16]"}, "norm");
}

TEST(Export, OnnxRuntimeMatchesHerdWithoutNormalizer) {
  expect_onnxruntime_matches_herd({"ppo.actor_hidden=[16]"}, "plain");
}

TEST(Export, DeployJsonHoldsWhatADeployNeeds) {
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_export_json",
                                                       {"env.action_scale=0.25", "env.kp=60", "env.decimation=2"});
  const std::string out = testing::TempDir() + "/herd_export_json_out/walk.onnx";
  const rl::ExportResult r = rl::export_policy(dir, rl::find_checkpoint(dir, -1), out);
  EXPECT_EQ(r.json_path, testing::TempDir() + "/herd_export_json_out/walk.json");
  ASSERT_TRUE(fs::exists(r.onnx_path));
  std::ifstream in(r.json_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["onnx"]["file"], "walk.onnx");
  EXPECT_EQ(j["onnx"]["input"], "obs");
  EXPECT_EQ(j["onnx"]["output"], "actions");
  EXPECT_EQ(j["observation"]["size"], 48);
  // the terms tile the observation in order
  int at = 0;
  for (const auto& t : j["observation"]["terms"]) {
    EXPECT_EQ(t["start"], at) << t.dump();
    EXPECT_EQ(t["scale"], 1.0);
    at += int(t["size"]);
  }
  EXPECT_EQ(at, 48);
  EXPECT_EQ(j["observation"]["terms"][3]["name"], "velocity_commands");
  EXPECT_EQ(j["action"]["scale"], 0.25);
  EXPECT_EQ(j["gains"]["kp"], 60.0);
  EXPECT_EQ(j["gains"]["kd"], 2.0);
  EXPECT_DOUBLE_EQ(double(j["control"]["period"]), 0.01);
  const sim::Model m = robot::load_anymal_d();
  EXPECT_EQ(j["default_joint_pos"].get<std::vector<double>>(), robot::anymal_d_default_joint_angles(m));
  EXPECT_EQ(j["joint_names"].get<std::vector<std::string>>(), m.jnt_name);
  EXPECT_FALSE(j["onnx"]["normalizer_folded"].get<bool>());
}

TEST(Export, OutWithJsonExtensionIsAnError) {
  const std::string dir = test_support::train_tiny_run(testing::TempDir() + "/herd_export_bad");
  EXPECT_THROW(rl::export_policy(dir, rl::find_checkpoint(dir, -1), testing::TempDir() + "/p.json"), std::invalid_argument);
}

}  // namespace
