// Linear + ELU layers: forward keeps each layer's output; backward recovers elu' from it.
#include "rl/ppo/mlp.h"

#include <cmath>
#include <type_traits>
#include <utility>
#include <stdexcept>
#include <string>

namespace rl {

template <class S>
Eigen::Index Mlp<S>::param_count(const std::vector<int>& sizes) {
  Eigen::Index n = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) n += Eigen::Index(sizes[l + 1]) * (sizes[l] + 1);
  return n;
}

template <class S>
Mlp<S>::Mlp(std::vector<int> sizes, S* params, S* grads, int max_batch, Backend backend)
    : sizes_(std::move(sizes)), params_(params), grads_(grads), max_batch_(max_batch), backend_(backend) {
  if (backend_ == Backend::Onednn && !std::is_same_v<S, float>)
    throw std::invalid_argument("rl::Mlp: the onednn backend computes in float only");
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
  widest_ = widest;
  delta_a_ = VecX<S>::Zero(Eigen::Index(widest) * max_batch_);
  delta_b_ = VecX<S>::Zero(Eigen::Index(widest) * max_batch_);
  if (backend_ == Backend::Onednn) onednn_ = std::make_unique<OnednnMlp>(sizes_, 1);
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
void Mlp<S>::set_parts(const Parts& parts) {
  if (parts.count < 1) throw std::invalid_argument("rl::Mlp: " + std::to_string(parts.count) + " parts, must be >= 1");
  parts_ = parts;
  part_grads_ = MatX<S>::Zero(num_params_, parts.count - 1);
  if (backend_ == Backend::Onednn) onednn_ = std::make_unique<OnednnMlp>(sizes_, parts.count);
}

template <class S>
void Mlp<S>::reserve(int b) {
  if (b <= max_batch_) return;
  max_batch_ = b;
  for (int l = 0; l < num_layers(); ++l) act_[l] = VecX<S>::Zero(Eigen::Index(sizes_[l + 1]) * max_batch_);
  delta_a_ = VecX<S>::Zero(Eigen::Index(widest_) * max_batch_);
  delta_b_ = VecX<S>::Zero(Eigen::Index(widest_) * max_batch_);
}

template <class S>
const S* Mlp<S>::forward(const S* in, int b) {
  if (b < 1 || b > max_batch_)
    throw std::invalid_argument("rl::Mlp::forward: batch " + std::to_string(b) + " outside [1, " + std::to_string(max_batch_) + "]");
  if (onednn_) onednn_->prepare(b, parts_.count);
  // each part takes a range of samples (columns) through every layer: columns are independent
  auto job = [&](int part, int parts) {
    int c0, c1;
    split_range(b, part, parts, c0, c1);
    if (c1 == c0) return;
    const S* x = in;
    for (int l = 0; l < num_layers(); ++l) {
      const int n_in = sizes_[l], n_out = sizes_[l + 1];
      CMapMat<S> W(params_ + w_off_[l], n_out, n_in);
      Eigen::Map<const VecX<S>> bias(params_ + b_off_[l], n_out);
      CMapMat<S> X(x + Eigen::Index(c0) * n_in, n_in, c1 - c0);
      Eigen::Map<MatX<S>> Y(act_[l].data() + Eigen::Index(c0) * n_out, n_out, c1 - c0);
      // y = elu(W x + b) in one oneDNN call (no elu on the last layer)
      if constexpr (std::is_same_v<S, float>)
        if (onednn_) onednn_->forward(l, part, c1 - c0, X.data(), W.data(), bias.data(), Y.data());
      x = act_[l].data();
      if (onednn_) continue;
      // z = b + W x (the bias fill replaces the zeroing pass Eigen's "=" product would make)
      Y.colwise() = bias;
      Y.noalias() += W * X;
      // elu(z) = z (z > 0), exp(z) - 1 (z <= 0) = max(z, 0) + exp(min(z, 0)) - 1 (vectorizes; select does not)
      if (l + 1 < num_layers()) Y.array() = Y.array().max(S(0)) + (Y.array().min(S(0)).exp() - S(1));
    }
  };
  parts_.run(job);
  return act_.back().data();
}

template <class S>
void Mlp<S>::backward(const S* in, const S* d_out, int b) {
  if (b < 1 || b > max_batch_)
    throw std::invalid_argument("rl::Mlp::backward: batch " + std::to_string(b) + " outside [1, " + std::to_string(max_batch_) + "]");
  if (onednn_) onednn_->prepare(b, parts_.count);
  // part p > 0 sums its samples' gradient into a column of part_grads_; each part takes a range of
  // samples through every layer, from the output back; its deltas live in its own slice [c0, c1) x
  // widest of the ping-pong buffers, so no layer waits for another part
  auto job = [&](int part, int parts) {
    int c0, c1;
    split_range(b, part, parts, c0, c1);
    S* g = part == 0 ? grads_ : part_grads_.col(part - 1).data();
    if (part > 0) part_grads_.col(part - 1).setZero();
    if (c1 == c0) return;
    const int n = c1 - c0;
    // dz of the last (linear) layer is d_out itself
    const S* dz = d_out + Eigen::Index(c0) * sizes_.back();
    S* spare = delta_a_.data() + Eigen::Index(c0) * widest_;
    S* other = delta_b_.data() + Eigen::Index(c0) * widest_;
    for (int l = num_layers() - 1; l >= 0; --l) {
      const int n_in = sizes_[l], n_out = sizes_[l + 1];
      CMapMat<S> dZ(dz, n_out, n);
      CMapMat<S> X((l == 0 ? in : act_[l - 1].data()) + Eigen::Index(c0) * n_in, n_in, n);
      // dL/dW = dz x^T, dL/db = sum over the samples of dz
      if constexpr (std::is_same_v<S, float>)
        if (onednn_) onednn_->weight_grad(l, part, n, X.data(), dz, g + w_off_[l]);
      if (!onednn_) Eigen::Map<MatX<S>>(g + w_off_[l], n_out, n_in).noalias() += dZ * X.transpose();
      Eigen::Map<VecX<S>>(g + b_off_[l], n_out).noalias() += dZ.rowwise().sum();
      if (l == 0) break;
      // dL/dx = W^T dz, then through the ELU of layer l - 1: elu'(z) = 1 (z > 0), exp(z) = y + 1 (z <= 0),
      // i.e. min(y, 0) + 1
      CMapMat<S> W(params_ + w_off_[l], n_out, n_in);
      Eigen::Map<MatX<S>> dA(spare, n_in, n);
      if constexpr (std::is_same_v<S, float>)
        if (onednn_) onednn_->input_grad(l, part, n, dz, W.data(), spare);
      if (!onednn_) dA.noalias() = W.transpose() * dZ;
      dA.array() *= X.array().min(S(0)) + S(1);
      dz = spare;
      std::swap(spare, other);
    }
  };
  parts_.run(job);
  // the parts' sums, in part order (the same result for the same part count)
  Eigen::Map<VecX<S>> G(grads_, num_params_);
  for (int p = 0; p + 1 < parts_.count; ++p) G += part_grads_.col(p);
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace rl
