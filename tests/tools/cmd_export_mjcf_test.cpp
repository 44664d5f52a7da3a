// herd export-mjcf, run as a process: the default ANYmal D export loads in MuJoCo with the options.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "robot/anymal_d.h"
#include "tests/support/mujoco_util.h"

namespace {

struct Result {
  int status = -1;
  std::string output;  // stdout (and stderr when merged)
};

Result herd(const std::string& args, bool merge_stderr = false) {
  const char* bin = std::getenv("HERD_BIN");
  if (!bin) throw std::runtime_error("HERD_BIN is not set (run through ctest)");
  std::string cmd = std::string("'") + bin + "' " + args + (merge_stderr ? " 2>&1" : "");
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed");
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace

// default: Herd's ANYmal D on stdout, MuJoCo's default Euler at dt 0.005, contacts and limits on
TEST(CmdExportMjcf, DefaultIsAnymalD) {
  Result r = herd("export-mjcf");
  ASSERT_EQ(r.status, 0);
  auto mj = test_support::load_xml_string(r.output);
  sim::Model m = robot::load_anymal_d();
  EXPECT_EQ(mj->nbody, m.nbody + 1);
  EXPECT_EQ(mj->nq, 19);
  EXPECT_EQ(mj->nv, 18);
  EXPECT_EQ(mj->ngeom, m.ngeom);
  EXPECT_EQ(mj->opt.integrator, mjINT_EULER);
  EXPECT_EQ(mj->opt.timestep, 0.005);
  EXPECT_EQ(mj->opt.disableflags, 0);
  double total = 0.0;
  for (int i = 0; i < mj->nbody; ++i) total += mj->body_mass[i];
  EXPECT_NEAR(total, m.total_mass(), 1e-12 * total);
}

// the switches reach the file, and --out writes it
TEST(CmdExportMjcf, OptionsAndOutFile) {
  std::filesystem::path out = std::filesystem::temp_directory_path() / "herd_export_mjcf_test.xml";
  Result r = herd("export-mjcf --integrator RK4 --timestep 0.0001 --no-contacts --no-limits --floor --out '" +
                  out.string() + "'");
  ASSERT_EQ(r.status, 0);
  EXPECT_TRUE(r.output.empty());
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  std::filesystem::remove(out);
  auto mj = test_support::load_xml_string(ss.str());
  EXPECT_EQ(mj->opt.integrator, mjINT_RK4);
  EXPECT_EQ(mj->opt.timestep, 1e-4);
  EXPECT_EQ(mj->opt.disableflags, mjDSBL_CONTACT | mjDSBL_LIMIT);
  EXPECT_GE(mj_name2id(mj.get(), mjOBJ_GEOM, "floor"), 0);
}

// bad values are errors naming them, with a non-zero exit
TEST(CmdExportMjcf, RejectsBadValues) {
  Result r = herd("export-mjcf --integrator rk4", true);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("integrator 'rk4'"), std::string::npos) << r.output;
  r = herd("export-mjcf --timestep -1", true);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("timestep"), std::string::npos) << r.output;
  r = herd("export-mjcf --urdf /nonexistent/robot.urdf", true);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("/nonexistent/robot.urdf"), std::string::npos) << r.output;
  r = herd("export-mjcf --freeze NO_SUCH_JOINT", true);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("NO_SUCH_JOINT"), std::string::npos) << r.output;
}
