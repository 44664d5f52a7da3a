// Linear + ELU layers: forward keeps each layer's output; backward recovers elu' from it.
#include "rl/ppo/mlp.h"

#include "rl/ppo/parallel.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rl {

void set_num_threads(int n) {
  if (n < 1) throw std::invalid_argument("rl::set_num_threads: n = " + std::to_string(n) + " must be >= 1");
  ThreadPool::instance().set_threads(n);
}

int num_threads() { return ThreadPool::instance().threads(); }

template <class S>
Eigen::Index Mlp<S>::param_count(const std::vector<int>& sizes) {
  Eigen::Index n = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) n += Eigen::Index(sizes[l + 1]) * (sizes[l] + 1);
  return n;
}

template <class S>
Mlp<S>::Mlp(std::vector<int> sizes, S* params, S* grads, int max_batch)
    : sizes_(std::move(sizes)), params_(params), grads_(grads), max_batch_(max_batch) {
  if (sizes_.size() < 2) throw std::invalid_argument("rl::Mlp: needs at least an input and an output size");
  for (int s : sizes_)
    if (s < 1) throw std::invalid_argument("rl::Mlp: layer size " + std::to_string(s) + " must be >= 1");
  if (max_batch_ < 1) throw std::invalid_argument("rl::Mlp: max_batch " + std::to_string(max_batch_) + " must be >= 1");
  int widest = 0;
  for (int l = 0; l < num_layers(); ++l) {
    w_off_.push_back(num_params_);
    num_params_ += Eigen::Index(sizes_[l + 1]) * sizes_[l];
    b_off_.push_back(num_params_);
    num_params_ += sizes_[l + 1];
    act_.emplace_back(VecX<S>::Zero(Eigen::Index(sizes_[l + 1]) * max_batch_));
    widest = std::max(widest, sizes_[l + 1]);
  }
  delta_a_ = VecX<S>::Zero(Eigen::Index(widest) * max_batch_);
  delta_b_ = VecX<S>::Zero(Eigen::Index(widest) * max_batch_);
}

template <class S>
void Mlp<S>::init_default(Rng& rng) {
  for (int l = 0; l < num_layers(); ++l) {
    const double bound = 1.0 / std::sqrt(double(sizes_[l]));
    const Eigen::Index n = Eigen::Index(sizes_[l + 1]) * sizes_[l];
    for (Eigen::Index i = 0; i < n; ++i) params_[w_off_[l] + i] = S(rng.uniform(-bound, bound));
    for (int i = 0; i < sizes_[l + 1]; ++i) params_[b_off_[l] + i] = S(rng.uniform(-bound, bound));
  }
}

template <class S>
const S* Mlp<S>::forward(const S* in, int b) {
  if (b < 1 || b > max_batch_)
    throw std::invalid_argument("rl::Mlp::forward: batch " + std::to_string(b) + " outside [1, " + std::to_string(max_batch_) + "]");
  const S* x = in;
  for (int l = 0; l < num_layers(); ++l) {
    const int n_in = sizes_[l], n_out = sizes_[l + 1];
    const bool hidden = l + 1 < num_layers();
    CMapMat<S> W(params_ + w_off_[l], n_out, n_in);
    Eigen::Map<const VecX<S>> bias(params_ + b_off_[l], n_out);
    S* y = act_[l].data();
    // each thread takes a range of samples (columns)
    auto job = [&](int part, int parts) {
      int c0, c1;
      split_range(b, part, parts, c0, c1);
      if (c1 == c0) return;
      CMapMat<S> X(x + Eigen::Index(c0) * n_in, n_in, c1 - c0);
      Eigen::Map<MatX<S>> Y(y + Eigen::Index(c0) * n_out, n_out, c1 - c0);
      // z = b + W x (the bias fill replaces the zeroing pass Eigen's "=" product would make)
      Y.colwise() = bias;
      Y.noalias() += W * X;
      // elu(z) = z (z > 0), exp(z) - 1 (z <= 0) = max(z, 0) + exp(min(z, 0)) - 1 (vectorizes; select does not)
      if (hidden) Y.array() = Y.array().max(S(0)) + (Y.array().min(S(0)).exp() - S(1));
    };
    ThreadPool::instance().run(job);
    x = y;
  }
  return x;
}

template <class S>
void Mlp<S>::backward(const S* in, const S* d_out, int b) {
  if (b < 1 || b > max_batch_)
    throw std::invalid_argument("rl::Mlp::backward: batch " + std::to_string(b) + " outside [1, " + std::to_string(max_batch_) + "]");
  // dz of the last (linear) layer is d_out itself
  const S* dz = d_out;
  S* spare = delta_a_.data();
  for (int l = num_layers() - 1; l >= 0; --l) {
    const int n_in = sizes_[l], n_out = sizes_[l + 1];
    const S* x = l == 0 ? in : act_[l - 1].data();
    auto job = [&](int part, int parts) {
      CMapMat<S> dZ(dz, n_out, b);
      CMapMat<S> X(x, n_in, b);
      // dL/dW = dz x^T (each thread a range of W's columns), dL/db = sum over the batch of dz
      int k0, k1;
      split_range(n_in, part, parts, k0, k1);
      if (k1 > k0) {
        Eigen::Map<MatX<S>> dW(grads_ + w_off_[l] + Eigen::Index(k0) * n_out, n_out, k1 - k0);
        dW.noalias() += dZ * X.middleRows(k0, k1 - k0).transpose();
      }
      if (part == 0) Eigen::Map<VecX<S>>(grads_ + b_off_[l], n_out).noalias() += dZ.rowwise().sum();
      if (l == 0) return;
      // dL/dx = W^T dz, then through the ELU of layer l - 1: elu'(z) = 1 (z > 0), exp(z) = y + 1 (z <= 0),
      // i.e. min(y, 0) + 1; each thread a range of samples
      int c0, c1;
      split_range(b, part, parts, c0, c1);
      if (c1 == c0) return;
      CMapMat<S> W(params_ + w_off_[l], n_out, n_in);
      Eigen::Map<MatX<S>> dA(spare + Eigen::Index(c0) * n_in, n_in, c1 - c0);
      dA.noalias() = W.transpose() * dZ.middleCols(c0, c1 - c0);
      dA.array() *= X.middleCols(c0, c1 - c0).array().min(S(0)) + S(1);
    };
    ThreadPool::instance().run(job);
    if (l == 0) break;
    dz = spare;
    spare = (spare == delta_a_.data()) ? delta_b_.data() : delta_a_.data();
  }
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace rl
