// oneDNN matmul primitives per layer and chunk width: forward with bias and ELU fused as post-ops, the
// weight gradient accumulated through a sum post-op, the input gradient; user scratchpads per chunk.
#include "rl/ppo/onednn.h"

#include <omp.h>

#include <oneapi/dnnl/dnnl.hpp>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace rl {

using dnnl::memory;
using tag = memory::format_tag;
constexpr memory::data_type f32 = memory::data_type::f32;

void onednn_single_thread() {
  if (omp_get_max_threads() != 1) omp_set_num_threads(1);
}

namespace {

// a primitive and one memory object per argument and chunk (their data handles set at each call)
struct Call {
  dnnl::primitive prim;
  std::vector<int> args;                 // DNNL_ARG_* of each memory
  std::vector<std::vector<memory>> mem;  // [chunk][argument]
  std::vector<dnnl_exec_arg_t> exec;     // [chunk * args + argument]
  size_t scratch = 0;

  Call() = default;
  Call(const dnnl::matmul::primitive_desc& pd, const dnnl::engine& eng, int chunks,
       const std::vector<std::pair<int, memory::desc>>& a)
      : prim(dnnl::matmul(pd)), scratch(pd.scratchpad_desc().get_size()) {
    for (const auto& [arg, md] : a) args.push_back(arg);
    args.push_back(DNNL_ARG_SCRATCHPAD);
    mem.resize(size_t(chunks));
    for (auto& m : mem) {
      for (const auto& [arg, md] : a) m.emplace_back(md, eng, static_cast<void*>(nullptr));
      m.emplace_back(pd.scratchpad_desc(), eng, static_cast<void*>(nullptr));
    }
    for (auto& m : mem)
      for (size_t i = 0; i < args.size(); ++i) exec.push_back({args[i], m[i].get()});
  }

  // runs on chunk k with the given data handles (scratchpad last), on the chunk's stream
  void run(int k, std::initializer_list<const void*> ptrs, void* scratch_buf, dnnl_stream_t s) {
    std::vector<memory>& m = mem[size_t(k)];
    size_t i = 0;
    for (const void* p : ptrs) m[i++].set_data_handle(const_cast<void*>(p));
    m[i].set_data_handle(scratch_buf);
    const dnnl_status_t st = dnnl_primitive_execute(prim.get(), s, int(args.size()), exec.data() + size_t(k) * args.size());
    if (st != dnnl_success) throw std::runtime_error("oneDNN matmul failed, status " + std::to_string(int(st)));
  }
};

struct Layer {
  Call fwd, wgrad, igrad;
};

struct Width {
  int n = 0;
  std::vector<Layer> layers;
};

}  // namespace

struct OnednnMlp::Impl {
  std::vector<int> sizes;
  int chunks;
  dnnl::engine eng{dnnl::engine::kind::cpu, 0};
  std::vector<dnnl::stream> streams;           // one per chunk
  std::vector<std::vector<char>> scratch;      // one per chunk, 64 bytes of slack for the alignment

  void* scratch_of(int k) {
    std::vector<char>& s = scratch[size_t(k)];
    if (s.empty()) return nullptr;
    const size_t a = reinterpret_cast<size_t>(s.data());
    return s.data() + ((64 - a % 64) % 64);
  }
  std::vector<Width> widths;

  Width* find(int n) {
    for (Width& w : widths)
      if (w.n == n) return &w;
    return nullptr;
  }

