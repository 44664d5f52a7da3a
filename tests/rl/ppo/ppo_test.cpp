// Tests of rl/ppo/ppo: loss gradient against finite differences, the KL schedule, gradient clipping,
// input checks, determinism, no heap allocation in the hot loop, and PPO solving a point-mass task.
#include "rl/ppo/ppo.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include "rl/ppo/gae.h"

// Count every heap allocation of the process (operator new ends in malloc, Eigen calls malloc):
// glibc lets a program replace malloc; these forward to glibc's own allocator.
#if !defined(__SANITIZE_ADDRESS__)
#define HERD_COUNT_MALLOC 1
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
extern "C" void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  count();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  count();
  return __libc_realloc(p, n);
}
extern "C" void* aligned_alloc(size_t al, size_t n) {
  count();
  return __libc_memalign(al, n);
}
extern "C" int posix_memalign(void** p, size_t al, size_t n) {
  count();
  *p = __libc_memalign(al, n);
  return *p ? 0 : ENOMEM;
}
#endif

namespace {

// ---- a batched control task: a 2-D point mass with velocity control reaching a random target ----
// obs = [target - p, p]; a in R^2 clipped to [-1, 1] is the velocity; p += 0.1 a;
// reward exp(-4 |target - p|^2); terminated when |p|_inf > 2; time-out after 50 steps.
struct PointMass {
  static constexpr int kObs = 4, kAct = 2, kEpisode = 50;
  int n;
  rl::Rng rng;
  std::vector<float> p, g, obs, reward, ret;
  std::vector<int> steps;
  std::vector<uint8_t> done, time_out, from_reset;
  double finished_return = 0;
  int finished = 0;

  PointMass(int num_envs, uint64_t seed)
      : n(num_envs), rng(seed), p(2 * n), g(2 * n), obs(kObs * n), reward(n), ret(n), steps(n), done(n),
        time_out(n), from_reset(n) {
    for (int j = 0; j < n; ++j) {
      reset(j);
      steps[size_t(j)] = int(rng.below(kEpisode));  // staggered episodes, as legged_gym
      from_reset[size_t(j)] = 0;
    }
    observe();
  }
  void reset(int j) {
    for (int i = 0; i < 2; ++i) {
      p[size_t(2 * j + i)] = float(rng.uniform(-1, 1));
      g[size_t(2 * j + i)] = float(rng.uniform(-1, 1));
    }
    steps[size_t(j)] = 0;
    ret[size_t(j)] = 0;
    from_reset[size_t(j)] = 1;
  }
  void observe() {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < 2; ++i) {
        obs[size_t(kObs * j + i)] = g[size_t(2 * j + i)] - p[size_t(2 * j + i)];
        obs[size_t(kObs * j + 2 + i)] = p[size_t(2 * j + i)];
      }
  }
  void step(const float* a) {
    for (int j = 0; j < n; ++j) {
      double d2 = 0;
      bool out = false;
      for (int i = 0; i < 2; ++i) {
        float& x = p[size_t(2 * j + i)];
        x += 0.1f * std::clamp(a[2 * j + i], -1.0f, 1.0f);
        d2 += std::pow(double(g[size_t(2 * j + i)] - x), 2);
        out = out || std::abs(x) > 2.0f;
      }
      reward[size_t(j)] = float(std::exp(-4.0 * d2));
      ret[size_t(j)] += reward[size_t(j)];
      const bool timed_out = ++steps[size_t(j)] >= kEpisode;
      done[size_t(j)] = uint8_t(out || timed_out);
      time_out[size_t(j)] = uint8_t(timed_out && !out);
      if (done[size_t(j)]) {
        if (from_reset[size_t(j)]) {
          finished_return += ret[size_t(j)];
          ++finished;
        }
        reset(j);
      }
    }
    observe();
  }
  double take_mean_return() {
    const double m = finished ? finished_return / finished : 0.0;
    finished_return = 0;
    finished = 0;
    return m;
  }
};

rl::PpoConfig small_config() {
  rl::PpoConfig c;
  c.actor_hidden = {64, 64};
  c.critic_hidden = {64, 64};
  c.num_threads = 1;
  return c;
}

