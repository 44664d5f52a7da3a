#include "curriculum/curriculum.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/finite.h"
#include "base/format.h"
#include "base/sections.h"

namespace curriculum {

namespace {

constexpr base::RetiredVersion kRetired[] = {
    {1, "the HERDCUR1 layout, before the saved states shared one section format (21 Dec 2026)", "HERDCUR1"}};
constexpr base::SectionFormat kFormat{"HERDCUR\n", Curriculum::kStateVersion, "a curriculum state", kRetired};

void write_stats(base::SectionWriter& w, const TaskStats& s) {
  const TaskStats::Raw r = s.raw();
  for (const auto* v : {&r.open_sum, &r.cur, &r.prev, &r.ring}) w.put_vector(*v);
  for (const auto* v : {&r.open_count, &r.last_count, &r.total_count, &r.ring_size, &r.ring_head}) w.put_vector(*v);
  w.put_vector(r.has_cur);
  w.put_vector(r.has_prev);
}

// the statistics of one section, their sizes and values checked by TaskStats::set_raw
void read_stats(base::Section& in, TaskStats& stats) {
  TaskStats::Raw r;
  for (auto* v : {&r.open_sum, &r.cur, &r.prev, &r.ring}) *v = in.get_vector<double>();
  for (auto* v : {&r.open_count, &r.last_count, &r.total_count, &r.ring_size, &r.ring_head})
    *v = in.get_vector<std::int64_t>();
  r.has_cur = in.get_vector<std::uint8_t>();
  r.has_prev = in.get_vector<std::uint8_t>();
  in.finish();
  for (const auto& [v, what] : {std::pair{&r.open_sum, "open sum"}, {&r.cur, "current"}, {&r.prev, "previous"}, {&r.ring, "window"}})
    if (const std::string bad = base::first_non_finite(v->data(), v->size(), what); !bad.empty())
      in.fail(bad + " is not finite");
  try {
    stats.set_raw(std::move(r));
  } catch (const std::invalid_argument& e) {
    in.fail(e.what());
  }
}

// the method, task space and estimator the state was saved with must be this curriculum's
void check_config(base::Section& in, const CurriculumConfig& config, const TaskSpace& space) {
  const std::string method = in.get_string();
  if (method != config.method) in.fail("saved with strategy '" + method + "', this curriculum is '" + config.method + "'");
  const std::uint64_t n = in.get<std::uint64_t>();
  if (n != static_cast<std::uint64_t>(space.num_tasks()))
    in.fail("saved for " + std::to_string(n) + " tasks, this task space has " + std::to_string(space.num_tasks()));
  if (in.get<std::uint64_t>() != space.fingerprint())
    in.fail("saved for another task space (same size, different dimensions, options or ranges)");
  const std::string est = in.get_string();
  if (est != estimator_name(config.estimator.kind))
    in.fail("saved with estimator '" + est + "', this curriculum uses '" + estimator_name(config.estimator.kind) + "'");
  const std::uint64_t window = in.get<std::uint64_t>();
  if (config.estimator.kind == EstimatorKind::Window && window != static_cast<std::uint64_t>(config.estimator.window))
    in.fail("saved with window " + std::to_string(window) + ", this curriculum uses " + std::to_string(config.estimator.window));
  const std::string unsampled = in.get_string();
  if (unsampled != unsampled_name(config.estimator.unsampled))
    in.fail("saved with unsampled policy '" + unsampled + "', this curriculum uses '" +
            unsampled_name(config.estimator.unsampled) + "'");
  in.finish();
}

// c_j: one finite entry >= 0 per task, summing to 1
std::vector<double> read_distribution(base::Section& in, int num_tasks) {
  std::vector<double> dist = in.get_vector<double>(static_cast<std::size_t>(num_tasks));
  in.finish();
  double sum = 0.0;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (!std::isfinite(dist[i]) || dist[i] < 0.0) in.fail("entry " + std::to_string(i) + " = " + base::num(dist[i]));
    sum += dist[i];
  }
  if (std::abs(sum - 1.0) > 1e-9) in.fail("sums to " + base::num(sum) + ", not 1");
  return dist;
}

}  // namespace

void validate(const CurriculumConfig& c, const TaskSpace& space) {
  StrategyConfig s;
  s.kind = strategy_from_name(c.method);
  s.beta = c.beta;
  s.floor = c.floor;
  s.sc = c.sc;
  s.plr = c.plr;
  validate(s, space);
  if (c.stage_length < 1)
    throw std::invalid_argument("curriculum.stage_length = " + std::to_string(c.stage_length) + ": needs >= 1");
  validate(c.estimator, "curriculum.estimator");
}

// the config is checked before any member is built from it
int Curriculum::validated_num_tasks(const TaskSpace& space, const CurriculumConfig& config) {
  validate(config, space);
  return space.num_tasks();
}

Curriculum::Curriculum(TaskSpace space, CurriculumConfig config)
    : space_(std::move(space)),
      config_(std::move(config)),
      reward_(validated_num_tasks(space_, config_), config_.estimator),
      gae_(space_.num_tasks(), config_.estimator),
      rng_(config_.seed) {
  strategy_.kind = strategy_from_name(config_.method);
  strategy_.beta = config_.beta;
  strategy_.floor = config_.floor;
  strategy_.sc = config_.sc;
  strategy_.plr = config_.plr;
  if (strategy_.kind == StrategyKind::Sc) sc_dim_ = space_.dim_index(config_.sc.dim);
  update_distribution();
}

