// herd bench --ppo: one PPO update of the flat and experiment C networks on each backend, the same
// minibatch's matrix products alone, and an FMA loop on the same threads as the machine's peak, in
// one run, interleaved repetition by repetition, medians reported.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rl/ppo/config.h"
#include "rl/ppo/ppo.h"

namespace tools {

struct PpoBenchOptions {
  std::vector<std::string> networks{"flat", "exp_c"};  // flat: [128, 128, 128], 48 obs; exp_c: [512, 256, 128], 323 obs
  std::vector<rl::Backend> backends{rl::Backend::Eigen, rl::Backend::Onednn};
  std::vector<int> threads{1, 2};
  int num_envs = 4096;  // x 24 steps / 4 minibatches = 24,576-sample minibatches
  int epochs = 5;       // learning epochs of the timed update
  int repeats = 3;      // timed repetitions (medians reported)
};

// one (network, backend, threads): medians over the repetitions
struct PpoBenchRow {
  std::string network;
  rl::Backend backend = rl::Backend::Eigen;
  int threads = 0;
  double update_s = 0, update_cpu_s = 0;  // one update (epochs x 4 minibatches): wall and process CPU time
  double update_gflop = 0;                // the update's products: forward, weight and input gradients
  double gemm_s = 0, gemm_cpu_s = 0;      // the products of one minibatch alone
  double gemm_gflop = 0;
  double gflops() const { return update_gflop / update_s; }
  double gemm_gflops() const { return gemm_gflop / gemm_s; }
};

struct PpoBenchReport {
  std::vector<PpoBenchRow> rows;
  std::vector<std::pair<int, double>> fma_gflops;      // threads -> the FMA loop's GFLOP/s, wall clock (median)
  std::vector<std::pair<int, double>> fma_cpu_gflops;  // threads -> GFLOP per process CPU second (per core)
  std::string kernel;                                  // oneDNN's kernel of the exp_c forward product
  double peak(int threads) const;                      // fma_gflops of that thread count
  double cpu_peak(int threads) const;
};

PpoBenchReport run_ppo_bench(const PpoBenchOptions& o, const std::function<void(const std::string&)>& progress);

// the table of stdout: per row seconds, GFLOP/s and fraction of the FMA peak, update and products alone,
// and each oneDNN row's time over the Eigen row's
std::string ppo_bench_table(const PpoBenchReport& r);

// {"ppo": [{network, backend, threads, update_s, gflops, peak_fraction, gemm_s, gemm_gflops,
//  gemm_peak_fraction, update_cpu_s, cpu_peak_fraction, ...}], "fma_peak": [{threads, gflops, cpu_gflops}]}
nlohmann::json ppo_bench_json(const PpoBenchReport& r);

// fills PPO's storage with a rollout of random observations, rewards and dones (no env)
void fill_ppo_rollout(rl::Ppo<float>& ppo, rl::Rng& rng, std::vector<float>& obs, std::vector<float>& rew,
                      std::vector<uint8_t>& done);

}  // namespace tools