// one PPO iteration on the point mass; returns the update's stats
rl::PpoStats iterate(rl::Ppo<float>& ppo, PointMass& env, rl::Rng& rng) {
  for (int t = 0; t < ppo.config().num_steps_per_env; ++t) {
    const float* a = ppo.act(env.obs.data(), nullptr, rng);
    env.step(a);
    ppo.process_env_step(env.reward.data(), env.done.data(), env.time_out.data());
  }
  ppo.compute_returns(env.obs.data());
  return ppo.update(rng);
}

TEST(Ppo, SolvesThePointMass) {
  // seeded and deterministic: 256 envs, 24 steps per iteration, [64, 64] networks, 30 iterations.
  // A return of 50 is unreachable (the target must first be reached); a good policy gets ~45,
  // the initial one ~12.
  for (rl::Backend backend : {rl::Backend::Eigen, rl::Backend::Onednn}) {
  rl::PpoConfig c = small_config();
  c.backend = backend;
  rl::Ppo<float> ppo(c, 256, PointMass::kObs, 0, PointMass::kAct);
  rl::Rng rng(1);
  ppo.init(rng);
  PointMass env(256, 2);
  std::vector<double> returns;
  for (int it = 0; it < 30; ++it) {
    const rl::PpoStats st = iterate(ppo, env, rng);
    ASSERT_TRUE(std::isfinite(st.value_loss) && std::isfinite(st.surrogate_loss));
    returns.push_back(env.take_mean_return());
    if (std::getenv("HERD_PPO_VERBOSE"))
      std::printf("%d %.2f kl %.4f lr %.5f std %.3f\n", it, returns.back(), st.kl, st.learning_rate, st.mean_std);
  }
  // returns[0] and [1] are ~0: no episode begun at a reset has finished yet
  const double early = returns[2];
  const double late = (returns[25] + returns[26] + returns[27] + returns[28] + returns[29]) / 5;
  std::printf("point mass, %s: mean episode return %.2f at iteration 3, %.2f over iterations 26-30\n",
              backend == rl::Backend::Onednn ? "onednn" : "eigen", early, late);
  EXPECT_LT(early, 20.0);
  EXPECT_GT(late, 38.0);
  EXPECT_LT(ppo.policy().mean_std(), 0.85);  // the policy became more certain
}
  }

// mean |mu(M o) - M mu(o)| over random observations, M the point mass's mirror y -> -y
double mirror_error(rl::Ppo<float>& ppo, const rl::Symmetry& s) {
  rl::Rng rng(77);
  const int b = 256;
  std::vector<float> o(PointMass::kObs * b), om(o.size());
  for (float& x : o) x = float(rng.uniform(-1, 1));
  for (int j = 0; j < b; ++j) s.obs.apply(o.data() + PointMass::kObs * j, om.data() + PointMass::kObs * j);
  const float* mu = ppo.act_inference(o.data(), b);
  std::vector<float> m(mu, mu + PointMass::kAct * b), mm(m.size());
  for (int j = 0; j < b; ++j) s.actions.apply(m.data() + PointMass::kAct * j, mm.data() + PointMass::kAct * j);
  const float* mu_m = ppo.act_inference(om.data(), b);
  double e = 0;
  for (int k = 0; k < PointMass::kAct * b; ++k) e += std::abs(double(mu_m[k]) - mm[size_t(k)]);
  return e / (PointMass::kAct * b);
}

TEST(Ppo, SymmetryAugmentationSolvesThePointMassSymmetrically) {
  // the point mass is symmetric under y -> -y: obs (g - p, p) and the action flip their y entries
  rl::Symmetry s;
  s.obs = {{0, 1, 2, 3}, {1, -1, 1, -1}};
  s.actions = {{0, 1}, {1, -1}};
  auto train = [&](bool augment) {
    rl::PpoConfig c = small_config();
    c.symmetry.use_data_augmentation = augment;
    auto ppo = std::make_unique<rl::Ppo<float>>(c, 256, PointMass::kObs, 0, PointMass::kAct);
    if (augment) ppo->set_symmetry(s);
    rl::Rng rng(1);
    ppo->init(rng);
    PointMass env(256, 2);
    double late = 0;
    for (int it = 0; it < 30; ++it) {
      iterate(*ppo, env, rng);
      const double r = env.take_mean_return();
      if (it >= 25) late += r / 5;
    }
    return std::make_pair(late, mirror_error(*ppo, s));
  };
  const auto [late_plain, error_plain] = train(false);
  const auto [late_sym, error_sym] = train(true);
  std::printf("point mass: return %.2f / %.2f, mirror error %.4f / %.4f (plain / augmented)\n", late_plain, late_sym,
              error_plain, error_sym);
  EXPECT_GT(late_sym, 38.0);
  EXPECT_LT(error_sym, 0.5 * error_plain);
}

