// herd train: PPO on the locomotion task, as legged_gym's train.py (flag names kept).
//   herd train --task flat [--num_envs N] [--max_iterations K] [--seed S]
//              [--resume --load_run R --checkpoint C] [key.path=value ...]
// SIGINT / SIGTERM / SIGUSR1: a checkpoint at the end of the iteration, then exit 128 + the signal; a second: exit at once
// Under mpirun or srun: one rank of a data-parallel run (mpi/mpi_comm.h); without: one process, as before
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <cstdio>
#include <memory>

#include "base/comm.h"
#include "mpi/mpi_comm.h"
#include "rl/runner/config.h"
#include "rl/runner/train_loop.h"
#include "tools/command.h"

namespace {

struct Options {
  std::string task, config, load_run, logs = "logs", run_name;
  int num_envs = -1, max_iterations = -1, checkpoint = -1;
  long long seed = -1;
  bool resume = false, quiet = false;
  double mpi_timeout = 600;
  int mpi_check_interval = 10;
  std::vector<std::string> overrides;
};

// the first SIGINT / SIGTERM / SIGUSR1: training saves at the end of the iteration; a second exits at once
std::atomic<int> g_stop{0};

void on_signal(int sig) {
  if (g_stop.exchange(sig) != 0) {
    const char msg[] = "herd train: second signal: exiting at once, nothing saved for this iteration\n";
    [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
    ::_exit(128 + sig);
  }
  const char msg[] = "herd train: signal received: saving a checkpoint at the end of this iteration (again: exit at once)\n";
  [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
}

void catch_stop_signals() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGUSR1, &sa, nullptr);  // what mpirun forwards to every rank
}

void run(const Options& o) {
  if (o.task.empty() == o.config.empty()) throw std::invalid_argument("give exactly one of --task NAME or --config FILE");
  std::vector<std::string> ov = o.overrides;
  // legged_gym's flags are overrides of their keys, applied after the positional ones
  if (o.num_envs >= 0) ov.push_back("num_envs=" + std::to_string(o.num_envs));
  if (o.max_iterations >= 0) ov.push_back("max_iterations=" + std::to_string(o.max_iterations));
  if (o.seed >= 0) ov.push_back("seed=" + std::to_string(o.seed));
  if (!o.run_name.empty()) ov.push_back("run_name=" + o.run_name);
  const std::string file = o.task.empty() ? o.config : rl::task_config_path(o.task);
  rl::TrainOptions opt;
  opt.cfg = rl::load_train_config(file, ov);
  opt.logs_root = o.logs;
  opt.resume = o.resume;
  opt.load_run = o.load_run;
  opt.checkpoint = o.checkpoint;
  opt.out = o.quiet ? nullptr : &std::cout;
  if (!o.resume && (!o.load_run.empty() || o.checkpoint >= 0))
    throw std::invalid_argument("--load_run and --checkpoint need --resume");
  opt.stop = &g_stop;
  opt.check_interval = o.mpi_check_interval;
  // one rank of a data-parallel run under a launcher, else one process
  base::SingleComm single;
  std::unique_ptr<mpi::MpiComm> ranks;
  if (mpi::MpiComm::launched()) ranks = std::make_unique<mpi::MpiComm>(nullptr, nullptr, o.mpi_timeout);
  base::Comm& comm = ranks ? static_cast<base::Comm&>(*ranks) : single;
  opt.comm = &comm;
  const bool root = comm.rank() == 0;
  catch_stop_signals();
  try {
    const std::string dir = rl::train(opt);
    if (root) std::cout << "run folder: " << dir << "\n";
  } catch (const rl::TrainingInterrupted& e) {
    // exit status 128 + the signal, as a shell reports a process the signal ended
    std::cout.flush();
    if (root) std::cerr << "herd train: " << e.what() << "\n";
    throw CLI::RuntimeError(128 + e.stop);
  } catch (const rl::RanksAgreedError& e) {
    // every rank stopped here: rank 0 tells, each ends normally
    if (comm.size() == 1) throw;
    std::cout.flush();
    if (root) std::cerr << "herd: error: " << e.what() << "\n";
    throw CLI::RuntimeError(1);
  } catch (const std::exception& e) {
    // this rank alone: it tells and ends every rank (the others may wait for it in a collective)
    if (comm.size() == 1) throw;
    std::cout.flush();
    std::fprintf(stderr, "herd: error on rank %d of %d: %s\n", comm.rank(), comm.size(), e.what());
    std::fflush(stderr);
    comm.abort(1);
  }
}

const bool registered = tools::register_command("train", "train a locomotion policy with PPO (legged_gym's flags)", [](CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--task", o->task, "named task config (rl/tasks/<name>.yaml)");
  sub.add_option("--config", o->config, "a YAML config file of your own");
  sub.add_option("--num_envs", o->num_envs, "number of parallel envs")->check(CLI::Range(1, INT_MAX));
  sub.add_option("--max_iterations", o->max_iterations, "PPO iterations to run")->check(CLI::Range(0, INT_MAX));
  sub.add_option("--seed", o->seed, "random seed")->check(CLI::Range(0LL, LLONG_MAX));
  sub.add_option("--run_name", o->run_name, "suffix of the run folder");
  sub.add_flag("--resume", o->resume, "resume from a checkpoint (a new run folder, the iteration counter continues)");
  sub.add_option("--load_run", o->load_run, "run folder under logs/<experiment>/ to resume (default: the newest)");
  sub.add_option("--checkpoint", o->checkpoint, "iteration of model_<it>.ckpt to resume (default: the newest)")
      ->check(CLI::Range(0, INT_MAX));
  sub.add_option("--logs", o->logs, "root of the run folders")->capture_default_str();
  sub.add_flag("--quiet", o->quiet, "no per-iteration console output");
  sub.add_option("--mpi_timeout", o->mpi_timeout,
                 "under mpirun / srun: seconds a rank waits for the others in one collective before it ends the run")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub.add_option("--mpi_check_interval", o->mpi_check_interval,
                 "under mpirun / srun: every this many iterations the ranks compare their weights bit for bit (0: never)")
      ->check(CLI::Range(0, INT_MAX))->capture_default_str();
  sub.add_option("overrides", o->overrides, "config overrides key.path=value");
  sub.callback([o] { run(*o); });
});

}  // namespace
