// Google Benchmark of one PPO update (5 epochs x 4 minibatches) on 4096 envs x 24 steps:
// rough ([512, 256, 128], obs 323) and flat ([128, 128, 128], obs 48) networks, 12 actions, 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "rl/ppo/ppo.h"
#include "tools/support/ppo_bench.h"

namespace {


constexpr int kNumEnvs = 4096;

bool rough(const benchmark::State& state) { return state.range(0) == 1; }
int num_obs(const benchmark::State& state) { return rough(state) ? 323 : 48; }

// the PPO of a benchmark's arguments (rough or flat network, thread count), initialized from rng
std::unique_ptr<rl::Ppo<float>> make_ppo(const benchmark::State& state, rl::Rng& rng) {
  rl::PpoConfig cfg;
  cfg.actor_hidden = cfg.critic_hidden = rough(state) ? std::vector<int>{512, 256, 128} : std::vector<int>{128, 128, 128};
  cfg.num_threads = int(state.range(1));
  auto ppo = std::make_unique<rl::Ppo<float>>(cfg, kNumEnvs, num_obs(state), 0, 12);
  ppo->init(rng);
  return ppo;
}

void set_label(benchmark::State& state, const rl::Ppo<float>& ppo) {
  state.SetLabel(std::string(rough(state) ? "rough" : "flat") + ", " + std::to_string(ppo.parts().used_threads()) + " thread(s)");
}

void BM_PpoUpdate(benchmark::State& state) {
  rl::Rng rng(1);
  const auto p = make_ppo(state, rng);
  rl::Ppo<float>& ppo = *p;
  const int num_envs = kNumEnvs;
  std::vector<float> obs(size_t(num_obs(state)) * num_envs), rew(num_envs);
  std::vector<uint8_t> done(num_envs);
  for (auto _ : state) {
    state.PauseTiming();
    tools::fill_ppo_rollout(ppo, rng, obs, rew, done);
    state.ResumeTiming();
    const rl::PpoStats st = ppo.update(rng);
    benchmark::DoNotOptimize(st.value_loss);
  }
  set_label(state, ppo);
}

void BM_PpoAct(benchmark::State& state) {
  // one act() on 4096 envs (policy + value forward, sampling), storage recycled
  rl::Rng rng(1);
  const auto p = make_ppo(state, rng);
  rl::Ppo<float>& ppo = *p;
  std::vector<float> obs(size_t(num_obs(state)) * kNumEnvs, 0.1f);
  for (auto _ : state) {
    if (ppo.storage().full()) ppo.storage().clear();
    const float* a = ppo.act(obs.data(), nullptr, rng);
    benchmark::DoNotOptimize(a);
    ppo.storage().add_step();
  }
  set_label(state, ppo);
}

}  // namespace

BENCHMARK(BM_PpoUpdate)->ArgsProduct({{1, 0}, {1, 2}})->Unit(benchmark::kMillisecond)->Iterations(1)
    ->Repetitions(3)->ReportAggregatesOnly(true)->UseRealTime();
BENCHMARK(BM_PpoAct)->ArgsProduct({{1, 0}, {1, 2}})->Unit(benchmark::kMillisecond)->Repetitions(3)
    ->ReportAggregatesOnly(true)->UseRealTime();

BENCHMARK_MAIN();
