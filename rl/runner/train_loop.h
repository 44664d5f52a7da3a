// The training loop of `herd train` (rsl_rl's OnPolicyRunner.learn): the wiring of the locomotion
// task, a curriculum over its task space and PPO, the run folder, metrics, checkpoints and resume.
//
//   for each iteration:  24 steps of act -> env.step -> process_env_step (collection)
//                        compute_returns, update (learning); curriculum.end_iteration()
//                        log (console block + progress bar, metrics.csv, metrics.jsonl);
//                        every save_interval iterations: model_<it>.ckpt (atomic)
// A checkpoint is the PPO checkpoint (rl/ppo/checkpoint.h) whose user blob holds the PPO RNG, the
// curriculum state and the whole env state, so a resume continues exactly.
//
// Data parallel (a base::Comm of R ranks, `mpirun -np R herd train`): each rank steps num_envs envs,
// envs rank * num_envs .. of R * num_envs, every random stream keyed by the global env index (env
// streams, the curriculum's task draws, PPO's action noise and minibatches), so R ranks of N envs
// are one process of R N envs. PPO adds the ranks' gradients in rank order (Ppo::set_comm); every
// rank feeds the curriculum, the episode buffers and the stage log all ranks' episodes in the order
// of one process (step, then global env); rank 0 alone writes the run folder, the metrics and the
// checkpoints (which hold every rank's envs).
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/comm.h"
#include "base/sections.h"
#include "base/thread_pool.h"
#include "curriculum/curriculum.h"
#include "rl/locomotion.h"
#include "rl/ppo/ppo.h"
#include "rl/runner/config.h"
#include "rl/runner/run_folder.h"
#include "rl/runner/stage_log.h"
#include "sim/model.h"
#include "terrain/layout.h"

namespace rl {

// the task source behind the env: a curriculum's task ids and command intervals; a task's terrain
// With several ranks every rank's curriculum holds the same state and the same stream of draws;
// begin_draws skips the draws of the ranks before this one, end_draws those after it
class CurriculumTaskSource : public rl::TaskSource {
 public:
  CurriculumTaskSource(curriculum::Curriculum& cur, const TaskSpaceSpec& spec, base::Comm* comm = nullptr);
  int next_task(int env) override;
  rl::TaskInfo task_info(int task) const override;
  void begin_draws(int k) override;
  void end_draws() override;
  std::vector<terrain::TerrainKey> terrain_keys() const;

 private:
  curriculum::Curriculum* cur_;
  TaskSpaceSpec spec_;
  base::Comm* comm_;
  uint64_t after_ = 0;  // engine steps of the ranks after this one, skipped at end_draws
};

// an error every rank of a data-parallel run raised at the same point (so none waits for another):
// the run ends normally on every rank
struct RanksAgreedError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// what one iteration did (the metrics row)
struct IterationStats {
  int64_t iteration = 0;        // completed iterations after this one
  rl::PpoStats ppo;
  double collection_s = 0, learning_s = 0, fps = 0;
  double mean_reward = 0, mean_episode_length = 0;  // over the last 100 finished episodes (rsl_rl)
  bool has_episodes = false;
  std::array<double, rl::kNumRewardTerms> episode_terms{};  // mean over this iteration's episodes / episode_length_s
  int episodes = 0;              // finished in this iteration
  bool stage_closed = false;     // a curriculum stage closed at this iteration (stage_log rows written)
  double success_rate = 0.0;     // StageLog::success_rate() after the last closed stage
  double penalty_scale = 1.0;    // the cost terms' curriculum factor of this iteration (env.penalty_scale_*)
  int blown_up = 0;              // envs that blew up in this iteration: each reset alone, its step masked out of PPO's batch
  std::string first_blow_up;     // the first of them: "env <e> at step <t>: <cause>"
  int ranks = 1;                 // data-parallel ranks (fps counts all their envs)
  base::Comm::Cost learning_comm, collection_comm;  // time and payload of the ranks' collectives
};

// the model, terrain, curriculum, task and PPO of a config, built once
class Trainer {
 public:
  // comm: the ranks of a data-parallel run (nullptr: one process); it must outlive the Trainer, and
  // every rank must build its Trainer with the same config
  explicit Trainer(const TrainConfig& cfg, base::Comm* comm = nullptr);
  ~Trainer();

  // one PPO iteration (collection + learning + curriculum step). Throws std::runtime_error naming
  // the iteration and the quantity when more than max_blown_up_share of the envs blow up, or when a
  // loss, the gradient norm or a parameter is not finite after the update
  IterationStats iterate();
  int64_t iteration() const { return ppo_->iteration(); }

