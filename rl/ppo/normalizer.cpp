// Running mean and variance merged batch by batch (Chan et al. 1979 parallel update, as rsl_rl).
#include "rl/ppo/normalizer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rl {

template <class S>
EmpiricalNormalizer<S>::EmpiricalNormalizer(int dim, double eps, int64_t until)
    : eps_(eps), until_(until), mean_(VecX<S>::Zero(dim)), var_(VecX<S>::Ones(dim)), std_(VecX<S>::Ones(dim)),
      batch_mean_(VecX<double>::Zero(dim)), batch_var_(VecX<double>::Zero(dim)) {
  if (dim < 1) throw std::invalid_argument("rl::EmpiricalNormalizer: dim " + std::to_string(dim) + " must be >= 1");
  if (!(eps > 0)) throw std::invalid_argument("rl::EmpiricalNormalizer: eps " + std::to_string(eps) + " must be > 0");
}

template <class S>
void EmpiricalNormalizer<S>::update(const S* x, int b) {
  if (until_ >= 0 && count_ >= until_) return;
  if (b < 1) return;
  batch_moments(x, b);
  merge(b);
}

template <class S>
void EmpiricalNormalizer<S>::update(const S* x, int b, base::Comm& comm) {
  if (base::single(&comm)) return update(x, b);
  if (until_ >= 0 && count_ >= until_) return;  // count_ is the same on every rank
  const int d = dim(), R = comm.size();
  const size_t w = 1 + 2 * size_t(d);
  mine_.assign(w, 0.0);
  if (b > 0) {
    batch_moments(x, b);
    mine_[0] = b;
    for (int i = 0; i < d; ++i) mine_[1 + i] = batch_mean_[i], mine_[1 + d + i] = batch_var_[i];
  }
  ranks_.resize(w * R);
  comm.allgather(mine_, ranks_);
  double n = 0;
  for (int r = 0; r < R; ++r) n += ranks_[r * w];
  if (n < 1) return;
  for (int i = 0; i < d; ++i) {
    double mean = 0;
    for (int r = 0; r < R; ++r) mean += ranks_[r * w] * ranks_[r * w + 1 + i];
    mean /= n;
    double m2 = 0;
    for (int r = 0; r < R; ++r) {
      const double dm = ranks_[r * w + 1 + i] - mean;
      m2 += ranks_[r * w] * (ranks_[r * w + 1 + d + i] + dm * dm);
    }
    batch_mean_[i] = mean;
    batch_var_[i] = m2 / n;
  }
  merge(int64_t(n));
}

template <class S>
void EmpiricalNormalizer<S>::batch_moments(const S* x, int b) {
  const int d = dim();
  // batch mean and population variance, accumulated in double
  batch_mean_.setZero();
  batch_var_.setZero();
  for (int j = 0; j < b; ++j)
    for (int i = 0; i < d; ++i) batch_mean_[i] += double(x[Eigen::Index(j) * d + i]);
  batch_mean_ /= double(b);
  for (int j = 0; j < b; ++j)
    for (int i = 0; i < d; ++i) {
      const double e = double(x[Eigen::Index(j) * d + i]) - batch_mean_[i];
      batch_var_[i] += e * e;
    }
  batch_var_ /= double(b);
}

template <class S>
void EmpiricalNormalizer<S>::merge(int64_t b) {
  const int d = dim();
  count_ += b;
  const S rate = S(double(b) / double(count_));
  for (int i = 0; i < d; ++i) {
    const S mean_x = S(batch_mean_[i]), var_x = S(batch_var_[i]);
    const S delta = mean_x - mean_[i];
    mean_[i] += rate * delta;
    var_[i] += rate * (var_x - var_[i] + delta * (mean_x - mean_[i]));
    std_[i] = std::sqrt(var_[i]);
  }
}

template <class S>
void EmpiricalNormalizer<S>::normalize(const S* x, int b, S* out) const {
  const int d = dim();
  const S eps = S(eps_);
  for (int j = 0; j < b; ++j)
    for (int i = 0; i < d; ++i) {
      const Eigen::Index k = Eigen::Index(j) * d + i;
      out[k] = (x[k] - mean_[i]) / (std_[i] + eps);
    }
}

template <class S>
void EmpiricalNormalizer<S>::set_state(int64_t count, const VecX<S>& mean, const VecX<S>& var) {
  if (mean.size() != mean_.size() || var.size() != var_.size())
    throw std::invalid_argument("rl::EmpiricalNormalizer::set_state: " + std::to_string(mean.size()) +
                                " values for dimension " + std::to_string(dim()));
  if (count < 0) throw std::invalid_argument("rl::EmpiricalNormalizer::set_state: count " + std::to_string(count) + " < 0");
  for (Eigen::Index i = 0; i < var.size(); ++i)
    if (!(var[i] >= S(0)) || !std::isfinite(double(var[i])) || !std::isfinite(double(mean[i])))
      throw std::invalid_argument("rl::EmpiricalNormalizer::set_state: entry " + std::to_string(i) + " has mean " +
                                  std::to_string(double(mean[i])) + ", var " + std::to_string(double(var[i])));
  count_ = count;
  mean_ = mean;
  var_ = var;
  // the same std::sqrt as update(), so that a loaded std is the saved one bit for bit
  for (Eigen::Index i = 0; i < var_.size(); ++i) std_[i] = std::sqrt(var_[i]);
}

template class EmpiricalNormalizer<float>;
template class EmpiricalNormalizer<double>;

}  // namespace rl