TEST(Ppo, SameSeedsSameParameters) {
  auto run = [] {
    rl::Ppo<float> ppo(small_config(), 32, PointMass::kObs, 0, PointMass::kAct);
    rl::Rng rng(5);
    ppo.init(rng);
    PointMass env(32, 6);
    for (int it = 0; it < 3; ++it) iterate(ppo, env, rng);
    return std::vector<float>(ppo.policy().params().data(),
                              ppo.policy().params().data() + ppo.policy().params().size());
  };
  EXPECT_EQ(run(), run());
}

// the chunk count (ppo.num_chunks) decides the results, not the threads: 3 chunks on 1 or 2 threads of
// a pool of its own, on a shared pool of 1 or 3 threads, all threads or one, give the same bits;
// 2 chunks differ (the comparison can fail)
TEST(Ppo, ChunkCountNotThreadsDecidesTheResults) {
  auto run = [](int chunks, int threads, base::ThreadPool* pool) {
    rl::PpoConfig c = small_config();
    c.num_chunks = chunks;
    c.num_threads = threads;
    auto ppo = pool ? std::make_unique<rl::Ppo<float>>(c, 32, PointMass::kObs, 0, PointMass::kAct, *pool)
                    : std::make_unique<rl::Ppo<float>>(c, 32, PointMass::kObs, 0, PointMass::kAct);
    EXPECT_EQ(ppo->parts().count, chunks);
    rl::Rng rng(5);
    ppo->init(rng);
    PointMass env(32, 6);
    for (int it = 0; it < 3; ++it) iterate(*ppo, env, rng);
    const auto& p = ppo->policy().params();
    return std::vector<float>(p.data(), p.data() + p.size());
  };
  base::ThreadPool one(1), three(3);
  const std::vector<float> serial = run(3, 1, nullptr);
  EXPECT_EQ(run(3, 2, nullptr), serial);
  EXPECT_EQ(run(3, 1, &one), serial);
  EXPECT_EQ(run(3, 0, &three), serial);
  EXPECT_EQ(run(3, 2, &three), serial);
  EXPECT_NE(run(2, 0, &three), serial);
}

TEST(Ppo, NoHeapAllocationInTheHotLoop) {
#ifndef HERD_COUNT_MALLOC
  GTEST_SKIP() << "malloc counting is off under AddressSanitizer";
#else
  // sizes where Eigen's GEMM keeps its packing blocks on the stack (below 128 KB)
  rl::PpoConfig c = small_config();
  c.actor_hidden = {32, 32};
  c.critic_hidden = {32, 32};
  c.empirical_normalization = true;
  for (rl::Backend backend : {rl::Backend::Eigen, rl::Backend::Onednn})
  for (int threads : {1, 2}) {
  c.num_threads = threads;
  c.backend = backend;
  rl::Ppo<float> ppo(c, 64, PointMass::kObs, 0, PointMass::kAct);
  rl::Rng rng(3);
  ppo.init(rng);
  PointMass env(64, 4);
  iterate(ppo, env, rng);  // warm-up
  // the allocations of one iteration's act, process_env_step, compute_returns and update
  auto one_iteration = [&] {
    long in_loop = 0;
    for (int t = 0; t < c.num_steps_per_env; ++t) {
      g_allocations = 0;
      g_counting = true;
      const float* a = ppo.act(env.obs.data(), nullptr, rng);
      g_counting = false;
      in_loop += g_allocations;
      env.step(a);
      g_allocations = 0;
      g_counting = true;
      ppo.process_env_step(env.reward.data(), env.done.data(), env.time_out.data());
      g_counting = false;
      in_loop += g_allocations;
    }
    g_allocations = 0;
    g_counting = true;
    ppo.compute_returns(env.obs.data());
    const rl::PpoStats st = ppo.update(rng);
    g_counting = false;
    in_loop += g_allocations;
    EXPECT_EQ(st.num_updates, 20);
    return in_loop;
  };
  const long first = one_iteration(), second = one_iteration();
  if (backend == rl::Backend::Eigen) {
    EXPECT_EQ(first, 0) << threads << " thread(s)";
    EXPECT_EQ(second, 0) << threads << " thread(s)";
  } else {
    // oneDNN's execute builds its argument map on the heap inside the library at every call; Herd's code
    // allocates nothing and creates no primitive in the loop, so every iteration allocates alike
    EXPECT_EQ(second, first) << threads << " thread(s), onednn";
  }
  }
  // the counter works: a vector allocates
  g_allocations = 0;
  g_counting = true;
  std::vector<int>* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations, 2);
