// The training loop of `herd train`: rsl_rl's OnPolicyRunner over Herd's task, PPO and curriculum.
#include "rl/runner/train_loop.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include "base/finite.h"
#include "base/format.h"
#include "base/memory.h"
#include "base/sections.h"
#include "curriculum/report.h"
#include "rl/ppo/checkpoint.h"
#include "rl/runner/tensorboard.h"
#include "robot/anymal_d.h"
#include "terrain/generators.h"

namespace fs = std::filesystem;

namespace rl {

// ---- task sources ----

CurriculumTaskSource::CurriculumTaskSource(curriculum::Curriculum& cur, const TaskSpaceSpec& spec, base::Comm* comm)
    : cur_(&cur), spec_(spec), comm_(comm) {}

int CurriculumTaskSource::next_task(int) { return cur_->sample_task(); }

// a task draw takes two PCG32 steps (Curriculum::sample_task's uniform)
void CurriculumTaskSource::begin_draws(int k) {
  if (base::single(comm_)) return;
  const double mine = k;
  std::vector<double> all(size_t(comm_->size()));
  comm_->allgather(std::span<const double>(&mine, 1), all);
  uint64_t before = 0, total = 0;
  for (int r = 0; r < comm_->size(); ++r) (r < comm_->rank() ? before : total) += uint64_t(all[size_t(r)]);
  total += before;
  cur_->rng().advance(2 * before);
  after_ = 2 * (total - before - uint64_t(k));
}

void CurriculumTaskSource::end_draws() {
  if (base::single(comm_)) return;
  cur_->rng().advance(after_);
  after_ = 0;
}

rl::TaskInfo CurriculumTaskSource::task_info(int task) const {
  // the curriculum's interval (SC clips it to its current range)
  return task_info_from_cells(spec_, cur_->space(), task, [&](int dim) { return cur_->command_interval(task, dim); });
}

std::vector<terrain::TerrainKey> CurriculumTaskSource::terrain_keys() const { return task_terrain_keys(spec_); }

std::unique_ptr<rl::Ppo<float>> load_policy(const TrainConfig& cfg, int num_envs, int num_obs, const std::string& ckpt,
                                            base::ThreadPool& pool) {
  rl::PpoConfig pc = cfg.ppo;
  // inference only: a minibatch of one env-step per env is enough storage
  pc.num_steps_per_env = 1;
  pc.num_mini_batches = 1;
  auto ppo = std::make_unique<rl::Ppo<float>>(pc, num_envs, num_obs, 0, rl::kNumActions, pool);
  rl::load_checkpoint(ckpt, *ppo);
  return ppo;
}

// ---- the trainer ----

namespace {

// num_envs x an estimate of the bytes per env against the memory available, before anything large
// is allocated: PPO's storage and minibatch from the config, 40 KiB for the env (measured: `--task
// flat` at 0 iterations held 48.8 KB more per env from 256 to 8448 envs, 9 KB of it PPO's storage)
void check_memory(const TrainConfig& c) {
  const double nobs = rl::num_observations(c.env), na = rl::kNumActions, T = c.ppo.num_steps_per_env;
  double hidden = 0;
  for (int w : c.ppo.actor_hidden) hidden += w;
  for (int w : c.ppo.critic_hidden) hidden += w;
  const double copies = c.ppo.symmetry.use_data_augmentation ? 2 : 1;
  const double per_env = 40 * 1024.0 + 4 * T * (nobs + 3 * na + 7) +
                         4 * copies * std::ceil(T / c.ppo.num_mini_batches) * (nobs + 3 * na + 5 + 3 * hidden);
  const std::optional<double> avail = base::available_memory();
  if (avail && per_env * c.num_envs > *avail)
    throw std::invalid_argument(fmt::format(
        "config key 'num_envs' = {}: needs about {} MB ({} KB per env), more than the {} MB available (MemAvailable, ulimit -v)",
        c.num_envs, std::llround(per_env * c.num_envs / 1e6), std::llround(per_env / 1e3), std::llround(*avail / 1e6)));
}

// a non-finite value or return (a diverged critic) stops training before anything learns from it
void check_values(int64_t it, const rl::Ppo<float>& ppo) {
  const rl::RolloutStorage<float>& rs = ppo.storage();
  const int n = ppo.num_envs();
  for (Eigen::Index k = 0; k < rs.values.size(); ++k) {
    const bool value_ok = std::isfinite(rs.values[k]);
    if (value_ok && std::isfinite(rs.returns[k])) continue;
    const std::string p = ppo.non_finite();
    throw std::runtime_error(fmt::format("iteration {}: the {} of env {} at step {} is {}{}", it,
                                         value_ok ? "return" : "value", k % n, k / n,
                                         value_ok ? rs.returns[k] : rs.values[k], p.empty() ? "" : " (" + p + ")"));
  }
}

// training stops at a non-finite loss, gradient norm or parameter, naming each
void check_update(int64_t it, const rl::PpoStats& s, const rl::Ppo<float>& ppo) {
  std::string bad;
  const std::pair<const char*, double> quantities[] = {{"value loss", s.value_loss}, {"surrogate loss", s.surrogate_loss},
                                                       {"entropy", s.entropy},       {"KL", s.kl},
                                                       {"symmetry loss", s.mirror_loss}, {"gradient norm", s.grad_norm}};
  for (const auto& [name, x] : quantities)
    if (!std::isfinite(x)) bad += fmt::format("{}{} = {}", bad.empty() ? "" : ", ", name, x);
  if (const std::string p = ppo.non_finite(); !p.empty()) bad += (bad.empty() ? "" : ", ") + p;
  if (!bad.empty()) throw std::runtime_error(fmt::format("iteration {}: the PPO update is not finite: {}", it, bad));
}

}  // namespace

Trainer::Trainer(const TrainConfig& cfg, base::Comm* comm)
    : cfg_(cfg), comm_(base::single(comm) ? nullptr : comm), model_(robot::load_anymal_d()), rng_(cfg.seed) {
  validate(cfg_);
  check_memory(cfg_);
  if (int64_t(ranks()) * cfg_.num_envs > int64_t(std::numeric_limits<int>::max()))
    throw std::invalid_argument(fmt::format("config key 'num_envs' = {} per rank x {} ranks: more envs than an int counts",
                                            cfg_.num_envs, ranks()));
  curriculum::CurriculumConfig cc = cfg_.curriculum;
  cc.seed = cfg_.seed * 1000003ULL + cfg_.curriculum.seed;  // --seed moves the task draws too
  cur_ = std::make_unique<curriculum::Curriculum>(curriculum::TaskSpace(task_space_config(cfg_.tasks)), cc);
  source_ = std::make_unique<CurriculumTaskSource>(*cur_, cfg_.tasks, comm_);
  terrain_ = std::make_unique<terrain::TerrainSet>(terrain::LayoutParams{}, source_->terrain_keys(), cfg_.seed);
  pool_ = std::make_unique<base::ThreadPool>(cfg_.num_threads);
  env_ = std::make_unique<rl::Locomotion>(cfg_.env, model_, *terrain_, cfg_.num_envs, cfg_.seed, *source_, *pool_,
                                          rank() * cfg_.num_envs);
  ppo_ = std::make_unique<rl::Ppo<float>>(cfg_.ppo, cfg_.num_envs, env_->num_obs(), 0, env_->num_actions(), *pool_);
  if (comm_) ppo_->set_comm(*comm_);
  if (cfg_.ppo.symmetry.use_data_augmentation) ppo_->set_symmetry(rl::locomotion_symmetry(cfg_.env, model_));
  ppo_->init(rng_);
  env_->reset();
  if (cfg_.init_at_random_ep_len) env_->randomize_episode_lengths();
  stage_log_ = std::make_unique<StageLog>(cur_->space(), cfg_.num_envs, env_->max_episode_length());
  for (int e = 0; e < cfg_.num_envs; ++e) stage_log_->start(e, env_->task(e), cfg_.init_at_random_ep_len);
  gae_scores_ = std::make_unique<AbsGaeScores>(cfg_.num_envs);
  ppo_time_outs_.resize(size_t(cfg_.num_envs));
  blown_envs_.resize(size_t(cfg_.num_envs));
}

Trainer::~Trainer() = default;

IterationStats Trainer::iterate() {
  using clock = std::chrono::steady_clock;
  IterationStats st;
  const auto t0 = clock::now();
  const int T = cfg_.ppo.num_steps_per_env;
  // a pure function of the iteration counter, so a resumed run sets the same factor
  st.penalty_scale = rl::penalty_scale(cfg_.env, ppo_->iteration());
  env_->set_penalty_scale(st.penalty_scale);
  const int64_t it = ppo_->iteration() + 1;  // the iteration this call runs, as the console counts
  std::array<double, rl::kNumRewardTerms> sums{};
  std::fill(blown_envs_.begin(), blown_envs_.end(), uint8_t(0));
  masked_.clear();
  for (int t = 0; t < T; ++t) {
    const float* actions = ppo_->act(env_->observations(), nullptr, rng_);
    env_->step(actions);
    // a blow-up is the simulator's failure, not the policy's: PPO bootstraps it as a time-out
    const uint8_t* blown = env_->blown_up();
    for (int e = 0; e < cfg_.num_envs; ++e) {
      ppo_time_outs_[e] = env_->time_outs()[e] | blown[e];
      if (!blown[e]) continue;
      if (masked_.empty())
        st.first_blow_up = fmt::format("env {} at step {}: {}", rank() * cfg_.num_envs + e, t, env_->blow_up_cause(e));
      masked_.emplace_back(t, e);
      blown_envs_[e] = 1;
    }
    ppo_->process_env_step(env_->rewards(), env_->dones(), ppo_time_outs_.data());
    // the stage log's EPTE-SP trackers; a finished env starts its next episode
    for (int e = 0; e < cfg_.num_envs; ++e) {
      const rl::StepTrace& tr = env_->trace(e);
      if (!blown[e]) stage_log_->step(e, tr, env_->full_weight_rewards()[e]);  // a blown-up episode is counted apart
      if (tr.done) stage_log_->start(e, env_->task(e));
    }
    // fed to the buffers and the curriculum (once the rollout's GAE is known) after the rollout
    for (const rl::EpisodeRecord& r : env_->finished())
      if (!r.blown_up) local_episodes_.push_back({t, rank() * cfg_.num_envs + r.env, r, 0.0});  // blown up: counted apart
  }
  st.blown_up = int(std::count(blown_envs_.begin(), blown_envs_.end(), uint8_t(1)));
  st.ranks = ranks();
  const int64_t all_envs = int64_t(ranks()) * cfg_.num_envs;
  if (comm_) {
    // the count over the ranks; the first blow-up by step, then rank
    double n = st.blown_up;
    comm_->allreduce_sum(std::span<double>(&n, 1));
    st.blown_up = int(n);
    if (st.blown_up > 0) {
      const std::vector<std::string> firsts = comm_->allgather_bytes(
          masked_.empty() ? std::string() : fmt::format("{:010d}{}", masked_.front().first, st.first_blow_up));
      std::string best;
      for (const std::string& f : firsts)
        if (!f.empty() && (best.empty() || f.substr(0, 10) < best.substr(0, 10))) best = f;
      st.first_blow_up = best.substr(10);
    }
  }
  if (st.blown_up > cfg_.max_blown_up_share * double(all_envs))
    throw RanksAgreedError(fmt::format(
        "iteration {}: {} of {} envs ({}%) blew up, more than max_blown_up_share = {}%; the first: {}", it, st.blown_up,
        all_envs, base::num(100.0 * st.blown_up / double(all_envs), 3), base::num(100.0 * cfg_.max_blown_up_share),
        st.first_blow_up));
  ppo_->compute_returns(env_->observations());
  if (!comm_) {
    check_values(it, *ppo_);
  } else {
    // a rank's non-finite value or return stops every rank, naming the first rank's
    std::string bad;
    try {
      check_values(it, *ppo_);
    } catch (const std::runtime_error& e) {
      bad = e.what();
    }
    const std::vector<std::string> all = comm_->allgather_bytes(bad);
    for (int r = 0; r < ranks(); ++r)
      if (!all[size_t(r)].empty()) throw RanksAgreedError(fmt::format("rank {}: {}", r, all[size_t(r)]));
  }
  // the finished episodes with their mean |GAE| (PLR's score; logged for every strategy)
  const rl::RolloutStorage<float>& rs = ppo_->storage();
  gae_scores_->add_rollout(T, cfg_.num_envs, rs.returns.data(), rs.values.data(), rs.dones.data(), episode_gae_);
  for (SharedEpisode& s : local_episodes_) {
    if (s.r.partial) continue;  // a partial first episode is not fed to the curriculum
    s.gae = episode_gae_[size_t(s.t) * cfg_.num_envs + s.r.env];
    if (!std::isfinite(s.gae))
      throw std::logic_error(fmt::format("env {} finished an episode at step {} but the rollout has no done there", s.env, s.t));
  }
  share_episodes();
  for (const SharedEpisode& s : episodes_) {
    const rl::EpisodeRecord& r = s.r;
    // the full-weight reward: the cost curriculum's factor k moves every task's reward without learning
    if (!r.partial) cur_->add_episode(r.task, r.full_weight_reward, s.gae);
    rew_buffer_.push_back(r.reward);
    len_buffer_.push_back(r.length);
    if (rew_buffer_.size() > 100) rew_buffer_.pop_front(), len_buffer_.pop_front();
    for (int k = 0; k < rl::kNumRewardTerms; ++k) sums[k] += r.terms[k] / cfg_.env.episode_length_s;
    st.episodes += 1;
  }
  // a blown-up sample teaches nothing: advantage 0 (no surrogate gradient), value target its own value
  rl::RolloutStorage<float>& rw = ppo_->storage();
  for (const auto& [t, e] : masked_) {
    const size_t k = size_t(t) * cfg_.num_envs + e;
    rw.advantages[k] = 0.0f;
    rw.returns[k] = rw.values[k];
  }
  if (comm_) st.collection_comm = comm_->take_cost();
  const auto t1 = clock::now();
  st.ppo = ppo_->update(rng_);
  // the update's numbers are the same on every rank: so is this check
  try {
    check_update(it, st.ppo, *ppo_);
  } catch (const std::runtime_error& e) {
    throw RanksAgreedError(e.what());
  }
  used_dist_ = cur_->distribution();
  st.stage_closed = cur_->end_iteration();
  if (st.stage_closed) {
    if (comm_) stage_log_->merge_ranks(*comm_);
    stage_log_->end_stage(*cur_, used_dist_);
  }
  st.success_rate = stage_log_->success_rate();
  if (comm_) st.learning_comm = comm_->take_cost();
  const auto t2 = clock::now();
  st.iteration = ppo_->iteration();
  st.collection_s = std::chrono::duration<double>(t1 - t0).count();
  st.learning_s = std::chrono::duration<double>(t2 - t1).count();
  st.fps = double(T) * double(all_envs) / (st.collection_s + st.learning_s);
  st.has_episodes = !rew_buffer_.empty();
  for (size_t i = 0; i < rew_buffer_.size(); ++i) st.mean_reward += rew_buffer_[i], st.mean_episode_length += len_buffer_[i];
  if (st.has_episodes) st.mean_reward /= rew_buffer_.size(), st.mean_episode_length /= len_buffer_.size();
  for (int k = 0; k < rl::kNumRewardTerms; ++k) st.episode_terms[k] = st.episodes ? sums[k] / st.episodes : 0.0;
  return st;
}

void Trainer::share_episodes() {
  episodes_.clear();
  if (!comm_) {
    episodes_.swap(local_episodes_);
    return;
  }
  static_assert(std::is_trivially_copyable_v<SharedEpisode>, "episodes travel as bytes");
  const std::string mine(reinterpret_cast<const char*>(local_episodes_.data()), local_episodes_.size() * sizeof(SharedEpisode));
  local_episodes_.clear();
  for (const std::string& b : comm_->allgather_bytes(mine)) {
    const size_t n = b.size() / sizeof(SharedEpisode);
    const size_t at = episodes_.size();
    episodes_.resize(at + n);
    std::memcpy(static_cast<void*>(episodes_.data() + at), b.data(), n * sizeof(SharedEpisode));
  }
  // one process's order: by step, then by global env
  std::stable_sort(episodes_.begin(), episodes_.end(),
                   [](const SharedEpisode& a, const SharedEpisode& b) { return a.t != b.t ? a.t < b.t : a.env < b.env; });
}

std::vector<std::pair<std::string, std::string>> Trainer::shared_state() const {
  const rl::Ppo<float>& p = *ppo_;
  auto bytes = [](const auto& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), size_t(v.size()) * sizeof(v.data()[0]));
  };
  std::vector<std::pair<std::string, std::string>> parts = {
      {"parameter", bytes(p.policy().params())},
      {"Adam first moment", bytes(p.optimizer().m())},
      {"Adam second moment", bytes(p.optimizer().v())}};
  for (const auto* n : {&p.obs_normalizer(), &p.critic_obs_normalizer()})
    if (n->has_value()) {
      parts.emplace_back("normalizer mean", bytes((*n)->mean()));
      parts.emplace_back("normalizer variance", bytes((*n)->var()));
    }
  const double lr = p.learning_rate();
  parts.emplace_back("learning rate", std::string(reinterpret_cast<const char*>(&lr), sizeof lr));
  parts.emplace_back("PPO RNG", rng_.state());
  const std::vector<uint8_t> cs = cur_->save_state();
  parts.emplace_back("curriculum state", std::string(cs.begin(), cs.end()));
  return parts;
}

