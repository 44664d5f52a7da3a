// Rollout buffers: one column per (step, env) sample; minibatches gathered through a permutation.
#include "rl/ppo/rollout_storage.h"

#include <algorithm>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

namespace rl {

template <class S>
RolloutStorage<S>::RolloutStorage(int num_envs, int num_steps, int num_obs, int num_critic_obs, int num_actions)
    : num_envs_(num_envs), num_steps_(num_steps), num_obs_(num_obs), num_critic_obs_(num_critic_obs),
      num_actions_(num_actions), separate_critic_obs_(num_critic_obs > 0) {
  if (num_envs < 1 || num_steps < 1 || num_obs < 1 || num_actions < 1 || num_critic_obs < 0)
    throw std::invalid_argument("rl::RolloutStorage: sizes envs " + std::to_string(num_envs) + ", steps " +
                                std::to_string(num_steps) + ", obs " + std::to_string(num_obs) + ", critic obs " +
                                std::to_string(num_critic_obs) + ", actions " + std::to_string(num_actions) +
                                " must be >= 1 (critic obs >= 0)");
  const Eigen::Index n = Eigen::Index(num_envs) * num_steps;
  observations = MatX<S>::Zero(num_obs, n);
  if (separate_critic_obs_) critic_observations = MatX<S>::Zero(num_critic_obs, n);
  actions = MatX<S>::Zero(num_actions, n);
  mu = MatX<S>::Zero(num_actions, n);
  sigma = MatX<S>::Zero(num_actions, n);
  for (VecX<S>* v : {&rewards, &dones, &time_outs, &values, &log_probs, &returns, &advantages}) *v = VecX<S>::Zero(n);
  indices_.resize(size_t(n));
  for (size_t i = 0; i < indices_.size(); ++i) indices_[i] = int(i);
}

template <class S>
void RolloutStorage<S>::add_step() {
  if (step_ >= num_steps_)
    throw std::logic_error("rl::RolloutStorage: overflow at step " + std::to_string(step_) + " of " +
                           std::to_string(num_steps_) + " (update() clears the storage)");
  ++step_;
}

template <class S>
void RolloutStorage<S>::set_ranks(int rank, int ranks) {
  if (ranks < 1 || rank < 0 || rank >= ranks)
    throw std::invalid_argument("rl::RolloutStorage::set_ranks: rank " + std::to_string(rank) + " of " + std::to_string(ranks));
  if (int64_t(ranks) * batch_size() > int64_t(std::numeric_limits<int>::max()))
    throw std::invalid_argument("rl::RolloutStorage: " + std::to_string(ranks) + " ranks x " + std::to_string(batch_size()) +
                                " samples exceed the permutation's int indices");
  rank_ = rank;
  ranks_ = ranks;
  indices_.resize(size_t(global_batch_size()));
  for (size_t i = 0; i < indices_.size(); ++i) indices_[i] = int(i);
}

template <class S>
int RolloutStorage<S>::local_count(int i, int num_mini_batches) const {
  const int size = minibatch_size(num_mini_batches);
  if (ranks_ == 1) return size;
  const int64_t row = int64_t(ranks_) * num_envs_;
  const int* idx = indices_.data() + Eigen::Index(i) * size;
  int count = 0;
  for (int j = 0; j < size; ++j) count += int((idx[j] % row) / num_envs_ == rank_);
  return count;
}

template <class S>
void RolloutStorage<S>::shuffle(Rng& rng, int num_mini_batches) {
  if (num_mini_batches < 1 || num_mini_batches > global_batch_size())
    throw std::invalid_argument("rl::RolloutStorage::shuffle: " + std::to_string(num_mini_batches) +
                                " minibatches for a batch of " + std::to_string(batch_size()));
  const size_t used = size_t(num_mini_batches) * size_t(minibatch_size(num_mini_batches));
  rng.permutation(std::span<int>(indices_.data(), used));
}

template <class S>
Minibatch<S> RolloutStorage<S>::make_minibatch(int num_mini_batches, int copies) const {
  if (num_mini_batches < 1 || num_mini_batches > batch_size())
    throw std::invalid_argument("rl::RolloutStorage: " + std::to_string(num_mini_batches) +
                                " minibatches for a batch of " + std::to_string(batch_size()));
  if (copies < 1) throw std::invalid_argument("rl::RolloutStorage: " + std::to_string(copies) + " copies per minibatch");
  Minibatch<S> mb;
  mb.originals = minibatch_size(num_mini_batches);
  mb.size = mb.originals * copies;
  mb.copies = copies;
  mb.obs = MatX<S>::Zero(num_obs_, mb.size);
  if (separate_critic_obs_) mb.critic_obs = MatX<S>::Zero(num_critic_obs_, mb.size);
  mb.actions = MatX<S>::Zero(num_actions_, mb.size);
  mb.old_mu = MatX<S>::Zero(num_actions_, mb.size);
  mb.old_sigma = MatX<S>::Zero(num_actions_, mb.size);
  for (VecX<S>* v : {&mb.old_log_prob, &mb.old_values, &mb.returns, &mb.advantages}) *v = VecX<S>::Zero(mb.size);
  return mb;
}

template <class S>
void RolloutStorage<S>::gather(int i, int num_mini_batches, Minibatch<S>& out, const Parts& parts) const {
  const int size = minibatch_size(num_mini_batches);
  if (ranks_ > 1) return gather_local(i, num_mini_batches, out, parts);
  if (i < 0 || i >= num_mini_batches || out.originals != size || out.size < size || out.obs.rows() != num_obs_)
    throw std::invalid_argument("rl::RolloutStorage::gather: minibatch " + std::to_string(i) + " of " +
                                std::to_string(num_mini_batches) + " into a buffer of " + std::to_string(out.size));
  copy_samples(indices_.data() + Eigen::Index(i) * size, size, out, parts);
}

template <class S>
void RolloutStorage<S>::gather_local(int i, int num_mini_batches, Minibatch<S>& out, const Parts& parts) const {
  const int size = minibatch_size(num_mini_batches);
  if (i < 0 || i >= num_mini_batches || out.obs.rows() != num_obs_)
    throw std::invalid_argument("rl::RolloutStorage::gather: minibatch " + std::to_string(i) + " of " +
                                std::to_string(num_mini_batches));
  // global sample g = t (ranks N) + e; env e lives on rank e / N as its env e % N
  const int* idx = indices_.data() + Eigen::Index(i) * size;
  const int64_t row = int64_t(ranks_) * num_envs_;
  local_.clear();
  for (int j = 0; j < size; ++j) {
    const int64_t t = idx[j] / row, e = idx[j] % row;
    if (e / num_envs_ == rank_) local_.push_back(int(t * num_envs_ + e % num_envs_));
  }
  const int n = int(local_.size());
  const int copies = out.copies;
  if (out.obs.cols() < Eigen::Index(n) * copies) {
    const Eigen::Index c = Eigen::Index(n) * copies;
    out.obs.resize(num_obs_, c);
    if (separate_critic_obs_) out.critic_obs.resize(num_critic_obs_, c);
    for (MatX<S>* m : {&out.actions, &out.old_mu, &out.old_sigma}) m->resize(num_actions_, c);
    for (VecX<S>* v : {&out.old_log_prob, &out.old_values, &out.returns, &out.advantages}) v->resize(c);
  }
  out.originals = n;
  out.size = n * copies;
  out.total_originals = size;
  out.total = size * copies;
  copy_samples(local_.data(), n, out, parts);
}

template <class S>
void RolloutStorage<S>::copy_samples(const int* idx, int size, Minibatch<S>& out, const Parts& parts) const {
  // each part copies a range of the minibatch's samples
  auto job = [&](int part, int parts) {
    int j0, j1;
    split_range(size, part, parts, j0, j1);
    for (int j = j0; j < j1; ++j) {
      const int k = idx[j];
      out.obs.col(j) = observations.col(k);
      if (separate_critic_obs_) out.critic_obs.col(j) = critic_observations.col(k);
      out.actions.col(j) = actions.col(k);
      out.old_mu.col(j) = mu.col(k);
      out.old_sigma.col(j) = sigma.col(k);
      out.old_log_prob[j] = log_probs[k];
      out.old_values[j] = values[k];
      out.returns[j] = returns[k];
      out.advantages[j] = advantages[k];
    }
  };
  parts.run(job);
}

template struct Minibatch<float>;
template struct Minibatch<double>;
template class RolloutStorage<float>;
template class RolloutStorage<double>;

}  // namespace rl