#endif
}

// ---- the loss gradient against central finite differences, in double ----
void check_loss_gradient(int num_critic_obs, bool clipped_value) {
  rl::PpoConfig c;
  c.actor_hidden = {6, 5};
  c.critic_hidden = {7};
  c.num_steps_per_env = 3;
  c.num_mini_batches = 2;
  c.entropy_coef = 0.05;
  c.value_loss_coef = 0.7;
  c.use_clipped_value_loss = clipped_value;
  c.num_threads = 1;
  const int N = 4, no = 3, na = 2;
  rl::Ppo<double> ppo(c, N, no, num_critic_obs, na);
  rl::Rng rng(21);
  ppo.init(rng);
  const int nc = num_critic_obs ? num_critic_obs : no;
  std::vector<double> obs(no * N), cobs(nc * N), rew(N);
  std::vector<uint8_t> done(N), to(N);
  for (int t = 0; t < 3; ++t) {
    for (double& x : obs) x = rng.normal();
    for (double& x : cobs) x = rng.normal();
    ppo.act(obs.data(), num_critic_obs ? cobs.data() : nullptr, rng);
    for (int j = 0; j < N; ++j) {
      rew[size_t(j)] = 3 * rng.normal();
      done[size_t(j)] = rng.uniform() < 0.3;
      to[size_t(j)] = done[size_t(j)] && rng.uniform() < 0.5;
    }
    ppo.process_env_step(rew.data(), done.data(), to.data());
  }
  for (double& x : cobs) x = rng.normal();
  ppo.compute_returns(num_critic_obs ? cobs.data() : obs.data());
  // move the policy away from the one that collected the data, so that clipping engages
  rl::VecX<double>& p = ppo.policy().params();
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] += (i < ppo.policy().critic_offset() ? 0.1 : 0.5) * rng.normal();
  for (int i = 0; i < na; ++i) ppo.policy().std()[i] = 0.6 + 0.3 * i;
  rl::Minibatch<double> mb = ppo.storage().make_minibatch(2);
  ppo.storage().shuffle(rng, 2);
  ppo.storage().gather(0, 2, mb);

  // both branches of both clips occur in this minibatch
  const double* mu = ppo.policy().actor().forward(mb.obs.data(), mb.size);
  int ratio_clipped = 0, value_clipped = 0;
  for (int j = 0; j < mb.size; ++j) {
    const double r = std::exp(rl::gaussian_log_prob(mb.actions.data() + na * j, mu + na * j, ppo.policy().std(), na) -
                              mb.old_log_prob[j]);
    ratio_clipped += (r < 0.8 || r > 1.2);
  }
  const double* v = ppo.policy().critic().forward(mb.critic_input(), mb.size);
  for (int j = 0; j < mb.size; ++j) value_clipped += std::abs(v[j] - mb.old_values[j]) > 0.2;
  EXPECT_GT(ratio_clipped, 0);
  EXPECT_LT(ratio_clipped, mb.size);
  EXPECT_GT(value_clipped, 0);
  EXPECT_LT(value_clipped, mb.size);

  ppo.loss_and_grad(mb);
  const rl::VecX<double> grad = ppo.policy().grads();
  const double h = 1e-6;
  double worst = 0, largest = 0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    const double p0 = p[i];
    p[i] = p0 + h;
    const double lp = ppo.loss_and_grad(mb).total;
    p[i] = p0 - h;
    const double lm = ppo.loss_and_grad(mb).total;
    p[i] = p0;
    const double fd = (lp - lm) / (2 * h);
    worst = std::max(worst, std::abs(fd - grad[i]));
    largest = std::max(largest, std::abs(fd));
  }
  EXPECT_GT(largest, 1e-2);
  EXPECT_LT(worst, 1e-7 * std::max(1.0, largest)) << "largest gradient " << largest;
}

