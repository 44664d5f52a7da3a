// Time-major rollout buffers [T, N, dim] and the shuffled minibatch generator, as rsl_rl's RolloutStorage.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rl/ppo/mlp.h"
#include "rl/ppo/rng.h"

namespace rl {

// one minibatch gathered from the storage (columns = samples), buffers sized once
template <class S>
struct Minibatch {
  int size = 0;
  int originals = 0;       // samples gathered from the storage (columns 0 .. originals - 1); the rest mirror them
  int total = 0;           // the minibatch's samples over all ranks (its losses are means over them); 0: size
  int total_originals = 0; // the same for the originals; 0: originals
  int copies = 1;          // columns per sample: 2 with the mirrors
  MatX<S> obs;             // num_obs x size
  MatX<S> critic_obs;      // num_critic_obs x size (empty when the critic sees obs)
  MatX<S> actions;         // num_actions x size
  MatX<S> old_mu;          // num_actions x size
  MatX<S> old_sigma;       // num_actions x size
  VecX<S> old_log_prob;    // size
  VecX<S> old_values;      // size (the "target values" of rsl_rl's value clipping)
  VecX<S> returns;         // size
  VecX<S> advantages;      // size
  const S* critic_input() const { return critic_obs.size() ? critic_obs.data() : obs.data(); }
};

template <class S>
class RolloutStorage {
 public:
  // num_critic_obs = 0: the critic sees the actor's observations (nothing stored twice)
  RolloutStorage(int num_envs, int num_steps, int num_obs, int num_critic_obs, int num_actions);

  int num_envs() const { return num_envs_; }
  int num_steps() const { return num_steps_; }
  int num_obs() const { return num_obs_; }
  int num_critic_obs() const { return separate_critic_obs_ ? num_critic_obs_ : num_obs_; }
  bool separate_critic_obs() const { return separate_critic_obs_; }
  int num_actions() const { return num_actions_; }
  int batch_size() const { return num_envs_ * num_steps_; }
  // this storage holds envs rank * N .. rank * N + N - 1 of ranks x N: the permutation and the
  // minibatches are those of the whole batch of ranks x N envs, each rank gathering its own samples
  void set_ranks(int rank, int ranks);
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  int64_t global_batch_size() const { return int64_t(ranks_) * batch_size(); }
  // minibatch i's samples held here (all of its minibatch_size with one rank)
  int local_count(int i, int num_mini_batches) const;

  // the step being filled; add_step moves on, clear starts again at 0
  int step() const { return step_; }
  bool full() const { return step_ == num_steps_; }
  // throws std::logic_error when the storage is full (rsl_rl: "Rollout buffer overflow")
  void add_step();
  void clear() { step_ = 0; }

  // column (t * N + n) of each [dim x (T N)] matrix is env n at step t (time-major [T, N, dim])
  MatX<S> observations;         // num_obs x T N
  MatX<S> critic_observations;  // num_critic_obs x T N (empty when shared)
  MatX<S> actions, mu, sigma;   // num_actions x T N
  VecX<S> rewards;              // T N, time-out bootstrapping already added
  VecX<S> dones;                // T N, 1 when the episode ended at this step (termination or time-out)
  VecX<S> time_outs;            // T N, 1 when it ended by time-out
  VecX<S> values, log_probs;    // T N, V(s_t) and log pi(a_t | s_t) at collection
  VecX<S> returns, advantages;  // T N, from compute_gae

  // pointer to the block of step t (dim x N) in a [dim x T N] matrix
  static S* at(MatX<S>& m, int t, int num_envs) { return m.data() + Eigen::Index(t) * num_envs * m.rows(); }
  const S* critic_observations_data() const {
    return separate_critic_obs_ ? critic_observations.data() : observations.data();
  }

  // minibatches (rsl_rl mini_batch_generator): size = T N / M over all ranks (the remainder is never
  // used); shuffle draws one permutation of the samples 0 .. M * size - 1 (torch.randperm(M * size)),
  // sample t * (ranks N) + n being env n at step t
  int minibatch_size(int num_mini_batches) const { return int(global_batch_size() / num_mini_batches); }
  void shuffle(Rng& rng, int num_mini_batches);
  // copies minibatch i (samples indices[i*size .. (i+1)*size)) into the first size columns of out
  // (sized by make_minibatch), a range of the samples per part; with several ranks only this rank's
  // samples, in the permutation's order (out's columns grow when they do not fit)
  void gather(int i, int num_mini_batches, Minibatch<S>& out, const Parts& parts = {}) const;
  // copies = 2: room for the mirror of every sample after the originals (symmetry augmentation)
  Minibatch<S> make_minibatch(int num_mini_batches, int copies = 1) const;
  const std::vector<int>& indices() const { return indices_; }

 private:
  void gather_local(int i, int num_mini_batches, Minibatch<S>& out, const Parts& parts) const;
  void copy_samples(const int* idx, int size, Minibatch<S>& out, const Parts& parts) const;

  int num_envs_, num_steps_, num_obs_, num_critic_obs_, num_actions_;
  bool separate_critic_obs_;
  int step_ = 0;
  int rank_ = 0, ranks_ = 1;
  std::vector<int> indices_;  // the current permutation (its first M * size entries are used)
  mutable std::vector<int> local_;  // scratch of gather with several ranks: the local samples of a minibatch
};

extern template struct Minibatch<float>;
extern template struct Minibatch<double>;
extern template class RolloutStorage<float>;
extern template class RolloutStorage<double>;

}  // namespace rl