  void add(int n) {
    Width w;
    w.n = n;
    const memory::dim N = n;
    dnnl::primitive_attr user;
    user.set_scratchpad_mode(dnnl::scratchpad_mode::user);
    for (size_t l = 0; l + 1 < sizes.size(); ++l) {
      const memory::dim in = sizes[l], out = sizes[l + 1];
      const bool hidden = l + 2 < sizes.size();
      Layer L;
      // forward: y (n x out, rows = samples) = x (n x in) W^T (in x out, W's column-major memory) + bias
      {
        const memory::desc x({N, in}, f32, tag::ab), w({in, out}, f32, tag::ab), b({1, out}, f32, tag::ab),
            y({N, out}, f32, tag::ab);
        dnnl::primitive_attr attr;
        attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
        if (hidden) {
          // elu(z) = z (z > 0), exp(z) - 1 (z <= 0)
          dnnl::post_ops po;
          po.append_eltwise(1.f, dnnl::algorithm::eltwise_elu, 1.f, 0.f);
          attr.set_post_ops(po);
        }
        dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(x, w, b, y), attr, eng);
        L.fwd = Call(pd, eng, chunks, {{DNNL_ARG_SRC, x}, {DNNL_ARG_WEIGHTS, w}, {DNNL_ARG_BIAS, b}, {DNNL_ARG_DST, y}});
      }
      // weight gradient: dW^T (in x out) += x^T (in x n) dz^T (n x out)
      {
        const memory::desc xt({in, N}, f32, tag::ba), dz({N, out}, f32, tag::ab), dw({in, out}, f32, tag::ab);
        dnnl::primitive_attr attr;
        attr.set_scratchpad_mode(dnnl::scratchpad_mode::user);
        dnnl::post_ops po;
        po.append_sum(1.f);
        attr.set_post_ops(po);
        dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(xt, dz, dw), attr, eng);
        L.wgrad = Call(pd, eng, chunks, {{DNNL_ARG_SRC, xt}, {DNNL_ARG_WEIGHTS, dz}, {DNNL_ARG_DST, dw}});
      }
      // input gradient: dx^T (n x in) = dz^T (n x out) W (out x in, column-major)
      if (l > 0) {
        const memory::desc dz({N, out}, f32, tag::ab), w({out, in}, f32, tag::ba), dx({N, in}, f32, tag::ab);
        dnnl::matmul::primitive_desc pd(dnnl::matmul::desc(dz, w, dx), user, eng);
        L.igrad = Call(pd, eng, chunks, {{DNNL_ARG_SRC, dz}, {DNNL_ARG_WEIGHTS, w}, {DNNL_ARG_DST, dx}});
      }
      for (const Call* c : {&L.fwd, &L.wgrad, &L.igrad})
        for (auto& s : scratch)
          if (c->scratch > 0 && s.size() < c->scratch + 64) s.resize(c->scratch + 64);
      w.layers.push_back(std::move(L));
    }
    widths.push_back(std::move(w));
  }
};

OnednnMlp::OnednnMlp(const std::vector<int>& sizes, int chunks) : impl_(std::make_unique<Impl>()) {
  if (chunks < 1) throw std::invalid_argument("rl::OnednnMlp: " + std::to_string(chunks) + " chunks, must be >= 1");
  impl_->sizes = sizes;
  impl_->chunks = chunks;
  for (int k = 0; k < chunks; ++k) impl_->streams.emplace_back(impl_->eng);
  impl_->scratch.resize(size_t(chunks));
}

OnednnMlp::~OnednnMlp() = default;

void OnednnMlp::prepare(int b, int chunks) {
  if (chunks > impl_->chunks)
    throw std::invalid_argument("rl::OnednnMlp::prepare: " + std::to_string(chunks) + " chunks, at most " +
                                std::to_string(impl_->chunks));
  // the kernels are chosen for the team size at creation: one thread, as they run
  onednn_single_thread();
  // the chunk widths of the pool's partition: floor(b / chunks) and ceil(b / chunks)
  for (int n : {b / chunks, (b + chunks - 1) / chunks})
    if (n > 0 && !impl_->find(n)) impl_->add(n);
}

void OnednnMlp::forward(int layer, int chunk, int n, const float* x, const float* W, const float* bias, float* y) {
  onednn_single_thread();
  impl_->find(n)->layers[size_t(layer)].fwd.run(chunk, {x, W, bias, y}, impl_->scratch_of(chunk),
                                                 impl_->streams[size_t(chunk)].get());
}

void OnednnMlp::weight_grad(int layer, int chunk, int n, const float* x, const float* dz, float* dW) {
  onednn_single_thread();
  impl_->find(n)->layers[size_t(layer)].wgrad.run(chunk, {x, dz, dW}, impl_->scratch_of(chunk),
                                                   impl_->streams[size_t(chunk)].get());
}

void OnednnMlp::input_grad(int layer, int chunk, int n, const float* dz, const float* W, float* dx) {
  onednn_single_thread();
  impl_->find(n)->layers[size_t(layer)].igrad.run(chunk, {dz, W, dx}, impl_->scratch_of(chunk),
                                                   impl_->streams[size_t(chunk)].get());
}

const char* OnednnMlp::kernel(int n) const {
  for (const Width& w : impl_->widths)
    if (w.n == n) {
      const_dnnl_primitive_desc_t pd = nullptr;
      const char* info = "";
      dnnl_primitive_get_primitive_desc(w.layers[0].fwd.prim.get(), &pd);
      dnnl_primitive_desc_query(pd, dnnl_query_impl_info_str, 0, &info);
      return info;
    }
  return "";
}

}  // namespace rl
