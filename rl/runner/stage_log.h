// What the training loop logs per curriculum stage, and PLR's per-episode |GAE| score.
//
// AbsGaeScores: PLR's score of an episode (Jiang et al. 2021, "L1 value loss") = the mean over the
// episode's steps of |A_t|, A_t = R_t - V_t the GAE advantage before normalization (rl/ppo/gae.h:
// returns = advantages + values). An episode spans several rollouts, so each env keeps the running
// sum and count of its open episode; after compute_returns, add_rollout() walks the rollout's steps
// and gives the mean of every episode that ended (done) in it.
//
// StageLog: during training, per env an EPTE-SP tracker (curriculum/metrics.h) of the running
// episode; per task the episodes finished in the open stage (reward, EPTE-SP of v_x and w_z, alive
// steps). At every stage close it writes, into the run folder:
//   curriculum.csv  one row per task and stage:
//     iteration,stage,task,probability,episodes,mean_reward,estimate,score,epte_sp_vx,epte_sp_wz,mean_alive_steps,success
//     probability = c_j, the sampling distribution used during the stage; mean_reward = the plain mean
//     full-weight episodic reward (penalty scale 1, what the curricula read) of the stage's episodes
//     of the task; estimate = the curriculum's R_j at the
//     close; score = the strategy's score that makes c_{j+1}; the episode fields are empty when the
//     task had no episode in the stage; success = the task's success on the stage's means
//     (> 900 alive steps and both EPTE-SP < 30%, curriculum/metrics.h), 0/1
//   stages.csv      one row per stage:
//     iteration,stage,episodes,tasks_seen,success_rate,success_rate_seen,mean_reward
//     success_rate = tasks whose latest stage with episodes was a success / all tasks (a task never
//     seen counts as no success); success_rate_seen = successes / tasks seen in this stage
// Training episodes run the stochastic policy with observation noise and pushes, so these success
// figures are below what `herd eval` measures with the mean action.
#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "base/comm.h"
#include "curriculum/curriculum.h"
#include "curriculum/metrics.h"
#include "rl/locomotion.h"

namespace rl {

class AbsGaeScores {
 public:
  explicit AbsGaeScores(int num_envs);
  // time-major [T, N] arrays (index t * N + n): returns, values, dones (1 at the episode's last step).
  // Adds |returns - values| to each env's open episode; episode_mean[t * N + n] gets the mean |A| of
  // the episode that ended at (t, n) (NaN where none ended). Throws std::invalid_argument on N mismatch
  // or a non-finite advantage.
  void add_rollout(int T, int N, const float* returns, const float* values, const float* dones,
                   std::vector<double>& episode_mean);
  std::string save_state() const;
  void load_state(const std::string& blob);  // throws std::runtime_error on another size or bad values

 private:
  std::vector<double> sum_;
  std::vector<int64_t> count_;
};

class StageLog {
 public:
  StageLog(const curriculum::TaskSpace& space, int num_envs, int episode_length);

  // an env's new episode of `task`; a partial one (started mid-way by init_at_random_ep_len) is
  // tracked but not counted: its early time-out would read as a fall in EPTE-SP
  void start(int env, int task, bool partial = false);
  // one policy step of env (its trace before any reset, the step's reward); a done step finishes the
  // episode into the open stage and the caller then start()s the next one
  void step(int env, const rl::StepTrace& t, double reward);
  // the stage just closed: `used` = the distribution used during it; writes the rows when open()
  void end_stage(const curriculum::Curriculum& cur, const std::vector<double>& used);
  // before end_stage with several ranks: the open stage's per-task sums become those of all ranks'
  // envs (added in rank order), so every rank closes the same stage
  void merge_ranks(base::Comm& comm);

  // creates curriculum.csv and stages.csv in dir (headers)
  void open(const std::string& dir);

  double success_rate() const { return success_rate_; }   // of the last closed stage
  long stage_episodes() const { return last_episodes_; }  // episodes in the last closed stage

  // trackers, open-stage sums and task statuses as bytes (the checkpoint); load_state throws
  // std::runtime_error on another layout or invalid values
  std::string save_state() const;
  void load_state(const std::string& blob);

 private:
  int num_tasks_, episode_length_;
  std::vector<curriculum::EpisodeTracker> trackers_;
  std::vector<int8_t> partial_;  // per env: the open episode is not counted
  // per task, the open stage: episodes, sums of reward, EPTE-SP v_x / w_z, alive steps
  std::vector<int64_t> count_;
  std::vector<double> reward_, epte_vx_, epte_wz_, alive_;
  std::vector<int8_t> status_;  // latest stage with episodes: 1 success, 0 not, -1 never seen
  double success_rate_ = 0.0;
  long last_episodes_ = 0;
  std::ofstream tasks_csv_, stages_csv_;
};

}  // namespace rl