size_t Trainer::check_ranks_agree() {
  if (!comm_) return 0;
  const std::vector<std::pair<std::string, std::string>> parts = shared_state();
  std::string mine;
  for (const auto& [name, b] : parts) mine += b;
  const std::string root = comm_->broadcast_bytes(mine, 0);
  std::string diff;
  if (root.size() != mine.size()) {
    diff = fmt::format("rank {} holds {} bytes of shared state, rank 0 {}", rank(), mine.size(), root.size());
  } else if (root != mine) {
    // the first part that differs; for the float arrays its first entry
    size_t at = 0;
    for (const auto& [name, b] : parts) {
      const std::string_view theirs(root.data() + at, b.size());
      at += b.size();
      if (theirs == b) continue;
      size_t k = 0;
      while (theirs[k] == b[k]) ++k;
      if (name.rfind("learning", 0) != 0 && name.rfind("PPO", 0) != 0 && name.rfind("curriculum", 0) != 0) {
        const size_t i = k / sizeof(float);
        float x = 0, y = 0;
        std::memcpy(&x, b.data() + i * sizeof(float), sizeof x);
        std::memcpy(&y, theirs.data() + i * sizeof(float), sizeof y);
        diff = fmt::format("rank {}: {} {} = {} where rank 0 has {}", rank(), name, i, base::num_float(x), base::num_float(y));
      } else {
        diff = fmt::format("rank {}: the {} differs from rank 0's", rank(), name);
      }
      break;
    }
  }
  const std::vector<std::string> all = comm_->allgather_bytes(diff);
  std::string msg;
  for (const std::string& d : all)
    if (!d.empty()) msg += (msg.empty() ? "" : "; ") + d;
  if (!msg.empty())
    throw RanksAgreedError(fmt::format("iteration {}: the ranks' weights drifted apart ({}); every rank must add the "
                                       "same numbers in the same order (the same herd build and CPU type on every "
                                       "machine)", iteration(), msg));
  return mine.size();
}

