// herd train end to end (popen): the flat task with 64 envs for 2 iterations, and its errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "tests/support/herd_run.h"

namespace fs = std::filesystem;

namespace {

using Result = test_support::HerdRun;
Result run(const std::string& args) { return test_support::herd(args); }

TEST(CmdTrain, FlatTaskEndToEnd) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_logs";
  fs::remove_all(logs);
  const Result r = run("train --task flat --num_envs 64 --max_iterations 2 --logs " + logs);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Learning iteration 2/2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Mean action noise std"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::is_directory(fs::path(logs) / "flat"));
  int runs = 0;
  for (const auto& d : fs::directory_iterator(fs::path(logs) / "flat")) {
    ++runs;
    EXPECT_TRUE(fs::exists(d.path() / "model_2.ckpt"));
    EXPECT_TRUE(fs::exists(d.path() / "metrics.csv"));
  }
  EXPECT_EQ(runs, 1);
  // play and eval on the run just written
  const Result p = run("play --logs " + logs + " --command 1.0,0,0 --seconds 1 --num_envs 2");
  EXPECT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("1.0"), std::string::npos) << p.out;
  const Result e = run("eval --logs " + logs + " --episodes 1");
  EXPECT_EQ(e.status, 0) << e.out;
  EXPECT_NE(e.out.find("vx[3.5,4.0]"), std::string::npos) << e.out;
}

// the run folder under logs/flat/ whose name holds run_name ("" when none)
fs::path run_folder(const std::string& logs, const std::string& run_name) {
  for (const auto& d : fs::directory_iterator(fs::path(logs) / "flat"))
    if (d.path().filename().string().find(run_name) != std::string::npos) return d.path();
  return {};
}

// the bytes of that run folder's model_<it>.ckpt
std::string checkpoint_bytes(const std::string& logs, const std::string& run_name, int it) {
  std::ifstream f(run_folder(logs, run_name) / ("model_" + std::to_string(it) + ".ckpt"), std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// herd train --resume with the recipe's settings: 2 iterations, then a resumed 1, write the third
// iteration's checkpoint of an uninterrupted 3-iteration run byte for byte
TEST(CmdTrain, ResumeContinuesExactly) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_resume";
  fs::remove_all(logs);
  const std::string common = "train --task flat --num_envs 16 --logs " + logs + " save_interval=1 ";
  Result r = run(common + "--max_iterations 3 --run_name straight");
  ASSERT_EQ(r.status, 0) << r.out;
  r = run(common + "--max_iterations 2 --run_name first");
  ASSERT_EQ(r.status, 0) << r.out;
  r = run(common + "--max_iterations 1 --run_name second --resume --load_run " +
          run_folder(logs, "first").filename().string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("Learning iteration 3/3"), std::string::npos) << r.out;
  const std::string straight = checkpoint_bytes(logs, "straight", 3), resumed = checkpoint_bytes(logs, "second", 3);
  ASSERT_FALSE(straight.empty());
  EXPECT_TRUE(straight == resumed) << "the resumed run's model_3.ckpt differs";
  EXPECT_FALSE(straight == checkpoint_bytes(logs, "straight", 2));
}

// SIGKILL half-way through writing model_2.ckpt (the fault-injection point HERD_FAULT_KILL_WRITING):
// model_1.ckpt stays whole, model_2.ckpt does not exist (only its torn temporary), and a resume from
// model_1.ckpt writes the model_3.ckpt of an uninterrupted run byte for byte
TEST(CmdTrain, AKillWhileWritingACheckpointLosesNothingSavedAndResumeContinues) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_kill";
  fs::remove_all(logs);
  const std::string common = "train --task flat --num_envs 16 --logs " + logs + " save_interval=1 ";
  Result r = run(common + "--max_iterations 3 --run_name straight");
  ASSERT_EQ(r.status, 0) << r.out;
  const char* bin = std::getenv("HERD_BIN");
  ASSERT_NE(bin, nullptr);
  r = test_support::shell("HERD_FAULT_KILL_WRITING=model_2.ckpt '" + std::string(bin) + "' " + common +
                          "--max_iterations 3 --run_name killed 2>&1; echo \"[exit $?]\"");
  EXPECT_NE(r.out.find("[exit 137]"), std::string::npos) << "not killed by SIGKILL:\n" << r.out;
  const fs::path killed = run_folder(logs, "killed");
  ASSERT_FALSE(killed.empty());
  EXPECT_TRUE(checkpoint_bytes(logs, "killed", 1) == checkpoint_bytes(logs, "straight", 1)) << "model_1.ckpt differs";
  EXPECT_FALSE(fs::exists(killed / "model_2.ckpt"));
  ASSERT_TRUE(fs::exists(killed / "model_2.ckpt.tmp"));
  EXPECT_LT(fs::file_size(killed / "model_2.ckpt.tmp"), checkpoint_bytes(logs, "straight", 2).size());
  r = run(common + "--max_iterations 2 --run_name resumed --resume --load_run " + killed.filename().string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("resuming from " + (killed / "model_1.ckpt").string() +
                       ": 1 iterations done, continuing at iteration 2"), std::string::npos) << r.out;
  const std::string straight = checkpoint_bytes(logs, "straight", 3);
  ASSERT_FALSE(straight.empty());
  EXPECT_TRUE(straight == checkpoint_bytes(logs, "resumed", 3)) << "the resumed run's model_3.ckpt differs";
}

