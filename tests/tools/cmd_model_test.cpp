#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "robot/anymal_d.h"
#include "robot/urdf.h"

namespace {

// runs `herd <args>` with stderr folded into stdout; returns the exit status
int herd(const std::string& args, std::string& out) {
  const char* bin = std::getenv("HERD_BIN");
  if (!bin) {
    ADD_FAILURE() << "HERD_BIN is not set";
    return -1;
  }
  FILE* p = popen((std::string("'") + bin + "' " + args + " 2>&1").c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  out.clear();
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// the default model is Herd's ANYmal D: 13 bodies, 18 DoF, 57.028 kg
TEST(CmdModel, PrintsShippedAnymal) {
  std::string out;
  ASSERT_EQ(herd("model", out), 0) << out;
  EXPECT_NE(out.find("13 bodies"), std::string::npos) << out;
  EXPECT_NE(out.find("18 DoF"), std::string::npos) << out;
  EXPECT_NE(out.find("total mass 57.028 kg"), std::string::npos) << out;
  EXPECT_NE(out.find("LF_HAA"), std::string::npos);
  EXPECT_NE(out.find("RH_SHANK"), std::string::npos);
  EXPECT_NE(out.find("collision shapes"), std::string::npos);
}

// a missing file: non-zero exit and a message naming it
TEST(CmdModel, MissingFileFails) {
  std::string out;
  EXPECT_EQ(herd("model --urdf /nonexistent/robot.urdf", out), 1) << out;
  EXPECT_NE(out.find("herd: error: /nonexistent/robot.urdf: cannot open"), std::string::npos) << out;
}

// an unknown frozen joint is an error, not ignored
TEST(CmdModel, UnknownFreezeFails) {
  std::string out;
  EXPECT_EQ(herd("model --freeze LF_HAA,no_such_joint", out), 1) << out;
  EXPECT_NE(out.find("frozen joint 'no_such_joint'"), std::string::npos) << out;
}

// --write-urdf writes a file that loads back as the same model
TEST(CmdModel, WriteUrdfRoundTrips) {
  const std::string path = std::string(HERD_BINARY_DIR) + "/cmd_model_test_out.urdf";
  std::string out;
  ASSERT_EQ(herd("model --write-urdf '" + path + "'", out), 0) << out;
  sim::Model a = robot::load_anymal_d(), b = robot::load_urdf(path);
  EXPECT_EQ(b.nbody, a.nbody);
  EXPECT_EQ(b.jnt_name, a.jnt_name);
  EXPECT_EQ(b.total_mass(), a.total_mass());
  std::remove(path.c_str());
  EXPECT_EQ(herd("model --write-urdf /nonexistent/dir/x.urdf", out), 1) << out;
  EXPECT_NE(out.find("cannot open '/nonexistent/dir/x.urdf'"), std::string::npos) << out;
}
