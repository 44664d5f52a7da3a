// A multi-layer perceptron (Linear + ELU) with batched forward and hand-written backward, its products
// on Eigen or oneDNN.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "rl/ppo/config.h"
#include "rl/ppo/onednn.h"
#include "rl/ppo/parallel.h"
#include "rl/ppo/rng.h"

namespace rl {

// a batch is column-major: one column per sample, so sample j of a [dim x b] block starts at j * dim
template <class S> using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S> using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using CMapMat = Eigen::Map<const MatX<S>>;

// sizes = {in, h1, ..., hk, out}: y = L_k+1(elu(L_k(... elu(L_1(x))))), L(x) = W x + b.
// Parameters live in caller-owned flat storage (so one optimizer sees one vector), layer by layer:
// W_l (sizes[l+1] x sizes[l], column-major; W(i, j) = torch's weight[i][j]) then b_l (sizes[l+1]).
template <class S>
class Mlp {
 public:
  // number of parameters of an MLP with these sizes
  static Eigen::Index param_count(const std::vector<int>& sizes);

  // params and grads: param_count(sizes) values each, owned by the caller and outliving the Mlp;
  // max_batch: the largest b of forward/backward (activations are preallocated for it); backend: the
  // library of the products (Backend::Onednn for float only, std::invalid_argument otherwise)
  Mlp(std::vector<int> sizes, S* params, S* grads, int max_batch, Backend backend = Backend::Eigen);

  // PyTorch nn.Linear default: W, b ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in))
  // (kaiming_uniform with a = sqrt(5) for W; the same bound for b)
  void init_default(Rng& rng);

  // y = f(x) on b samples; in: in_dim x b (column-major, contiguous); returns out_dim x b, valid
  // until the next forward. Keeps the activations for backward.
  const S* forward(const S* in, int b);

  // grads += dL/dparams given d_out = dL/dy (out_dim x b) and the input of the last forward (same b)
  void backward(const S* in, const S* d_out, int b);

  // the chunks forward and backward cut the batch's columns into (each chunk running a sequential
  // product through every layer); one chunk on the caller until set
  void set_parts(const Parts& parts);
  const Parts& parts() const { return parts_; }
  // room for batches of up to b samples (a rank's share of a minibatch varies); never shrinks
  void reserve(int b);

  int in_dim() const { return sizes_.front(); }
  int out_dim() const { return sizes_.back(); }
  int max_batch() const { return max_batch_; }
  Backend backend() const { return backend_; }
  // oneDNN's products (nullptr on the Eigen backend)
  OnednnMlp* onednn() { return onednn_.get(); }
  int num_layers() const { return int(sizes_.size()) - 1; }
  const std::vector<int>& sizes() const { return sizes_; }
  Eigen::Index num_params() const { return num_params_; }
  S* params() { return params_; }
  const S* params() const { return params_; }
  S* grads() { return grads_; }

 private:
  std::vector<int> sizes_;
  std::vector<Eigen::Index> w_off_, b_off_;  // offsets of W_l and b_l in params / grads
  Eigen::Index num_params_ = 0;
  S* params_;
  S* grads_;
  int max_batch_;
  std::vector<VecX<S>> act_;  // act_[l]: output of layer l (sizes[l+1] x max_batch storage)
  int widest_ = 0;             // the widest layer output
  VecX<S> delta_a_, delta_b_;  // dL/d(pre-activation), ping-pong (widest x max_batch storage)
  Parts parts_;
  MatX<S> part_grads_;         // column p - 1: part p's gradient sum (backward), sized by set_parts
  Backend backend_;
  std::unique_ptr<OnednnMlp> onednn_;  // Backend::Onednn: its primitives for the chunk count of parts_
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace rl