TEST(PpoLoss, GradientMatchesFiniteDifferences) { check_loss_gradient(0, true); }
TEST(PpoLoss, GradientWithCriticObservations) { check_loss_gradient(5, true); }
TEST(PpoLoss, GradientWithPlainValueLoss) { check_loss_gradient(0, false); }

TEST(PpoLoss, TermsAtTheCollectingPolicy) {
  // at the policy that collected the data: ratio 1, KL ~ 0, surrogate = -mean(advantage)
  rl::PpoConfig c = small_config();
  c.num_steps_per_env = 4;
  c.num_mini_batches = 1;
  rl::Ppo<double> ppo(c, 8, 3, 0, 2);
  rl::Rng rng(2);
  ppo.init(rng);
  std::vector<double> obs(24), rew(8);
  std::vector<uint8_t> done(8, 0);
  for (int t = 0; t < 4; ++t) {
    for (double& x : obs) x = rng.normal();
    for (double& x : rew) x = rng.normal();
    ppo.act(obs.data(), nullptr, rng);
    ppo.process_env_step(rew.data(), done.data(), nullptr);
  }
  ppo.compute_returns(obs.data());
  rl::Minibatch<double> mb = ppo.storage().make_minibatch(1);
  ppo.storage().shuffle(rng, 1);
  ppo.storage().gather(0, 1, mb);
  const rl::LossTerms l = ppo.loss_and_grad(mb);
  EXPECT_NEAR(l.surrogate, -mb.advantages.mean(), 1e-12);
  EXPECT_NEAR(l.kl, 2 * std::log(1 + 1e-5), 1e-12);
  EXPECT_NEAR(l.entropy, 2 * (0.5 + 0.5 * std::log(2 * M_PI)), 1e-12);
  // returns = values + advantages before normalization: value loss is the mean squared GAE
  EXPECT_GT(l.value, 0.0);
  // batch-normalized advantages: mean 0, unbiased std 1
  const rl::VecX<double>& a = ppo.storage().advantages;
  EXPECT_NEAR(a.mean(), 0.0, 1e-12);
  EXPECT_NEAR(std::sqrt((a.array() - a.mean()).square().sum() / double(a.size() - 1)), 1.0, 1e-7);
}

TEST(PpoSchedule, AdaptiveLearningRate) {
  rl::PpoConfig c;  // desired KL 0.01, factor 1.5, lr in [1e-5, 1e-2]
  EXPECT_DOUBLE_EQ(rl::adapt_learning_rate(c, 1e-3, 0.03), 1e-3 / 1.5);
  EXPECT_DOUBLE_EQ(rl::adapt_learning_rate(c, 1e-3, 0.001), 1.5e-3);
  EXPECT_EQ(rl::adapt_learning_rate(c, 1e-3, 0.01), 1e-3);    // inside [0.005, 0.02]
  EXPECT_EQ(rl::adapt_learning_rate(c, 1e-3, 0.02), 1e-3);    // boundary: not above 2 KL*
  EXPECT_EQ(rl::adapt_learning_rate(c, 1e-3, 0.005), 1e-3);   // boundary: not below KL* / 2
  EXPECT_EQ(rl::adapt_learning_rate(c, 1e-3, 0.0), 1e-3);     // rsl_rl: only for KL > 0
  EXPECT_EQ(rl::adapt_learning_rate(c, 1.2e-5, 0.5), 1e-5);   // floor
  EXPECT_EQ(rl::adapt_learning_rate(c, 9e-3, 1e-4), 1e-2);    // ceiling
  c.schedule = rl::LrSchedule::Fixed;
  EXPECT_EQ(rl::adapt_learning_rate(c, 1e-3, 0.5), 1e-3);
}

