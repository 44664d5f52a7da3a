// The PPO benchmark of herd bench --ppo: updates, products alone and the FMA loop, interleaved.
#include "tools/support/ppo_bench.h"

#include <immintrin.h>

#include <fmt/format.h>

#include <memory>
#include <stdexcept>

#include "base/thread_pool.h"
#include "rl/ppo/onednn.h"
#include "rl/ppo/ppo.h"
#include "tools/support/bench.h"

namespace tools {

namespace {

constexpr int kActions = 12;

struct Network {
  int obs;
  std::vector<int> hidden;
};

Network network(const std::string& name) {
  if (name == "flat") return {48, {128, 128, 128}};
  if (name == "exp_c") return {323, {512, 256, 128}};
  throw std::invalid_argument("herd bench --ppo: unknown network '" + name + "' (flat or exp_c)");
}

std::vector<int> layer_sizes(int in, const std::vector<int>& hidden, int out) {
  std::vector<int> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}

// flops of one b-sample minibatch through an MLP: forward 2 b in out per layer, the weight gradient
// as much, the input gradient as much for every layer but the first
double products_flop(const std::vector<int>& sizes, int b) {
  double f = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) f += (l == 0 ? 2.0 : 3.0) * 2.0 * b * sizes[l] * sizes[l + 1];
  return f;
}

// the FMA loop on every thread of pool: 12 independent chains of fused multiply-adds per thread
double fma_loop(base::ThreadPool& pool, long iters, double& cpu_s) {
  auto job = [iters](int, int, int) {
#if defined(__AVX512F__)
    __m512 a[12];
    for (int i = 0; i < 12; ++i) a[i] = _mm512_set1_ps(1.0f + float(i) * 1e-7f);
    const __m512 b = _mm512_set1_ps(0.999999f), c = _mm512_set1_ps(1e-7f);
    for (long k = 0; k < iters; ++k)
      for (int i = 0; i < 12; ++i) a[i] = _mm512_fmadd_ps(a[i], b, c);
    float sum = 0;
    for (int i = 0; i < 12; ++i) sum += _mm512_reduce_add_ps(a[i]);
#else
    __m256 a[12];
    for (int i = 0; i < 12; ++i) a[i] = _mm256_set1_ps(1.0f + float(i) * 1e-7f);
    const __m256 b = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-7f);
    for (long k = 0; k < iters; ++k)
      for (int i = 0; i < 12; ++i) a[i] = _mm256_fmadd_ps(a[i], b, c);
    float sum = 0;
    alignas(32) float v[8];
    for (int i = 0; i < 12; ++i) {
      _mm256_store_ps(v, a[i]);
      for (float x : v) sum += x;
    }
#endif
    volatile float sink = sum;
    (void)sink;
  };
  const double w0 = wall_seconds(), c0 = cpu_seconds();
  pool.run(pool.size(), job);
  cpu_s = cpu_seconds() - c0;
  return wall_seconds() - w0;
}

constexpr int kLanes =
#if defined(__AVX512F__)
    16;
#else
    8;
#endif

// the products of one minibatch of an MLP alone, cut into the chunks on the pool, on preallocated buffers
class Products {
 public:
  Products(const std::vector<int>& sizes, int b, rl::Backend backend, const rl::Parts& parts)
      : sizes_(sizes), b_(b), backend_(backend), parts_(parts) {
    rl::Rng rng(7);
    for (size_t l = 0; l + 1 < sizes.size(); ++l) {
      const int in = sizes[l], out = sizes[l + 1];
      auto rnd = [&](Eigen::Index n) {
        rl::VecX<float> v(n);
        for (float& x : v) x = float(rng.uniform(-0.5, 0.5));
        return v;
      };
      x_.push_back(rnd(Eigen::Index(in) * b));
      w_.push_back(rnd(Eigen::Index(out) * in));
      bias_.push_back(rl::VecX<float>::Zero(out));
      y_.push_back(rl::VecX<float>::Zero(Eigen::Index(out) * b));
      dx_.push_back(rl::VecX<float>::Zero(Eigen::Index(in) * b));
      dw_.push_back(rl::MatX<float>::Zero(Eigen::Index(out) * in, parts.count));
    }
    if (backend == rl::Backend::Onednn) {
      dnnl_ = std::make_unique<rl::OnednnMlp>(sizes, parts.count);
      dnnl_->prepare(b, parts.count);
    }
  }

