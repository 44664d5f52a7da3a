// The MLP's matrix products on oneDNN's matmul (fp32): one single-threaded call per chunk, run by the
// caller's threads (Herd's pool), so oneDNN's OpenMP runtime never starts a team of its own.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

namespace rl {

// Layout as rl::Mlp: a batch is column-major (one column per sample), W_l is sizes[l+1] x sizes[l]
// column-major. Primitives, memory objects and scratchpads are created by prepare, in the calling
// thread, for the chunk widths of a batch; the products only run them.
class OnednnMlp {
 public:
  // sizes as rl::Mlp; chunks: the most chunks a batch is cut into at once
  OnednnMlp(const std::vector<int>& sizes, int chunks);
  ~OnednnMlp();
  OnednnMlp(const OnednnMlp&) = delete;
  OnednnMlp& operator=(const OnednnMlp&) = delete;

  // the primitives of every chunk width of a b-column batch cut into `chunks` parts (nothing when
  // they exist already); call it before the chunks run
  void prepare(int b, int chunks);

  // y = elu(W x + bias) on n columns (no elu on the last layer), chunk k's buffers
  void forward(int layer, int chunk, int n, const float* x, const float* W, const float* bias, float* y);
  // dW += dz x^T (dz: out x n, x: in x n)
  void weight_grad(int layer, int chunk, int n, const float* x, const float* dz, float* dW);
  // dx = W^T dz (layers >= 1)
  void input_grad(int layer, int chunk, int n, const float* dz, const float* W, float* dx);

  // oneDNN's name of the kernel behind the forward product of layer 0 at width n (once prepared)
  const char* kernel(int n) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// the calling thread's OpenMP team size for oneDNN's calls: 1 (each chunk's call runs on its thread)
void onednn_single_thread();

}  // namespace rl
