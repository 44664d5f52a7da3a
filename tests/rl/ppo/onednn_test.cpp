// Tests of rl/ppo/onednn: oneDNN's forward and per-layer gradients match Eigen's (the reference), the
// chunks give the same bits on any thread count, and oneDNN's OpenMP runtime starts no thread.
#include "rl/ppo/onednn.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <utility>
#include <vector>

#include "rl/ppo/mlp.h"

namespace {

struct MlpResult {
  std::vector<float> y, grads;
};

// forward and backward of an MLP of these sizes on fixed data, cut into `chunks` on `threads` of pool
MlpResult run_mlp(const std::vector<int>& sizes, int b, rl::Backend backend, base::ThreadPool& pool, int chunks, int threads) {
  rl::VecX<float> params = rl::VecX<float>::Zero(rl::Mlp<float>::param_count(sizes)), grads = params;
  rl::Mlp<float> m(sizes, params.data(), grads.data(), b, backend);
  m.set_parts({&pool, chunks, threads});
  rl::Rng rng(3);
  m.init_default(rng);
  rl::VecX<float> x(Eigen::Index(sizes.front()) * b), d(Eigen::Index(sizes.back()) * b);
  for (float& v : x) v = float(rng.normal());
  for (float& v : d) v = float(rng.normal());
  const float* y = m.forward(x.data(), b);
  MlpResult r;
  r.y.assign(y, y + Eigen::Index(sizes.back()) * b);
  m.backward(x.data(), d.data(), b);
  r.grads.assign(grads.data(), grads.data() + grads.size());
  return r;
}

// |a - b| / |b| over [begin, end)
double rel_err(const std::vector<float>& a, const std::vector<float>& b, size_t begin, size_t end) {
  double num = 0, den = 0;
  for (size_t i = begin; i < end; ++i) {
    num += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    den += double(b[i]) * b[i];
  }
  return std::sqrt(num) / std::sqrt(den);
}

// per layer, W's and b's gradients of oneDNN within 1e-5 of Eigen's, relative to the gradient's norm;
// the flat and experiment C actor shapes and an odd one, batches that do not divide into the chunks
TEST(Onednn, GradientsMatchEigenPerLayer) {
  base::ThreadPool pool(2);
  for (const auto& [sizes, b] : {std::pair<std::vector<int>, int>{{48, 128, 128, 128, 12}, 1000},
                                 {{323, 512, 256, 128, 1}, 777}, {{37, 64, 48, 5}, 301}}) {
    const MlpResult eigen = run_mlp(sizes, b, rl::Backend::Eigen, pool, 3, 0);
    const MlpResult dnnl = run_mlp(sizes, b, rl::Backend::Onednn, pool, 3, 0);
    EXPECT_LT(rel_err(dnnl.y, eigen.y, 0, eigen.y.size()), 1e-5) << "forward of " << sizes.front();
    size_t off = 0;
    for (size_t l = 0; l + 1 < sizes.size(); ++l) {
      const size_t nw = size_t(sizes[l + 1]) * sizes[l], nb = size_t(sizes[l + 1]);
      EXPECT_LT(rel_err(dnnl.grads, eigen.grads, off, off + nw), 1e-5) << "dW of layer " << l << " of " << sizes.front();
      EXPECT_LT(rel_err(dnnl.grads, eigen.grads, off + nw, off + nw + nb), 1e-5) << "db of layer " << l;
      off += nw + nb;
    }
    ASSERT_EQ(off, eigen.grads.size());
    // the comparison can fail: other data give other gradients
    EXPECT_GT(rel_err(dnnl.grads, run_mlp(sizes, b - 1, rl::Backend::Eigen, pool, 3, 0).grads, 0, off), 1e-3);
  }
}

// the chunk count decides the bits, not the threads: 1 and 2 threads give the same outputs and gradients
TEST(Onednn, ChunksGiveTheSameBitsOnAnyThreadCount) {
  base::ThreadPool pool(2);
  const std::vector<int> sizes{48, 128, 128, 128, 12};
  const MlpResult one = run_mlp(sizes, 900, rl::Backend::Onednn, pool, 8, 1);
  const MlpResult two = run_mlp(sizes, 900, rl::Backend::Onednn, pool, 8, 2);
  EXPECT_EQ(one.y, two.y);
  EXPECT_EQ(one.grads, two.grads);
}

// oneDNN runs each chunk's call on the pool's thread: libgomp starts no team (no spinning workers)
TEST(Onednn, StartsNoOpenMpThread) {
  base::ThreadPool pool(2);
  auto threads = [] {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
    return n;
  };
  const int before = threads();
  run_mlp({323, 512, 256, 128, 12}, 2000, rl::Backend::Onednn, pool, 8, 2);
  EXPECT_EQ(threads(), before);
}

TEST(Onednn, DoubleIsRefused) {
  rl::VecX<double> p = rl::VecX<double>::Zero(rl::Mlp<double>::param_count({3, 4, 2})), g = p;
  EXPECT_THROW(rl::Mlp<double>({3, 4, 2}, p.data(), g.data(), 8, rl::Backend::Onednn), std::invalid_argument);
}

}  // namespace