void Trainer::put_env_sections(base::SectionWriter& w) const {
  w.begin("env");
  w.put_string(env_->save_state());
  w.begin("gae_scores");
  w.put_string(gae_scores_->save_state());
  w.begin("stage_log");
  w.put_string(stage_log_->save_state());
}

void Trainer::load_env_sections(const std::string& env, const std::string& gae, const std::string& stage) {
  env_->load_state(env);
  gae_scores_->load_state(gae);
  stage_log_->load_state(stage);
}

std::string Trainer::rank_state() const {
  base::SectionWriter w(base::SectionFormat{"HERDRKS\n", 1, "a rank's envs"});
  put_env_sections(w);
  return w.finish();
}

namespace {

// the checkpoint's user blob (base/sections.h): "rng" (PPO's RNG), "curriculum", "episodes" (the
// last 100 episodes' rewards and lengths), "env", "gae_scores", "stage_log" (each its own blob; rank
// 0's with several ranks), then with R > 1 ranks "ranks": R, then ranks 1 .. R - 1's envs
constexpr base::RetiredVersion kRetiredTrainStates[] = {
    {1, "the HERDTRAIN1 layout, before the saved states shared one section format (21 Dec 2026): start a new "
        "run, or resume with the Herd that wrote it", "HERDTRAIN1"}};
constexpr base::SectionFormat kTrainFormat{"HERDTRN\n", 2, "a herd train state", kRetiredTrainStates};

}  // namespace

