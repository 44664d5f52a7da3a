// herd train under `mpirun -np 2` on this machine: 2 ranks x N/2 envs against 1 process x N envs, the
// ranks' weights, resume with the same and another rank count, and a rank that is killed or stops.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rl/ppo/checkpoint.h"
#include "rl/ppo/ppo.h"
#include "rl/runner/config.h"
#include "rl/locomotion.h"
#include "tests/support/herd_run.h"

namespace fs = std::filesystem;

namespace {

// mpirun as CI runs it (as root, more ranks than cores allowed)
std::string mpirun(int ranks, const std::string& args) {
  const char* bin = std::getenv("HERD_BIN");
  EXPECT_NE(bin, nullptr) << "HERD_BIN is not set";
  return "mpirun --allow-run-as-root --oversubscribe -x HERD_TEST_MARK -np " + std::to_string(ranks) + " '" +
         (bin ? bin : "herd") + "' " + args;
}

// a short flat run: episodes of 0.3 s (15 steps) so that envs finish, draw new tasks and reset
// inside the first rollout; one thread per process
const std::string kFlat = " --task flat num_threads=1 ppo.num_threads=1 env.episode_length_s=0.3 ";

fs::path only_run(const fs::path& logs) {
  for (const auto& d : fs::directory_iterator(logs / "flat")) return d.path();
  return {};
}

fs::path run_named(const fs::path& logs, const std::string& name) {
  for (const auto& d : fs::directory_iterator(logs / "flat"))
    if (d.path().filename().string().find(name) != std::string::npos) return d.path();
  return {};
}

std::string bytes_of(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// a PPO of the flat task's networks holding the checkpoint
std::unique_ptr<rl::Ppo<float>> load_ppo(const fs::path& ckpt, int num_envs) {
  const rl::TrainConfig cfg = rl::load_train_config(rl::task_config_path("flat"), {});
  auto ppo = std::make_unique<rl::Ppo<float>>(cfg.ppo, num_envs, rl::num_observations(cfg.env), 0, rl::kNumActions);
  rl::load_checkpoint(ckpt.string(), *ppo);
  return ppo;
}

double norm(const Eigen::VectorXf& x) { return x.cast<double>().norm(); }

// 2 ranks x 16 envs and 1 process x 32 envs: the same envs, task draws, noise and minibatches, so the
// first update is the same up to the order of float additions (a rank sums its share, then the ranks).
// Each rank cuts its 16 envs into 4 chunks, the one process its 32 into 8: chunks of 4 envs in both,
// so the policy's products take every env's column through the same kernel and the rollouts are
// equal bit for bit (with 8 chunks of 2 envs a few actions differ in their last bit)
TEST(MpiTrain, TwoRanksGiveTheFirstUpdateOfOneProcess) {
  const fs::path logs = fs::path(testing::TempDir()) / "herd_mpi_first_update";
  fs::remove_all(logs);
  const std::string common = kFlat + "--max_iterations 1 --logs " + logs.string();
  const auto one = test_support::shell("'" + std::string(std::getenv("HERD_BIN")) + "' train" + common +
                                       " --num_envs 32 --run_name one 2>&1");
  ASSERT_EQ(one.status, 0) << one.out;
  const auto two =
      test_support::shell(mpirun(2, "train" + common + " --num_envs 16 ppo.num_chunks=4 --run_name two 2>&1"));
  ASSERT_EQ(two.status, 0) << two.out;
  EXPECT_NE(two.out.find("2 ranks x 16 envs per rank"), std::string::npos) << two.out;
  EXPECT_NE(two.out.find("Allreduce (learning)"), std::string::npos) << two.out;

  const auto a = load_ppo(run_named(logs, "one") / "model_1.ckpt", 32);
  const auto b = load_ppo(run_named(logs, "two") / "model_1.ckpt", 16);
  // the update itself: parameters after it minus the initial ones (the same init on both)
  const rl::TrainConfig cfg = rl::load_train_config(rl::task_config_path("flat"), {});
  rl::Ppo<float> init(cfg.ppo, 32, rl::num_observations(cfg.env), 0, rl::kNumActions);
  rl::Rng rng(uint64_t(cfg.seed));
  init.init(rng);
  const Eigen::VectorXf step = a->policy().params() - init.policy().params();
  ASSERT_GT(norm(step), 0.0);
  const double rel_update = norm(b->policy().params() - a->policy().params()) / norm(step);
  const double rel_params = norm(b->policy().params() - a->policy().params()) / norm(a->policy().params());
  EXPECT_LT(rel_params, 1e-6) << "relative to the parameters";
  EXPECT_LT(rel_update, 1e-4) << "relative to the update";
  std::printf("first update, 2 ranks against 1 process: |dp| / |p| = %.3g, |dp| / |update| = %.3g\n", rel_params,
              rel_update);
  // the normalizer saw the same 32 x 24 observations (merged from two ranks: the same to float rounding)
  ASSERT_TRUE(a->obs_normalizer() && b->obs_normalizer());
  EXPECT_EQ(a->obs_normalizer()->count(), b->obs_normalizer()->count());
  const double rel_mean = norm(b->obs_normalizer()->mean() - a->obs_normalizer()->mean()) / norm(a->obs_normalizer()->mean());
  const double rel_var = norm(b->obs_normalizer()->var() - a->obs_normalizer()->var()) / norm(a->obs_normalizer()->var());
  EXPECT_LT(rel_mean, 1e-6);
  EXPECT_LT(rel_var, 1e-6);
  EXPECT_DOUBLE_EQ(a->learning_rate(), b->learning_rate());

  // the metrics row: losses, learning rate, noise and episode means within 1e-6 relative
  auto row = [](const fs::path& dir) {
    std::ifstream f(dir / "metrics.csv");
    std::string header, values;
    std::getline(f, header);
    std::getline(f, values);
    std::vector<std::pair<std::string, std::string>> out;
    std::stringstream h(header), v(values);
    for (std::string k, x; std::getline(h, k, ',') && std::getline(v, x, ',');) out.emplace_back(k, x);
    return out;
  };
  const auto ra = row(run_named(logs, "one")), rb = row(run_named(logs, "two"));
  ASSERT_EQ(ra.size(), rb.size());
  int compared = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    if (ra[i].first.rfind("Perf/", 0) == 0 || ra[i].second.empty()) continue;
    // the episodes come from the rollout of the initial policy alone: equal
    if (ra[i].first.rfind("Train/", 0) == 0 || ra[i].first.rfind("Episode_Reward/", 0) == 0)
      EXPECT_EQ(ra[i].second, rb[i].second) << ra[i].first;
    const double x = std::stod(ra[i].second), y = std::stod(rb[i].second);
    EXPECT_LE(std::abs(y - x), 1e-6 * std::abs(x)) << ra[i].first;
    ++compared;
  }
  EXPECT_GT(compared, 8);
}

// 3 iterations with the ranks' bitwise comparison after every one; resume with 2 ranks continues
// exactly, a resume with 1 rank is refused
TEST(MpiTrain, RanksHoldIdenticalWeightsAndResume) {
  const fs::path logs = fs::path(testing::TempDir()) / "herd_mpi_identical";
  fs::remove_all(logs);
  const std::string common = kFlat + "--num_envs 8 --logs " + logs.string() + " save_interval=1 --mpi_check_interval 1";
  auto r = test_support::shell(mpirun(2, "train" + common + " --max_iterations 3 --run_name straight 2>&1"));
  ASSERT_EQ(r.status, 0) << r.out;
  for (int it = 1; it <= 3; ++it)
    EXPECT_NE(r.out.find("ranks agree after iteration " + std::to_string(it) + ": "), std::string::npos) << r.out;
  r = test_support::shell(mpirun(2, "train" + common + " --max_iterations 2 --run_name first 2>&1"));
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string first = run_named(logs, "first").filename().string();
  r = test_support::shell(mpirun(2, "train" + common + " --max_iterations 1 --run_name second --resume --load_run " +
                                        first + " 2>&1"));
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string straight = bytes_of(run_named(logs, "straight") / "model_3.ckpt");
  ASSERT_FALSE(straight.empty());
  EXPECT_TRUE(straight == bytes_of(run_named(logs, "second") / "model_3.ckpt"))
      << "2 + 1 resumed iterations differ from 3";
  // another rank count is other envs: refused, naming both counts
  r = test_support::herd("train" + common + " --max_iterations 1 --run_name single --resume --load_run " + first);
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("written by 2 ranks, this run has 1 rank: resume with mpirun -np 2"), std::string::npos) << r.out;
}