TEST(CmdTrain, ErrorsNameTheKey) {
  Result r = run("train --task flat --num_envs 8 env.rewards.bogus=1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("env.rewards.bogus"), std::string::npos) << r.out;
  r = run("train --task nonexistent");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("nonexistent"), std::string::npos) << r.out;
  r = run("train --task flat --config x.yaml");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("exactly one"), std::string::npos) << r.out;
}

// the blow-up (physics_dt 0.03): training stops at iteration 1 naming the env and the cause,
// exits non-zero and writes no checkpoint
TEST(CmdTrain, ABlowUpStopsTrainingWithoutACheckpoint) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_blowup";
  fs::remove_all(logs);
  const Result r = run("train --task flat env.physics_dt=0.03 --num_envs 64 --max_iterations 3 --quiet "
                       "ppo.actor_hidden=[32] ppo.critic_hidden=[32] --logs " + logs);
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("iteration 1: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("blew up, more than max_blown_up_share = 1%; the first: env "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no checkpoint written"), std::string::npos) << r.out;
  for (const auto& f : fs::recursive_directory_iterator(logs)) EXPECT_NE(f.path().extension(), ".ckpt") << f.path();
}

// herd in the background, its stdout and stderr into out_file; its pid
pid_t spawn_herd(const std::string& args, const std::string& out_file) {
  const char* bin = std::getenv("HERD_BIN");
  EXPECT_NE(bin, nullptr) << "HERD_BIN is not set";
  const std::string cmd = "exec '" + std::string(bin ? bin : "false") + "' " + args + " > '" + out_file + "' 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// the exit status of pid, -1 when a signal ended it
int exit_status(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string text_of(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the one run folder under logs/flat once its metrics have a row (waits up to 300 s; "" then)
fs::path wait_for_first_iteration(const std::string& logs) {
  for (int k = 0; k < 3000; ++k) {
    if (fs::is_directory(fs::path(logs) / "flat"))
      for (const auto& d : fs::directory_iterator(fs::path(logs) / "flat")) {
        const std::string m = text_of(d.path() / "metrics.csv");
        if (std::count(m.begin(), m.end(), '\n') >= 2) return d.path();
      }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return {};
}

const char* kLongRun =
    "train --task flat --num_envs 16 --max_iterations 100000 --quiet num_threads=1 save_interval=100000 "
    "ppo.num_steps_per_env=8 ppo.actor_hidden=[16] ppo.critic_hidden=[16] --logs ";

// SIGINT: a checkpoint at the end of the current iteration, exit 130 naming it, metrics and
// checkpoint agree; --resume then says which iteration it continues at
TEST(CmdTrain, ASignalSavesAtTheEndOfTheIterationAndResumeContinues) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_signal", out = logs + ".out";
  fs::remove_all(logs);
  const pid_t pid = spawn_herd(kLongRun + logs, out);
  const fs::path dir = wait_for_first_iteration(logs);
  if (dir.empty()) kill(pid, SIGKILL), exit_status(pid);
  ASSERT_FALSE(dir.empty()) << text_of(out);
  kill(pid, SIGINT);
  EXPECT_EQ(exit_status(pid), 130) << text_of(out);
  const std::string said = text_of(out);
  EXPECT_NE(said.find("signal received: saving a checkpoint at the end of this iteration"), std::string::npos) << said;
  std::vector<fs::path> ckpts;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().extension() == ".ckpt") ckpts.push_back(f.path());
  ASSERT_EQ(ckpts.size(), 1u) << said;
  const std::string name = ckpts[0].filename().string();
  const int k = std::stoi(name.substr(6, name.size() - 11));  // model_<k>.ckpt
  EXPECT_NE(said.find("stopped after iteration " + std::to_string(k) + ": checkpoint " + ckpts[0].string() + " written"),
            std::string::npos) << said;
  const std::string m = text_of(dir / "metrics.csv");
  EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), k + 1) << "one metrics row per saved iteration";
  const Result r = run(std::string("train --task flat --num_envs 16 --max_iterations 1 num_threads=1 "
                                   "ppo.num_steps_per_env=8 ppo.actor_hidden=[16] ppo.critic_hidden=[16] --resume --logs ") + logs);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("resuming from " + ckpts[0].string() + ": " + std::to_string(k) +
                       " iterations done, continuing at iteration " + std::to_string(k + 1)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Learning iteration " + std::to_string(k + 1)), std::string::npos) << r.out;
}

// a second signal exits at once, without waiting for the iteration or writing a checkpoint
TEST(CmdTrain, ASecondSignalExitsAtOnce) {
  const std::string logs = testing::TempDir() + "/herd_cmd_train_signal2", out = logs + ".out";
  fs::remove_all(logs);
  const pid_t pid = spawn_herd(kLongRun + logs, out);
  const fs::path dir = wait_for_first_iteration(logs);
  if (dir.empty()) kill(pid, SIGKILL), exit_status(pid);
  ASSERT_FALSE(dir.empty()) << text_of(out);
  // stopped, both signals arrive together: the iteration cannot end between them
  kill(pid, SIGSTOP);
  kill(pid, SIGINT);
  kill(pid, SIGTERM);
  kill(pid, SIGCONT);
  const int status = exit_status(pid);
  EXPECT_TRUE(status == 128 + SIGINT || status == 128 + SIGTERM) << status << "\n" << text_of(out);
  EXPECT_NE(text_of(out).find("second signal: exiting at once"), std::string::npos) << text_of(out);
  for (const auto& f : fs::directory_iterator(dir)) EXPECT_NE(f.path().extension(), ".ckpt") << f.path();
}

// negative values are errors naming the flag, not "unset" (on main each ran the config's values,
// hence the time and memory limits)
TEST(CmdTrain, NegativeFlagsAreErrors) {
  const std::string logs = " --quiet --logs " + testing::TempDir() + "/herd_cmd_train_negative";
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"train --task flat --max_iterations 0 --num_envs -1" + logs, "--num_envs", "Value -1 not in range"},
      {"train --task flat --num_envs 4 --max_iterations -1" + logs, "--max_iterations", "Value -1 not in range"},
      {"train --task flat --num_envs 4 --max_iterations 0 --seed -5" + logs, "--seed", "Value -5 not in range"},
      {"eval --num_envs -1 --logs " + testing::TempDir(), "--num_envs", "Value -1 not in range"}};
  for (const auto& [args, flag, what] : cases) {
    const Result r = test_support::herd_limited(args, 120, 4000);
    EXPECT_NE(r.status, 0) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(flag), std::string::npos) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
  }
}

// the hang and out-of-memory cases: refused at once, naming the key and the value
TEST(CmdTrain, HostileSizesAreRefusedBeforeAllocating) {
  const std::string logs = " --quiet --max_iterations 1 --logs " + testing::TempDir() + "/herd_cmd_train_sizes";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"train --task flat num_threads=100000" + logs, "config key 'num_threads' = 100000: must be <= 4 x"},
      {"train --task flat ppo.num_threads=100000" + logs, "config key 'ppo.num_threads' = 100000: must be <= 4 x"},
      {"train --task flat --num_envs 10000000" + logs, "config key 'num_envs' = 10000000: needs about "},
      {"train --config /dev/zero" + logs, "config file /dev/zero: not a regular file"},
      {"train --config " + testing::TempDir() + logs, ": is a directory"}};
  for (const auto& [args, what] : cases) {
    const Result r = test_support::herd_limited(args, 120, 4000);
    EXPECT_NE(r.status, 0) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
  }
}

}  // namespace