void Curriculum::add_episode(int task, double episodic_reward) {
  if (strategy_.kind == StrategyKind::Plr)
    throw std::invalid_argument("curriculum plr: add_episode needs the episode's mean |GAE| (task " +
                                std::to_string(task) + ")");
  reward_.add(task, episodic_reward);
}

void Curriculum::add_episode(int task, double episodic_reward, double mean_abs_gae) {
  if (!std::isfinite(mean_abs_gae) || mean_abs_gae < 0.0)
    throw std::invalid_argument("curriculum: mean |GAE| = " + base::num(mean_abs_gae) + " for task " +
                                std::to_string(task) + " (needs a finite value >= 0)");
  reward_.add(task, episodic_reward);
  gae_.add(task, mean_abs_gae);
}

bool Curriculum::end_iteration() {
  iteration_ += 1;
  const bool stage_end = iteration_ % config_.stage_length == 0;
  if (stage_end) {
    reward_.end_stage();
    gae_.end_stage();
    stage_ += 1;
  }
  if (stage_end || strategy_.kind == StrategyKind::Sc) update_distribution();
  return stage_end;
}

void Curriculum::update_distribution() {
  compute_distribution(strategy_, space_, reward_, gae_, static_cast<double>(iteration_), dist_);
  cdf_.resize(dist_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < dist_.size(); ++i) cdf_[i] = (s += dist_[i]);
}

int Curriculum::sample_task() { return sample_task(rng_); }

int Curriculum::sample_task(Pcg32& rng) const {
  // inverse CDF: the first task whose cumulative mass exceeds u (zero-mass tasks are never chosen)
  const double u = rng.uniform() * cdf_.back();
  auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
  if (it == cdf_.end()) it = std::lower_bound(cdf_.begin(), cdf_.end(), cdf_.back());
  return static_cast<int>(it - cdf_.begin());
}

Interval Curriculum::command_interval(int task, int d) const {
  Interval iv = space_.interval(task, d);
  if (d == sc_dim_) iv.b = std::max(iv.a, std::min(iv.b, sc_max(strategy_.sc, static_cast<double>(iteration_))));
  return iv;
}

double Curriculum::draw_command(int task, int d) { return draw_command(task, d, rng_); }

double Curriculum::draw_command(int task, int d, Pcg32& rng) const { return draw_signed(command_interval(task, d), rng); }

std::vector<double> Curriculum::scores() const {
  std::vector<double> s;
  strategy_scores(strategy_.kind, reward_, gae_, s);
  return s;
}

// blob (base/sections.h): "config" (method, task count, task-space fingerprint, estimator kind,
// window, unsampled policy), "progress" (iteration, stage), "rng" (PCG32 state and increment),
// "distribution" (c_j), "rewards" and "gae_scores" (TaskStats' raw fields)
std::vector<std::uint8_t> Curriculum::save_state() const {
  base::SectionWriter w(kFormat);
  w.begin("config");
  w.put_string(config_.method);
  w.put(static_cast<std::uint64_t>(space_.num_tasks()));
  w.put(space_.fingerprint());
  w.put_string(estimator_name(config_.estimator.kind));
  w.put(static_cast<std::uint64_t>(config_.estimator.window));
  w.put_string(unsampled_name(config_.estimator.unsampled));
  w.begin("progress");
  w.put(static_cast<std::int64_t>(iteration_));
  w.put(static_cast<std::int64_t>(stage_));
  w.begin("rng");
  w.put(rng_.raw_state());
  w.put(rng_.raw_increment());
  w.begin("distribution");
  w.put_vector(dist_);
  w.begin("rewards");
  write_stats(w, reward_);
  w.begin("gae_scores");
  write_stats(w, gae_);
  const std::string blob = w.finish();
  return std::vector<std::uint8_t>(blob.begin(), blob.end());
}

void Curriculum::load_state(const std::vector<std::uint8_t>& blob) {
  base::SectionReader in(std::string_view(reinterpret_cast<const char*>(blob.data()), blob.size()), kFormat,
                         "curriculum state");
  base::Section config = in.next("config");
  check_config(config, config_, space_);
  base::Section progress = in.next("progress");
  const std::int64_t iteration = progress.get<std::int64_t>();
  const std::int64_t stage = progress.get<std::int64_t>();
  progress.finish();
  if (iteration < 0 || stage < 0 || stage != iteration / config_.stage_length)
    progress.fail("iteration " + std::to_string(iteration) + " and stage " + std::to_string(stage) +
                  " do not fit stage_length " + std::to_string(config_.stage_length));
  base::Section rng_in = in.next("rng");
  const std::uint64_t rng_state = rng_in.get<std::uint64_t>();
  const std::uint64_t rng_inc = rng_in.get<std::uint64_t>();
  rng_in.finish();
  Pcg32 rng;
  if (!rng.set_raw(rng_state, rng_inc)) rng_in.fail("rng increment is even (not a PCG32 state)");
  base::Section dist_in = in.next("distribution");
  std::vector<double> dist = read_distribution(dist_in, space_.num_tasks());
  TaskStats reward = reward_;
  TaskStats gae = gae_;
  base::Section reward_in = in.next("rewards");
  read_stats(reward_in, reward);
  base::Section gae_in = in.next("gae_scores");
  read_stats(gae_in, gae);
  in.finish();
  // all checks passed: commit
  iteration_ = iteration;
  stage_ = stage;
  rng_ = rng;
  reward_ = std::move(reward);
  gae_ = std::move(gae);
  dist_ = std::move(dist);
  cdf_.resize(dist_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < dist_.size(); ++i) cdf_[i] = (s += dist_[i]);
}

}  // namespace curriculum
