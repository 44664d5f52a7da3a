// herd export end to end (popen): the default files under the run's exported/, --out, and errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/herd_run.h"
#include "tests/support/tiny_run.h"

namespace fs = std::filesystem;

namespace {

TEST(CmdExport, WritesPolicyAndJsonUnderExported) {
  const std::string logs = testing::TempDir() + "/herd_cmd_export_logs";
  const fs::path dir = test_support::train_tiny_run(logs, {"ppo.empirical_normalization=true"});
  const auto r = test_support::herd("export --logs " + logs + " --load_run " + dir.filename().string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("obs [batch, 48] -> actions [batch, 12], normalizer folded in"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(dir / "exported" / "policy.onnx"));
  std::ifstream in(dir / "exported" / "policy.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["onnx"]["normalizer_folded"].get<bool>());
  EXPECT_EQ(j["checkpoint"], (dir / "model_1.ckpt").string());

  const std::string out = testing::TempDir() + "/herd_cmd_export_out/a.onnx";
  const auto o = test_support::herd("export --logs " + logs + " --checkpoint 1 --out " + out);
  ASSERT_EQ(o.status, 0) << o.out;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_TRUE(fs::exists(testing::TempDir() + "/herd_cmd_export_out/a.json"));
}

TEST(CmdExport, MissingRunOrCheckpointIsAnError) {
  const std::string logs = testing::TempDir() + "/herd_cmd_export_errors";
  const fs::path dir = test_support::train_tiny_run(logs);
  const auto r = test_support::herd("export --logs " + logs + " --load_run no_such_run");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("no_such_run"), std::string::npos) << r.out;
  const auto c = test_support::herd("export --logs " + logs + " --checkpoint 7");
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.out.find("model_7.ckpt"), std::string::npos) << c.out;
}

}  // namespace
