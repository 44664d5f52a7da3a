// Runs the built herd executable as a user would (popen of $HERD_BIN) for the CLI tests.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace test_support {

struct HerdRun {
  int status = -1;  // exit status (-1: not run or killed)
  std::string out;  // stdout (stderr too when merged)
};

// the exit status and output of a shell command line
inline HerdRun shell(const std::string& cmd) {
  HerdRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// `$HERD_BIN args`, its exit status and output; a missing HERD_BIN fails the calling test
inline HerdRun herd(const std::string& args, bool merge_stderr = true) {
  const char* bin = std::getenv("HERD_BIN");
  EXPECT_NE(bin, nullptr) << "HERD_BIN is not set";
  if (!bin) return {};
  return shell(std::string("'") + bin + "' " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

// as herd, killed after `seconds` and under a virtual-memory limit of mem_mb: a hang or a runaway
// allocation fails the calling test instead of stalling the machine
inline HerdRun herd_limited(const std::string& args, int seconds, int mem_mb) {
  const char* bin = std::getenv("HERD_BIN");
  EXPECT_NE(bin, nullptr) << "HERD_BIN is not set";
  if (!bin) return {};
  return shell("ulimit -v " + std::to_string(mem_mb * 1024) + "; timeout -s KILL " + std::to_string(seconds) + " '" +
               bin + "' " + args + " 2>&1");
}

}  // namespace test_support