  void run() {
    auto job = [this](int k, int count) {
      int c0, c1;
      rl::split_range(b_, k, count, c0, c1);
      const int n = c1 - c0;
      if (n == 0) return;
      for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
        const int in = sizes_[l], out = sizes_[l + 1];
        const float* x = x_[l].data() + Eigen::Index(c0) * in;
        float* y = y_[l].data() + Eigen::Index(c0) * out;
        float* dx = dx_[l].data() + Eigen::Index(c0) * in;
        float* dw = dw_[l].col(k).data();
        if (dnnl_) {
          dnnl_->forward(int(l), k, n, x, w_[l].data(), bias_[l].data(), y);
          dnnl_->weight_grad(int(l), k, n, x, y, dw);
          if (l > 0) dnnl_->input_grad(int(l), k, n, y, w_[l].data(), dx);
        } else {
          rl::CMapMat<float> X(x, in, n), W(w_[l].data(), out, in);
          Eigen::Map<rl::MatX<float>> Y(y, out, n), dX(dx, in, n), dW(dw, out, in);
          Y.noalias() = W * X;
          dW.noalias() += Y * X.transpose();
          if (l > 0) dX.noalias() = W.transpose() * Y;
        }
      }
    };
    parts_.run(job);
  }

  const char* kernel() const { return dnnl_ ? dnnl_->kernel(b_ / parts_.count) : ""; }

 private:
  std::vector<int> sizes_;
  int b_;
  rl::Backend backend_;
  rl::Parts parts_;
  std::vector<rl::VecX<float>> x_, w_, bias_, y_, dx_;
  std::vector<rl::MatX<float>> dw_;
  std::unique_ptr<rl::OnednnMlp> dnnl_;
};


const char* name(rl::Backend b) { return b == rl::Backend::Onednn ? "onednn" : "eigen"; }

}  // namespace

double PpoBenchReport::peak(int threads) const {
  for (const auto& [t, g] : fma_gflops)
    if (t == threads) return g;
  return 0;
}

double PpoBenchReport::cpu_peak(int threads) const {
  for (const auto& [t, g] : fma_cpu_gflops)
    if (t == threads) return g;
  return 0;
}

PpoBenchReport run_ppo_bench(const PpoBenchOptions& o, const std::function<void(const std::string&)>& progress) {
  if (o.repeats < 1 || o.epochs < 1 || o.num_envs < 1) throw std::invalid_argument("herd bench --ppo: repeats, epochs and envs must be >= 1");
  PpoBenchReport r;
  for (int threads : o.threads) {
    base::ThreadPool pool(threads);
    // the FMA loop's GFLOP/s on these threads: ~0.2 s a repetition on a free core
    const long iters = 20000000;
    const double flop = double(threads) * 2.0 * kLanes * 12 * double(iters);
    std::vector<double> fma, fma_cpu;
    auto peak = [&] {
      double cpu = 0;
      const double wall = fma_loop(pool, iters, cpu);
      fma.push_back(flop / wall / 1e9);
      fma_cpu.push_back(flop / cpu / 1e9);
    };
    for (const std::string& net : o.networks) {
      const Network nw = network(net);
      struct Cell {
        rl::Backend backend;
        std::unique_ptr<rl::Ppo<float>> ppo;
        std::unique_ptr<Products> actor, critic;
        std::vector<double> wall, cpu, gwall, gcpu;
      };
      std::vector<Cell> cells;
      rl::Rng rng(1);
      for (rl::Backend b : o.backends) {
        rl::PpoConfig cfg;
        cfg.actor_hidden = cfg.critic_hidden = nw.hidden;
        cfg.num_learning_epochs = o.epochs;
        cfg.num_threads = threads;
        cfg.backend = b;
        Cell c{b, std::make_unique<rl::Ppo<float>>(cfg, o.num_envs, nw.obs, 0, kActions, pool), nullptr, nullptr, {}, {}, {}, {}};
        rl::Rng init(1);
        c.ppo->init(init);
        const int mb = o.num_envs * cfg.num_steps_per_env / cfg.num_mini_batches;
        c.actor = std::make_unique<Products>(layer_sizes(nw.obs, nw.hidden, kActions), mb, b, c.ppo->parts());
        c.critic = std::make_unique<Products>(layer_sizes(nw.obs, nw.hidden, 1), mb, b, c.ppo->parts());
        if (b == rl::Backend::Onednn && net == "exp_c") r.kernel = c.actor->kernel();
        cells.push_back(std::move(c));
      }
      std::vector<float> obs(size_t(nw.obs) * o.num_envs), rew(size_t(o.num_envs));
      std::vector<uint8_t> done(size_t(o.num_envs));
      for (int rep = 0; rep < o.repeats; ++rep) {
        peak();
        for (Cell& c : cells) {
          fill_ppo_rollout(*c.ppo, rng, obs, rew, done);
          double w0 = wall_seconds(), c0 = cpu_seconds();
          c.ppo->update(rng);
          c.wall.push_back(wall_seconds() - w0);
          c.cpu.push_back(cpu_seconds() - c0);
          w0 = wall_seconds();
          c0 = cpu_seconds();
          c.actor->run();
          c.critic->run();
          c.gwall.push_back(wall_seconds() - w0);
          c.gcpu.push_back(cpu_seconds() - c0);
        }
      }
      for (Cell& c : cells) {
        PpoBenchRow row;
        row.network = net;
        row.backend = c.backend;
        row.threads = threads;
        row.update_s = median(c.wall);
        row.update_cpu_s = median(c.cpu);
        row.gemm_s = median(c.gwall);
        row.gemm_cpu_s = median(c.gcpu);
        const int mb = o.num_envs * c.ppo->config().num_steps_per_env / c.ppo->config().num_mini_batches;
        row.gemm_gflop = (products_flop(layer_sizes(nw.obs, nw.hidden, kActions), mb) +
                          products_flop(layer_sizes(nw.obs, nw.hidden, 1), mb)) / 1e9;
        row.update_gflop = row.gemm_gflop * o.epochs * c.ppo->config().num_mini_batches;
        r.rows.push_back(row);
        if (progress)
          progress(fmt::format("ppo {} {} {} thread(s): update {:.3f} s, products {:.4f} s", net, name(c.backend),
                               threads, row.update_s, row.gemm_s));
      }
    }
    r.fma_gflops.emplace_back(threads, median(fma));
    r.fma_cpu_gflops.emplace_back(threads, median(fma_cpu));
  }
  return r;
}