TEST(PpoSchedule, UpdateMovesTheLearningRate) {
  // a huge lr makes the KL explode: the schedule must bring the lr down
  rl::PpoConfig c = small_config();
  c.learning_rate = 1e-2;
  rl::Ppo<float> ppo(c, 64, PointMass::kObs, 0, PointMass::kAct);
  rl::Rng rng(8);
  ppo.init(rng);
  PointMass env(64, 9);
  const rl::PpoStats st = iterate(ppo, env, rng);
  EXPECT_GT(st.kl, 0.02);
  EXPECT_LT(st.learning_rate, 1e-2);
  EXPECT_GE(st.learning_rate, 1e-5);
  EXPECT_EQ(ppo.iteration(), 1);
  EXPECT_EQ(ppo.storage().step(), 0);
  c.schedule = rl::LrSchedule::Fixed;
  rl::Ppo<float> fixed(c, 64, PointMass::kObs, 0, PointMass::kAct);
  fixed.init(rng);
  EXPECT_EQ(iterate(fixed, env, rng).learning_rate, 1e-2);
}

TEST(PpoClip, GradNormAsTorch) {
  std::vector<double> a{3.0}, b{4.0};
  EXPECT_DOUBLE_EQ(rl::clip_grad_norm(std::span<double>(a), std::span<double>(b), 1.0), 5.0);
  EXPECT_NEAR(a[0], 3.0 / (5.0 + 1e-6), 1e-15);
  EXPECT_NEAR(b[0], 4.0 / (5.0 + 1e-6), 1e-15);
  std::vector<double> small{0.3, 0.4};
  rl::clip_grad_norm(std::span<double>(small), std::span<double>(), 1.0);
  EXPECT_EQ(small[0], 0.3);
  EXPECT_EQ(small[1], 0.4);
}

TEST(PpoInput, BadCallsAndValuesAreErrors) {
  rl::PpoConfig c = small_config();
  c.num_steps_per_env = 1;
  c.num_mini_batches = 1;
  rl::Ppo<float> ppo(c, 2, 2, 0, 1);
  rl::Rng rng(1);
  ppo.init(rng);
  std::vector<float> obs{0, 1, 2, 3}, rew{1, 1};
  std::vector<uint8_t> done{0, 1}, to{0, 1}, bad_to{1, 0};
  EXPECT_THROW(ppo.update(rng), std::logic_error);
  obs[3] = std::nanf("");
  EXPECT_THROW(ppo.act(obs.data(), nullptr, rng), std::invalid_argument);
  obs[3] = 3;
  ppo.act(obs.data(), nullptr, rng);
  EXPECT_THROW(ppo.process_env_step(rew.data(), done.data(), bad_to.data()), std::invalid_argument);
  rew[0] = INFINITY;
  EXPECT_THROW(ppo.process_env_step(rew.data(), done.data(), to.data()), std::invalid_argument);
  rew[0] = 1;
  ppo.process_env_step(rew.data(), done.data(), to.data());
  EXPECT_THROW(ppo.act(obs.data(), nullptr, rng), std::logic_error);  // storage full
  ppo.compute_returns(obs.data());
  EXPECT_NO_THROW(ppo.update(rng));
  rl::PpoConfig bad = c;
  bad.clip_param = -1;
  EXPECT_THROW(rl::Ppo<float>(bad, 2, 2, 0, 1), std::invalid_argument);
  rl::Ppo<float> critic(c, 2, 2, 3, 1);
  EXPECT_THROW(critic.act(obs.data(), nullptr, rng), std::invalid_argument);  // critic obs missing
}

TEST(PpoInput, TimeOutRewardIsBootstrapped) {
  rl::PpoConfig c = small_config();
  c.num_steps_per_env = 2;
  c.gamma = 0.9;
  rl::Ppo<double> ppo(c, 2, 2, 0, 1);
  rl::Rng rng(1);
  ppo.init(rng);
  std::vector<double> obs{0.1, 0.2, -0.3, 0.4}, rew{1, 1};
  std::vector<uint8_t> done{1, 1}, to{0, 1};
  ppo.act(obs.data(), nullptr, rng);
  ppo.process_env_step(rew.data(), done.data(), to.data());
  const auto& s = ppo.storage();
  EXPECT_EQ(s.rewards[0], 1.0);                          // terminated: no bootstrap
  EXPECT_DOUBLE_EQ(s.rewards[1], 1.0 + 0.9 * s.values[1]);  // timed out: + gamma V(s)
}

}  // namespace