void Trainer::save(const std::string& path) const {
  std::vector<std::string> ranks_states;
  if (comm_) {
    ranks_states = comm_->gather_bytes(rank_state(), 0);
    if (rank() != 0) return;
  }
  base::SectionWriter w(kTrainFormat);
  w.begin("rng");
  w.put_string(rng_.state());
  const std::vector<uint8_t> cs = cur_->save_state();
  w.begin("curriculum");
  w.put_vector(cs);
  w.begin("episodes");
  w.put_vector(std::vector<double>(rew_buffer_.begin(), rew_buffer_.end()));
  w.put_vector(std::vector<double>(len_buffer_.begin(), len_buffer_.end()));
  put_env_sections(w);
  if (comm_) {
    w.begin("ranks");
    w.put(uint32_t(ranks()));
    for (int r = 1; r < ranks(); ++r) w.put_string(ranks_states[size_t(r)]);
  }
  rl::save_checkpoint(path, *ppo_, w.finish());
}

void Trainer::load_rank_state(const std::string& blob) {
  base::SectionReader r(blob, base::SectionFormat{"HERDRKS\n", 1, "a rank's envs"}, "rank " + std::to_string(rank()) + "'s envs");
  auto string_of = [&r](const char* name) {
    base::Section s = r.next(name);
    std::string v = s.get_string();
    s.finish();
    return v;
  };
  const std::string env = string_of("env"), gae = string_of("gae_scores"), stage = string_of("stage_log");
  r.finish();
  load_env_sections(env, gae, stage);
}