  // checkpoint = PPO + user blob (PPO RNG, curriculum state, env state); with several ranks both are
  // collective: rank 0 gathers and writes every rank's envs, each rank loads its own (a checkpoint of
  // another rank count is refused)
  void save(const std::string& path) const;
  void load(const std::string& path);
  // with several ranks: rank 0's weights, Adam moments, normalizers, learning rate, RNG and
  // curriculum broadcast and compared bit for bit on every rank; throws RanksAgreedError naming the
  // ranks and the first difference; returns the bytes compared
  size_t check_ranks_agree();
  int ranks() const { return comm_ ? comm_->size() : 1; }
  int rank() const { return comm_ ? comm_->rank() : 0; }

  const TrainConfig& config() const { return cfg_; }
  rl::Ppo<float>& ppo() { return *ppo_; }
  rl::Locomotion& env() { return *env_; }
  curriculum::Curriculum& curriculum() { return *cur_; }
  StageLog& stage_log() { return *stage_log_; }

 private:
  // an episode as every rank feeds it: step, global env, then the record
  struct SharedEpisode {
    int t = 0, env = 0;
    rl::EpisodeRecord r;
    double gae = 0.0;
  };
  void share_episodes();          // local_episodes_ of every rank, in (step, global env) order, into episodes_
  // this rank's envs: the env, gae_scores and stage_log states (put_env_sections) in a blob
  std::string rank_state() const;
  void put_env_sections(base::SectionWriter& w) const;
  void load_env_sections(const std::string& env, const std::string& gae, const std::string& stage);
  void load_rank_state(const std::string& blob);
  // what every rank holds the same (check_ranks_agree): named byte strings
  std::vector<std::pair<std::string, std::string>> shared_state() const;

  TrainConfig cfg_;
  base::Comm* comm_;
  sim::Model model_;
  std::unique_ptr<terrain::TerrainSet> terrain_;
  std::unique_ptr<curriculum::Curriculum> cur_;
  std::unique_ptr<CurriculumTaskSource> source_;
  std::unique_ptr<base::ThreadPool> pool_;  // the run's one pool (num_threads): the env and PPO
  std::unique_ptr<rl::Locomotion> env_;
  std::unique_ptr<rl::Ppo<float>> ppo_;
  rl::Rng rng_;
  std::deque<double> rew_buffer_, len_buffer_;  // the last 100 episodes (rsl_rl's rewbuffer / lenbuffer)
  std::unique_ptr<StageLog> stage_log_;           // per-stage logs (stage_log.h)
  std::unique_ptr<AbsGaeScores> gae_scores_;      // PLR's per-episode mean |GAE|
  std::vector<SharedEpisode> local_episodes_, episodes_;  // this rollout's finished episodes: this rank's, all ranks'
  std::vector<double> episode_gae_, used_dist_;   // scratch: per (t, env) episode |GAE|; c_j in use
  std::vector<uint8_t> ppo_time_outs_, blown_envs_;  // scratch: time-outs as PPO sees them; envs blown up this iteration
  std::vector<std::pair<int, int>> masked_;       // this rollout's blown-up (step, env) samples
};

// everything `herd train` takes
struct TrainOptions {
  TrainConfig cfg;
  std::string logs_root = "logs";
  bool resume = false;
  std::string load_run;       // run folder name under logs/<experiment>/ ("" or "-1": the latest)
  int checkpoint = -1;        // -1: the latest model_<it>.ckpt
  std::ostream* out = nullptr;  // console (nullptr: none)
  std::string run_dir;        // the run folder to create ("": logs/<experiment>/<timestamp>[_<run_name>])
  // set to non-zero (a signal number, from a handler): save at the end of the current iteration and
  // throw TrainingInterrupted (with several ranks: when any rank's is set, all stop at that iteration)
  const std::atomic<int>* stop = nullptr;
  // the ranks of a data-parallel run (nullptr: one process); rank 0 writes the run folder
  base::Comm* comm = nullptr;
  // with several ranks: every this many iterations the ranks compare their weights (0: never)
  int check_interval = 10;
};

// train() stopped by TrainOptions::stop after saving `checkpoint`
struct TrainingInterrupted : std::runtime_error {
  TrainingInterrupted(const std::string& what, int stop, std::string checkpoint)
      : std::runtime_error(what), stop(stop), checkpoint(std::move(checkpoint)) {}
  int stop;                // the value of TrainOptions::stop
  std::string checkpoint;  // the checkpoint written at the stop
};

// the run folder; returns its path. A failure after the folder exists is rethrown naming the folder
// and its newest checkpoint, which stays.
std::string train(const TrainOptions& opt);

// a policy for inference on up to num_envs observations, restored from a checkpoint of that config;
// its work runs on pool (which must outlive it)
std::unique_ptr<rl::Ppo<float>> load_policy(const TrainConfig& cfg, int num_envs, int num_obs, const std::string& ckpt,
                                            base::ThreadPool& pool);

// rsl_rl's tag names of a metrics row, in the CSV column order
std::vector<std::string> metric_tags();

}  // namespace rl