std::string ppo_bench_table(const PpoBenchReport& r) {
  std::string s = fmt::format("{:<7} {:<7} {:>7} {:>10} {:>8} {:>6} {:>10} {:>8} {:>6} {:>9} {:>8}\n", "network",
                              "backend", "threads", "update s", "GFLOP/s", "peak", "products s", "GFLOP/s", "peak",
                              "cpu peak", "/ eigen");
  for (const PpoBenchRow& row : r.rows) {
    double eigen_s = 0;
    for (const PpoBenchRow& e : r.rows)
      if (e.network == row.network && e.threads == row.threads && e.backend == rl::Backend::Eigen) eigen_s = e.update_s;
    const double peak = r.peak(row.threads), cpu_peak = r.cpu_peak(row.threads);
    s += fmt::format("{:<7} {:<7} {:>7} {:>10.3f} {:>8.1f} {:>6.2f} {:>10.4f} {:>8.1f} {:>6.2f} {:>9.2f} {:>8}\n",
                     row.network, name(row.backend), row.threads, row.update_s, row.gflops(), row.gflops() / peak,
                     row.gemm_s, row.gemm_gflops(), row.gemm_gflops() / peak,
                     row.gemm_gflop / row.gemm_cpu_s / cpu_peak,
                     eigen_s > 0 ? fmt::format("{:.2f}", row.update_s / eigen_s) : "");
  }
  for (const auto& [t, g] : r.fma_gflops)
    s += fmt::format("FMA loop, {} thread(s): {:.1f} GFLOP/s ({:.1f} per CPU second)\n", t, g, r.cpu_peak(t));
  if (!r.kernel.empty()) s += "oneDNN kernel: " + r.kernel + "\n";
  return s;
}

nlohmann::json ppo_bench_json(const PpoBenchReport& r) {
  nlohmann::json rows = nlohmann::json::array(), fma = nlohmann::json::array();
  for (const PpoBenchRow& row : r.rows) {
    const double peak = r.peak(row.threads), cpu_peak = r.cpu_peak(row.threads);
    rows.push_back({{"network", row.network},
                    {"backend", name(row.backend)},
                    {"threads", row.threads},
                    {"update_s", row.update_s},
                    {"gflops", row.gflops()},
                    {"peak_fraction", row.gflops() / peak},
                    {"update_cpu_s", row.update_cpu_s},
                    {"cpu_peak_fraction", row.update_gflop / row.update_cpu_s / cpu_peak},
                    {"update_gflop", row.update_gflop},
                    {"gemm_s", row.gemm_s},
                    {"gemm_gflops", row.gemm_gflops()},
                    {"gemm_peak_fraction", row.gemm_gflops() / peak},
                    {"gemm_cpu_s", row.gemm_cpu_s},
                    {"gemm_cpu_peak_fraction", row.gemm_gflop / row.gemm_cpu_s / cpu_peak}});
  }
  for (const auto& [t, g] : r.fma_gflops) fma.push_back({{"threads", t}, {"gflops", g}, {"cpu_gflops", r.cpu_peak(t)}});
  return {{"ppo", rows}, {"fma_peak", fma}, {"onednn_kernel", r.kernel}};
}

void fill_ppo_rollout(rl::Ppo<float>& ppo, rl::Rng& rng, std::vector<float>& obs, std::vector<float>& rew, std::vector<uint8_t>& done) {
  for (int t = 0; t < ppo.config().num_steps_per_env; ++t) {
    for (float& x : obs) x = float(rng.normal());
    ppo.act(obs.data(), nullptr, rng);
    for (size_t j = 0; j < rew.size(); ++j) {
      rew[j] = float(rng.normal());
      done[j] = rng.uniform() < 0.02;
    }
    ppo.process_env_step(rew.data(), done.data(), done.data());
  }
  ppo.compute_returns(obs.data());
}

}  // namespace tools