void Trainer::load(const std::string& path) {
  const std::string blob = rl::load_checkpoint(path, *ppo_);
  try {
    base::SectionReader r(blob, kTrainFormat, "the checkpoint's user blob");
    // one string per section, each checked by its owner below
    auto string_of = [&r](const char* name) {
      base::Section s = r.next(name);
      std::string v = s.get_string();
      s.finish();
      return v;
    };
    rng_.set_state(string_of("rng"));
    base::Section cs = r.next("curriculum");
    cur_->load_state(cs.get_vector<uint8_t>());
    cs.finish();
    base::Section ep = r.next("episodes");
    const std::vector<double> rew = ep.get_vector<double>();
    const std::vector<double> len = ep.get_vector<double>(rew.size());
    ep.finish();
    if (rew.size() > 100) ep.fail(std::to_string(rew.size()) + " episodes, the buffers hold 100");
    for (const auto& [v, what] : {std::pair{&rew, "episode reward"}, {&len, "episode length"}})
      if (const std::string bad = base::first_non_finite(v->data(), v->size(), what); !bad.empty())
        ep.fail(bad + " is not finite");
    const std::string env = string_of("env"), gae = string_of("gae_scores"), stage = string_of("stage_log");
    // the rank count it was written with: every rank's envs are in it, and only that many ranks are those envs
    uint32_t saved_ranks = 1;
    std::string mine;
    if (!r.at_end()) {
      base::Section rs = r.next("ranks");
      saved_ranks = rs.get<uint32_t>();
      if (saved_ranks < 2) rs.fail(std::to_string(saved_ranks) + " ranks");
      for (uint32_t k = 1; k < saved_ranks; ++k) {
        std::string s = rs.get_string();
        if (int(k) == rank()) mine = std::move(s);
      }
      rs.finish();
    }
    r.finish();
    if (int(saved_ranks) != ranks())
      throw RanksAgreedError(fmt::format(
          "written by {} rank{}, this run has {} rank{}: resume with {} and the same num_envs (each rank's envs are "
          "in the checkpoint; another rank count would be other envs)", saved_ranks, saved_ranks == 1 ? "" : "s",
          ranks(), ranks() == 1 ? "" : "s",
          saved_ranks == 1 ? std::string("herd train without mpirun") : fmt::format("mpirun -np {}", saved_ranks)));
    if (rank() == 0)
      load_env_sections(env, gae, stage);
    else
      load_rank_state(mine);
    rew_buffer_.assign(rew.begin(), rew.end());
    len_buffer_.assign(len.begin(), len.end());
  } catch (const RanksAgreedError& e) {
    throw RanksAgreedError(path + ": " + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

// ---- runs ----

std::vector<std::string> metric_tags() {
  std::vector<std::string> t = {"Loss/value_function", "Loss/surrogate",    "Loss/entropy",
                                "Loss/learning_rate",  "Policy/mean_noise_std", "Perf/total_fps",
                                "Perf/collection time", "Perf/learning_time", "Train/mean_reward",
                                "Train/mean_episode_length", "Train/penalty_scale", "Loss/symmetry",
                                "Train/blown_up_envs", "Perf/allreduce_time"};
  for (int k = 0; k < rl::kNumRewardTerms; ++k) t.push_back(std::string("Episode_Reward/") + rl::reward_term_name(k));
  return t;
}

namespace {

std::vector<std::optional<double>> metric_values(const IterationStats& s) {
  std::vector<std::optional<double>> v = {s.ppo.value_loss, s.ppo.surrogate_loss, s.ppo.entropy,
                                          s.ppo.learning_rate, s.ppo.mean_std, s.fps, s.collection_s, s.learning_s};
  v.push_back(s.has_episodes ? std::optional(s.mean_reward) : std::nullopt);
  v.push_back(s.has_episodes ? std::optional(s.mean_episode_length) : std::nullopt);
  v.push_back(s.penalty_scale);
  v.push_back(s.ppo.mirror_loss);
  v.push_back(s.blown_up);
  v.push_back(s.learning_comm.seconds);
  for (int k = 0; k < rl::kNumRewardTerms; ++k)
    v.push_back(s.episodes ? std::optional(s.episode_terms[k]) : std::nullopt);
  return v;
}

std::string hms(double s) {
  const long n = std::lround(std::max(0.0, s));
  return fmt::format("{:02d}:{:02d}:{:02d}", n / 3600, (n / 60) % 60, n % 60);
}

// rsl_rl's per-iteration block, then a one-line progress bar
void print_block(std::ostream& os, const IterationStats& s, int64_t last, double total_s, double eta_s,
                 int64_t total_steps) {
  const int w = 80, pad = 35;
  auto line = [&](const std::string& k, const std::string& v) { os << fmt::format("{:>{}} {}\n", k + ":", pad, v); };
  os << std::string(w, '#') << "\n";
  const std::string title = fmt::format("Learning iteration {}/{}", s.iteration, last);
  os << fmt::format("{:^{}}", title, w) << "\n\n";
  line("Computation", fmt::format("{:.0f} steps/s (collection: {:.3f}s, learning {:.3f}s)", s.fps, s.collection_s, s.learning_s));
  if (s.ranks > 1) {
    // the time in the ranks' collectives includes the wait for the slowest rank
    const auto& l = s.learning_comm;
    line("Allreduce (learning)", fmt::format("{:.3f}s in {} collectives of {:.2f} MB in all ({} ranks)", l.seconds, l.calls,
                                             l.bytes / 1e6, s.ranks));
    line("Collectives (collection)", fmt::format("{:.3f}s in {} calls of {:.2f} MB in all", s.collection_comm.seconds,
                                                 s.collection_comm.calls, s.collection_comm.bytes / 1e6));
  }
  line("Value function loss", fmt::format("{:.4f}", s.ppo.value_loss));
  line("Surrogate loss", fmt::format("{:.4f}", s.ppo.surrogate_loss));
  line("Entropy", fmt::format("{:.4f}", s.ppo.entropy));
  line("Learning rate", fmt::format("{:.6f}", s.ppo.learning_rate));
  line("Mean action noise std", fmt::format("{:.2f}", s.ppo.mean_std));
  if (s.ppo.mirror_loss > 0) line("Symmetry loss", fmt::format("{:.4f}", s.ppo.mirror_loss));
  if (s.has_episodes) {
    line("Mean reward", fmt::format("{:.2f}", s.mean_reward));
    line("Mean episode length", fmt::format("{:.2f}", s.mean_episode_length));
  }
  if (s.penalty_scale < 1.0) line("Penalty scale", fmt::format("{:.3f}", s.penalty_scale));
  if (s.blown_up) line("Blown-up envs (reset, masked)", fmt::format("{} (first: {})", s.blown_up, s.first_blow_up));
  if (s.episodes)
    for (int k = 0; k < rl::kNumRewardTerms; ++k)
      line(std::string("Mean episode ") + rl::reward_term_name(k), fmt::format("{:.4f}", s.episode_terms[k]));
  os << std::string(w, '-') << "\n";
  line("Total timesteps", std::to_string(total_steps));
  line("Iteration time", fmt::format("{:.2f}s", s.collection_s + s.learning_s));
  line("Total time", fmt::format("{:.2f}s", total_s));
  line("ETA", fmt::format("{:.1f}s", eta_s));
  const int bar = 40;
  const double frac = last > 0 ? double(s.iteration) / double(last) : 1.0;
  const int filled = int(std::lround(frac * bar));
  os << fmt::format("[{}{}] {}/{} {:3.0f}% | {:.0f} steps/s | elapsed {} | ETA {}\n", std::string(filled, '#'),
                    std::string(bar - filled, '.'), s.iteration, last, 100 * frac, s.fps, hms(total_s), hms(eta_s));
  os.flush();
}

// logs/<experiment>/<timestamp>[_<run_name>] (with _<k> while taken), or opt.run_dir when it is
// new or empty; created
fs::path create_run_folder(const TrainOptions& opt) {
  const TrainConfig& cfg = opt.cfg;
  std::string name = timestamp();
  if (!cfg.run_name.empty()) name += "_" + cfg.run_name;
  fs::path dir = fs::path(opt.logs_root) / cfg.experiment_name / name;
  for (int k = 1; fs::exists(dir); ++k) dir = fs::path(opt.logs_root) / cfg.experiment_name / (name + "_" + std::to_string(k));
  if (!opt.run_dir.empty()) {
    dir = opt.run_dir;
    if (fs::exists(dir) && !fs::is_empty(dir)) throw std::invalid_argument("run folder " + dir.string() + " exists and is not empty");
  }
  fs::create_directories(dir);
  return dir;
}

// metrics.csv and metrics.jsonl of a run folder, and its TensorBoard event file unless logger is
// none: rsl_rl's tags, one row (one step) per iteration; a value the CSV leaves empty is not logged
class MetricsFiles {
 public:
  MetricsFiles(const fs::path& dir, const std::string& logger)
      : csv_(dir / "metrics.csv"), jsonl_(dir / "metrics.jsonl"), tags_(metric_tags()) {
    if (!csv_ || !jsonl_) throw std::runtime_error("cannot write the metrics files in " + dir.string());
    if (logger == "tensorboard") events_.emplace(dir.string());
    csv_ << "iteration";
    for (const auto& t : tags_) csv_ << "," << t;
    csv_ << "\n";
  }

  void write(const IterationStats& s) {
    const std::vector<std::optional<double>> vals = metric_values(s);
    nlohmann::json j;
    j["iteration"] = s.iteration;
    csv_ << s.iteration;
    for (size_t i = 0; i < tags_.size(); ++i) {
      csv_ << ",";
      if (vals[i]) csv_ << base::num_float(*vals[i]);
      j[tags_[i]] = vals[i] ? nlohmann::json(*vals[i]) : nlohmann::json(nullptr);
      if (events_ && vals[i]) events_->add_scalar(tags_[i], *vals[i], s.iteration);
    }
    csv_ << "\n" << std::flush;
    jsonl_ << j.dump() << "\n" << std::flush;
    if (events_) events_->flush();
  }

 private:
  std::ofstream csv_, jsonl_;
  std::vector<std::string> tags_;
  std::optional<EventFileWriter> events_;
};

}  // namespace

std::string train(const TrainOptions& opt) {
  const TrainConfig& cfg = opt.cfg;
  base::Comm* comm = base::single(opt.comm) ? nullptr : opt.comm;
  const bool root = comm == nullptr || comm->rank() == 0;
  std::ostream* out = root ? opt.out : nullptr;
  // the checkpoint to resume, found (by rank 0) before a new run folder exists
  std::string resume_from;
  if (opt.resume && root) resume_from = find_checkpoint(find_run(opt.logs_root, cfg.experiment_name, opt.load_run), opt.checkpoint);
  if (opt.resume && comm) resume_from = comm->broadcast_bytes(resume_from, 0);
  Trainer tr(cfg, comm);
  if (out && comm)
    *out << "data parallel: " << comm->size() << " ranks x " << cfg.num_envs << " envs per rank (num_envs counts per rank, "
         << "as rsl_rl per GPU) = " << int64_t(comm->size()) * cfg.num_envs << " envs\n";
  if (opt.resume) {
    tr.load(resume_from);
    if (out)
      *out << "resuming from " << resume_from << ": " << tr.iteration() << " iterations done, continuing at iteration "
           << tr.iteration() + 1 << "\n";
  }
  fs::path dir;
  std::optional<MetricsFiles> metrics;
  if (root) {
    dir = create_run_folder(opt);
    tr.stage_log().open(dir.string());
    write_run_config(dir.string(), cfg, resume_from);
    metrics.emplace(dir, cfg.logger);
  }
  if (comm) dir = comm->broadcast_bytes(dir.string(), 0);

  const int64_t first = tr.iteration(), last = first + cfg.max_iterations;
  const auto start = std::chrono::steady_clock::now();
  int64_t steps = 0;
  std::string saved;  // the newest checkpoint of this run
  auto save = [&](int64_t iteration) {
    saved = (dir / checkpoint_name(iteration)).string();
    tr.save(saved);
  };
  // the stop of any rank stops every rank at this iteration: the first rank's signal
  auto stop_value = [&]() -> int {
    const int mine = opt.stop ? opt.stop->load() : 0;
    if (!comm) return mine;
    const double m = mine;
    std::vector<double> all(size_t(comm->size()));
    comm->allgather(std::span<const double>(&m, 1), all);
    for (double v : all)
      if (v != 0) return int(v);
    return 0;
  };
  try {
    while (tr.iteration() < last) {
      const IterationStats s = tr.iterate();
      steps += int64_t(cfg.ppo.num_steps_per_env) * cfg.num_envs * tr.ranks();
      if (metrics) metrics->write(s);
      if (out) {
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double eta = total / double(s.iteration - first) * double(last - s.iteration);
        print_block(*out, s, last, total, eta, steps);
        if (s.stage_closed)
          *out << "curriculum " << curriculum::summary(tr.curriculum(), 5) << " | success rate "
               << fmt::format("{:.3f}", s.success_rate) << "\n";
      }
      if (comm && opt.check_interval > 0 && (s.iteration % opt.check_interval == 0 || s.iteration == last)) {
        const size_t bytes = tr.check_ranks_agree();
        if (out)
          *out << "ranks agree after iteration " << s.iteration << ": weights, Adam moments, normalizer, learning rate, "
               << "RNG and curriculum identical on " << comm->size() << " ranks (" << bytes << " bytes, bit for bit)\n";
      }
      if (s.iteration % cfg.save_interval == 0 || s.iteration == last) save(s.iteration);
      if (const int stop = stop_value(); stop != 0) {
        if (saved != (dir / checkpoint_name(s.iteration)).string()) save(s.iteration);
        throw TrainingInterrupted(fmt::format("stopped after iteration {}: checkpoint {} written; --resume continues "
                                              "from it at iteration {}", s.iteration, saved, s.iteration + 1),
                                  stop, saved);
      }
    }
    if (cfg.max_iterations == 0) save(tr.iteration());
  } catch (const TrainingInterrupted&) {
    throw;
  } catch (const RanksAgreedError& e) {
    throw RanksAgreedError(fmt::format("{} (run folder {}: {})", e.what(), dir.string(),
                                       saved.empty() ? "no checkpoint written" : "its newest checkpoint " + saved + " is kept"));
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{} (run folder {}: {})", e.what(), dir.string(),
                                         saved.empty() ? "no checkpoint written" : "its newest checkpoint " + saved + " is kept"));
  }
  return dir.string();
}

}  // namespace rl