// the pid of the herd rank `rank` launched with HERD_TEST_MARK=mark (0 when none)
pid_t find_rank(const std::string& mark, int rank) {
  for (const auto& d : fs::directory_iterator("/proc")) {
    const std::string name = d.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string env = bytes_of(d.path() / "environ");
    std::vector<std::string> vars;
    std::stringstream s(env);
    for (std::string v; std::getline(s, v, '\0');) vars.push_back(v);
    auto has = [&](const std::string& v) { return std::find(vars.begin(), vars.end(), v) != vars.end(); };
    if (has("HERD_TEST_MARK=" + mark) && has("OMPI_COMM_WORLD_RANK=" + std::to_string(rank)) &&
        bytes_of(d.path() / "cmdline").find("train") != std::string::npos)
      return pid_t(std::stoi(name));
  }
  return 0;
}

struct Launched {
  pid_t pid = 0;
  fs::path out;
};

// mpirun ... in the background, its output into a file
Launched launch(const std::string& cmd, const fs::path& out, const std::string& mark) {
  Launched l{0, out};
  l.pid = fork();
  if (l.pid == 0) {
    setenv("HERD_TEST_MARK", mark.c_str(), 1);
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " > '" + out.string() + "' 2>&1").c_str(), (char*)nullptr);
    _exit(127);
  }
  return l;
}

