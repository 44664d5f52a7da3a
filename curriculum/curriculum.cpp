#include "curriculum/curriculum.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "base/format.h"

namespace curriculum {

namespace {

// 64-bit FNV-1a, the blob's checksum
std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 14695981039346656037ULL;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

// little-endian writer of the checkpoint section
struct Writer {
  std::vector<std::uint8_t> out;
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    u64(b);
  }
  void str(const std::string& s) {
    u64(s.size());
    out.insert(out.end(), s.begin(), s.end());
  }
  void f64s(const std::vector<double>& v) {
    u64(v.size());
    for (double x : v) f64(x);
  }
  void i64s(const std::vector<std::int64_t>& v) {
    u64(v.size());
    for (std::int64_t x : v) i64(x);
  }
  void u8s(const std::vector<std::uint8_t>& v) {
    u64(v.size());
    out.insert(out.end(), v.begin(), v.end());
  }
};

// reader that names the field it was reading when the blob ends early or holds nonsense
struct Reader {
  const std::vector<std::uint8_t>& in;
  std::size_t pos = 0;
  std::size_t end = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("curriculum state: " + what + " (at byte " + std::to_string(pos) + " of " +
                             std::to_string(in.size()) + ")");
  }
  void need(std::size_t n, const char* field) const {
    if (n > end - pos) fail(std::string("truncated while reading ") + field);
  }
  std::uint64_t u64(const char* field) {
    need(8, field);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(in[pos + i]) << (8 * i);
    pos += 8;
    return v;
  }
  std::int64_t i64(const char* field) { return static_cast<std::int64_t>(u64(field)); }
  double f64(const char* field) {
    const std::uint64_t b = u64(field);
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  std::size_t count(const char* field, std::size_t elem) {
    const std::uint64_t n = u64(field);
    if (n > (end - pos) / elem) fail(std::string("truncated while reading ") + field + " (" + std::to_string(n) + " entries)");
    return static_cast<std::size_t>(n);
  }
  std::string str(const char* field) {
    const std::size_t n = count(field, 1);
    std::string s(in.begin() + static_cast<long>(pos), in.begin() + static_cast<long>(pos + n));
    pos += n;
    return s;
  }
  std::vector<double> f64s(const char* field) {
    std::vector<double> v(count(field, 8));
    for (double& x : v) x = f64(field);
    return v;
  }
  std::vector<std::int64_t> i64s(const char* field) {
    std::vector<std::int64_t> v(count(field, 8));
    for (std::int64_t& x : v) x = i64(field);
    return v;
  }
  std::vector<std::uint8_t> u8s(const char* field) {
    const std::size_t n = count(field, 1);
    std::vector<std::uint8_t> v(in.begin() + static_cast<long>(pos), in.begin() + static_cast<long>(pos + n));
    pos += n;
    return v;
  }
};

constexpr char kMagic[8] = {'H', 'E', 'R', 'D', 'C', 'U', 'R', '1'};

void write_stats(Writer& w, const TaskStats& s) {
  const TaskStats::Raw r = s.raw();
  w.f64s(r.open_sum);
  w.f64s(r.cur);
  w.f64s(r.prev);
  w.f64s(r.ring);
  w.i64s(r.open_count);
  w.i64s(r.last_count);
  w.i64s(r.total_count);
  w.i64s(r.ring_size);
  w.i64s(r.ring_head);
  w.u8s(r.has_cur);
  w.u8s(r.has_prev);
}

TaskStats::Raw read_stats(Reader& rd) {
  TaskStats::Raw r;
  r.open_sum = rd.f64s("open stage sums");
  r.cur = rd.f64s("estimates R_j");
  r.prev = rd.f64s("estimates R_j-1");
  r.ring = rd.f64s("window values");
  r.open_count = rd.i64s("open stage counts");
  r.last_count = rd.i64s("stage counts");
  r.total_count = rd.i64s("total counts");
  r.ring_size = rd.i64s("window sizes");
  r.ring_head = rd.i64s("window heads");
  r.has_cur = rd.u8s("estimate flags");
  r.has_prev = rd.u8s("progress flags");
  return r;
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

// layout (little-endian): magic "HERDCUR1", version, strategy, task count, task-space fingerprint,
// estimator kind / window / unsampled policy, iteration, stage, RNG state and increment,
// distribution, reward statistics, |GAE| statistics, then FNV-1a-64 of everything before it
std::vector<std::uint8_t> Curriculum::save_state() const {
  Writer w;
  w.out.insert(w.out.end(), kMagic, kMagic + 8);
  w.u64(kStateVersion);
  w.str(config_.method);
  w.u64(static_cast<std::uint64_t>(space_.num_tasks()));
  w.u64(space_.fingerprint());
  w.str(estimator_name(config_.estimator.kind));
  w.u64(static_cast<std::uint64_t>(config_.estimator.window));
  w.str(unsampled_name(config_.estimator.unsampled));
  w.i64(iteration_);
  w.i64(stage_);
  w.u64(rng_.raw_state());
  w.u64(rng_.raw_increment());
  w.f64s(dist_);
  write_stats(w, reward_);
  write_stats(w, gae_);
  w.u64(fnv1a(w.out.data(), w.out.size()));
  return w.out;
}

void Curriculum::load_state(const std::vector<std::uint8_t>& blob) {
  Reader rd{blob};
  rd.end = blob.size();
  if (blob.size() < 8 || std::memcmp(blob.data(), kMagic, 8) != 0)
    rd.fail("not a curriculum state (magic bytes differ from HERDCUR1)");
  if (blob.size() < 8 + 8 + 8) rd.fail("truncated: only " + std::to_string(blob.size()) + " bytes");
  // checksum first: any flipped byte is reported as corruption, not as a field error
  rd.end = blob.size() - 8;
  {
    Reader tail{blob, rd.end, blob.size()};
    const std::uint64_t stored = tail.u64("checksum");
    if (stored != fnv1a(blob.data(), rd.end)) rd.fail("checksum mismatch: the blob is corrupt or truncated");
  }
  rd.pos = 8;
  const std::uint64_t version = rd.u64("version");
  if (version != kStateVersion)
    rd.fail("version " + std::to_string(version) + " is not supported (this build reads version " +
            std::to_string(kStateVersion) + ")");
  const std::string strategy = rd.str("strategy");
  if (strategy != config_.method) rd.fail("saved with strategy '" + strategy + "', this curriculum is '" + config_.method + "'");
  const std::uint64_t n = rd.u64("task count");
  if (n != static_cast<std::uint64_t>(space_.num_tasks()))
    rd.fail("saved for " + std::to_string(n) + " tasks, this task space has " + std::to_string(space_.num_tasks()));
  if (rd.u64("task-space fingerprint") != space_.fingerprint())
    rd.fail("saved for another task space (same size, different dimensions, options or ranges)");
  const std::string est = rd.str("estimator");
  if (est != estimator_name(config_.estimator.kind))
    rd.fail("saved with estimator '" + est + "', this curriculum uses '" + estimator_name(config_.estimator.kind) + "'");
  const std::uint64_t window = rd.u64("estimator window");
  if (config_.estimator.kind == EstimatorKind::Window && window != static_cast<std::uint64_t>(config_.estimator.window))
    rd.fail("saved with window " + std::to_string(window) + ", this curriculum uses " + std::to_string(config_.estimator.window));
  const std::string unsampled = rd.str("unsampled policy");
  if (unsampled != unsampled_name(config_.estimator.unsampled))
    rd.fail("saved with unsampled policy '" + unsampled + "', this curriculum uses '" +
            unsampled_name(config_.estimator.unsampled) + "'");
  const std::int64_t iteration = rd.i64("iteration");
  const std::int64_t stage = rd.i64("stage");
  if (iteration < 0 || stage < 0 || stage != iteration / config_.stage_length)
    rd.fail("iteration " + std::to_string(iteration) + " and stage " + std::to_string(stage) +
            " do not fit stage_length " + std::to_string(config_.stage_length));
  const std::uint64_t rng_state = rd.u64("rng state");
  const std::uint64_t rng_inc = rd.u64("rng increment");
  Pcg32 rng;
  if (!rng.set_raw(rng_state, rng_inc)) rd.fail("rng increment is even (not a PCG32 state)");
  std::vector<double> dist = rd.f64s("distribution");
  if (dist.size() != n) rd.fail("distribution has " + std::to_string(dist.size()) + " entries, expected " + std::to_string(n));
  double sum = 0.0;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (!std::isfinite(dist[i]) || dist[i] < 0.0)
      rd.fail("distribution entry " + std::to_string(i) + " = " + base::num(dist[i]));
    sum += dist[i];
  }
  if (std::abs(sum - 1.0) > 1e-9) rd.fail("distribution sums to " + base::num(sum) + ", not 1");
  TaskStats reward = reward_;
  TaskStats gae = gae_;
  try {
    reward.set_raw(read_stats(rd));
    gae.set_raw(read_stats(rd));
  } catch (const std::invalid_argument& e) {
    rd.fail(e.what());
  }
  if (rd.pos != rd.end) rd.fail(std::to_string(rd.end - rd.pos) + " unexpected bytes before the checksum");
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