// waits up to `seconds` for the launched run to end; its exit status, or -1 (killed and reaped) on a hang
int wait_for(const Launched& l, int seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < end) {
    int st = 0;
    if (waitpid(l.pid, &st, WNOHANG) == l.pid) return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  kill(l.pid, SIGKILL);
  waitpid(l.pid, nullptr, 0);
  return -1;
}

// a rank that is killed (SIGKILL) or stops answering (SIGSTOP) after the first checkpoint: the run
// ends with an error within the timeout, and the newest checkpoint loads
void check_lost_rank(int sig, const std::string& tag, const std::string& expected) {
  const fs::path logs = fs::path(testing::TempDir()) / ("herd_mpi_" + tag);
  fs::remove_all(logs);
  fs::create_directories(logs);
  const std::string mark = tag + std::to_string(getpid());
  const Launched l = launch(mpirun(2, "train" + kFlat + "--num_envs 8 --max_iterations 100000 --logs " +
                                          logs.string() + " save_interval=1 --mpi_timeout 10"),
                            logs / "out.txt", mark);
  // the first checkpoint, then the victim
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline &&
         !(fs::exists(logs / "flat") && !only_run(logs).empty() && fs::exists(only_run(logs) / "model_1.ckpt")))
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_TRUE(fs::exists(only_run(logs) / "model_1.ckpt")) << bytes_of(logs / "out.txt");
  const pid_t victim = find_rank(mark, 1);
  ASSERT_GT(victim, 0) << "rank 1 not found";
  ASSERT_EQ(kill(victim, sig), 0);
  // the timeout is 10 s; 120 s allows for the launcher's clean-up on a busy machine
  const int status = wait_for(l, 120);
  kill(victim, SIGKILL);  // a stopped rank the launcher left behind
  const std::string out = bytes_of(logs / "out.txt");
  EXPECT_NE(status, -1) << "the run hung after rank 1 got signal " << sig << ":\n" << out;
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find(expected), std::string::npos) << out;
  // the newest checkpoint stays loadable
  int newest = 0;
  for (const auto& f : fs::directory_iterator(only_run(logs))) {
    const std::string n = f.path().filename().string();
    if (n.rfind("model_", 0) == 0 && n.size() > 11 && n.substr(n.size() - 5) == ".ckpt")
      newest = std::max(newest, std::stoi(n.substr(6, n.size() - 11)));
  }
  ASSERT_GE(newest, 1);
  EXPECT_NO_THROW(load_ppo(only_run(logs) / ("model_" + std::to_string(newest) + ".ckpt"), 8));
}

// SIGUSR1 to mpirun, which forwards it to every rank: all stop at the same iteration, rank 0 saves
TEST(MpiTrain, SignalToMpirunStopsEveryRankWithACheckpoint) {
  const fs::path logs = fs::path(testing::TempDir()) / "herd_mpi_signal";
  fs::remove_all(logs);
  fs::create_directories(logs);
  const Launched l = launch(mpirun(2, "train" + kFlat + "--num_envs 8 --max_iterations 100000 --logs " + logs.string() +
                                          " save_interval=1000"),
                            logs / "out.txt", "signal" + std::to_string(getpid()));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (std::chrono::steady_clock::now() < deadline &&
         bytes_of(logs / "out.txt").find("Learning iteration 2/") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(kill(l.pid, SIGUSR1), 0);
  const int status = wait_for(l, 300);
  const std::string out = bytes_of(logs / "out.txt");
  EXPECT_EQ(status, 128 + SIGUSR1) << out;
  const size_t at = out.find("stopped after iteration ");
  ASSERT_NE(at, std::string::npos) << out;
  const int it = std::stoi(out.substr(at + 24));
  EXPECT_GE(it, 2);
  EXPECT_NO_THROW(load_ppo(only_run(logs) / ("model_" + std::to_string(it) + ".ckpt"), 8));
}

TEST(MpiTrain, KilledRankEndsTheRun) { check_lost_rank(SIGKILL, "killed", "signal 9"); }

TEST(MpiTrain, SilentRankEndsTheRunAfterTheTimeout) {
  check_lost_rank(SIGSTOP, "stopped", "no answer from the other ranks for 10 s");
}

}  // namespace
