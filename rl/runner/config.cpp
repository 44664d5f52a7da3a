// The training config: one field list (visit_*) read from YAML, written back as YAML.
#include "rl/runner/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "base/format.h"
#include "terrain/generators.h"

#ifndef HERD_SOURCE_DIR
#error "rl/runner/config.cpp needs HERD_SOURCE_DIR (rl/runner/CMakeLists.txt defines it)"
#endif

namespace rl {

std::string task_config_dir() { return std::string(HERD_SOURCE_DIR) + "/rl/tasks"; }

std::string task_config_path(const std::string& task) {
  const std::string path = task_config_dir() + "/" + task + ".yaml";
  if (task.empty() || task.find('/') != std::string::npos || !std::filesystem::exists(path)) {
    std::string names;
    if (std::filesystem::is_directory(task_config_dir()))
      for (const auto& f : std::filesystem::directory_iterator(task_config_dir()))
        if (f.path().extension() == ".yaml") names += (names.empty() ? "" : ", ") + f.path().stem().string();
    throw std::invalid_argument("unknown task '" + task + "': no " + path + " (tasks: " + names + ")");
  }
  return path;
}

namespace {

// ---- the field list, once for reading and writing ----

template <class V>
void visit(V& v, CommandAxisConfig& a) {
  v.field("lo", a.lo);
  v.field("hi", a.hi);
  v.field("cells", a.cells);
}

template <class V>
void visit(V& v, rl::LocomotionConfig& c) {
  v.field("episode_length_s", c.episode_length_s);
  v.field("physics_dt", c.physics_dt);
  v.field("decimation", c.decimation);
  v.field("action_scale", c.action_scale);
  v.field("height_scan", c.height_scan);
  v.field("kp", c.kp);
  v.field("kd", c.kd);
  v.field("base_contact_threshold", c.base_contact_threshold);
  v.field("collision_threshold", c.collision_threshold);
  v.field("foot_contact_threshold", c.foot_contact_threshold);
  v.field("air_time_target", c.air_time_target);
  v.field("air_time_min_command", c.air_time_min_command);
  v.field("foot_clearance_target", c.foot_clearance_target);
  v.field("foot_clearance_std", c.foot_clearance_std);
  v.field("foot_clearance_tanh", c.foot_clearance_tanh);
  v.field("foot_clearance_swing", c.foot_clearance_swing);
  v.field("air_time_mode", c.air_time_mode);
  v.field("random_yaw", c.random_yaw);
  v.field("only_positive_rewards", c.only_positive_rewards);
  v.field("penalty_scale_start", c.penalty_scale_start);
  v.field("curriculum_signal", c.curriculum_signal);
  v.field("penalty_scale_rate", c.penalty_scale_rate);
  v.field("physics", c.physics);
  v.section("rewards", [&] {
    rl::RewardWeights& w = c.rewards;
    v.field(rl::reward_term_name(rl::kTrackLinVelXy), w.track_lin_vel_xy);
    v.field(rl::reward_term_name(rl::kTrackAngVelZ), w.track_ang_vel_z);
    v.field(rl::reward_term_name(rl::kLinVelZ), w.lin_vel_z);
    v.field(rl::reward_term_name(rl::kAngVelXy), w.ang_vel_xy);
    v.field(rl::reward_term_name(rl::kJointAcc), w.joint_acc);
    v.field(rl::reward_term_name(rl::kJointVel), w.joint_vel);
    v.field(rl::reward_term_name(rl::kJointTorque), w.joint_torque);
    v.field(rl::reward_term_name(rl::kActionRate), w.action_rate);
    v.field(rl::reward_term_name(rl::kCollisions), w.collisions);
    v.field(rl::reward_term_name(rl::kFeetAirTime), w.feet_air_time);
    v.field(rl::reward_term_name(rl::kFlatOrientation), w.flat_orientation);
    v.field(rl::reward_term_name(rl::kFeetSlide), w.feet_slide);
    v.field(rl::reward_term_name(rl::kFootClearance), w.foot_clearance);
  });
  v.section("noise", [&] {
    rl::ObsNoise& n = c.noise;
    v.field("enabled", n.enabled);
    v.field("lin_vel", n.lin_vel);
    v.field("ang_vel", n.ang_vel);
    v.field("gravity", n.gravity);
    v.field("joint_pos", n.joint_pos);
    v.field("joint_vel", n.joint_vel);
    v.field("height", n.height);
  });
  v.section("randomization", [&] {
    rl::Randomization& r = c.randomization;
    v.field("friction_lo", r.friction_lo);
    v.field("friction_hi", r.friction_hi);
    v.field("added_mass_lo", r.added_mass_lo);
    v.field("added_mass_hi", r.added_mass_hi);
    v.field("push", r.push);
    v.field("push_interval_lo", r.push_interval_lo);
    v.field("push_interval_hi", r.push_interval_hi);
    v.field("push_vel", r.push_vel);
  });
}

template <class V>
void visit(V& v, curriculum::CurriculumConfig& c) {
  v.field("method", c.method);  // lp | alp | plr | lrpc | sc | uniform
  v.field("beta", c.beta);
  v.field("floor", c.floor);
  v.field("stage_length", c.stage_length);
  v.section("estimator", [&] {
    v.field("kind", c.estimator.kind);
    v.field("ema_alpha", c.estimator.ema_alpha);
    v.field("window", c.estimator.window);
    v.field("unsampled", c.estimator.unsampled);
  });
  v.section("sc", [&] {
    v.field("dim", c.sc.dim);
    v.field("base", c.sc.base);
    v.field("gain", c.sc.gain);
    v.field("rate", c.sc.rate);
    v.field("center", c.sc.center);
  });
  v.section("plr", [&] {
    v.field("prioritization", c.plr.prioritization);
    v.field("beta", c.plr.beta);
  });
  v.field("seed", c.seed);
}

template <class V>
void visit(V& v, rl::PpoConfig& c) {
  v.field("actor_hidden", c.actor_hidden);
  v.field("critic_hidden", c.critic_hidden);
  v.field("init_noise_std", c.init_noise_std);
  v.field("num_steps_per_env", c.num_steps_per_env);
  v.field("gamma", c.gamma);
  v.field("lam", c.lam);
  v.field("num_learning_epochs", c.num_learning_epochs);
  v.field("num_mini_batches", c.num_mini_batches);
  v.field("clip_param", c.clip_param);
  v.field("use_clipped_value_loss", c.use_clipped_value_loss);
  v.field("value_loss_coef", c.value_loss_coef);
  v.field("entropy_coef", c.entropy_coef);
  v.field("max_grad_norm", c.max_grad_norm);
  v.field("learning_rate", c.learning_rate);
  v.field("schedule", c.schedule);
  v.field("desired_kl", c.desired_kl);
  v.field("empirical_normalization", c.empirical_normalization);
  v.section("symmetry", [&] {
    v.field("use_data_augmentation", c.symmetry.use_data_augmentation);
    v.field("use_mirror_loss", c.symmetry.use_mirror_loss);
    v.field("mirror_loss_coeff", c.symmetry.mirror_loss_coeff);
  });
  v.field("num_chunks", c.num_chunks);
  v.field("backend", c.backend);
  v.field("num_threads", c.num_threads);
}

template <class V>
void visit(V& v, TrainConfig& c) {
  v.field("experiment_name", c.experiment_name);
  v.field("run_name", c.run_name);
  v.field("seed", c.seed);
  v.field("num_envs", c.num_envs);
  v.field("max_iterations", c.max_iterations);
  v.field("save_interval", c.save_interval);
  v.field("num_threads", c.num_threads);
  v.field("init_at_random_ep_len", c.init_at_random_ep_len);
  v.field("max_blown_up_share", c.max_blown_up_share);
  v.field("logger", c.logger);
  v.section("env", [&] { visit(v, c.env); });
  v.section("tasks", [&] {
    v.section("vx", [&] { visit(v, c.tasks.vx); });
    v.section("vy", [&] { visit(v, c.tasks.vy); });
    v.section("wz", [&] { visit(v, c.tasks.wz); });
    v.field("terrain", c.tasks.terrain);
    v.field("terrain_level", c.tasks.terrain_level);
    v.field("terrain_levels", c.tasks.terrain_levels);
  });
  v.section("curriculum", [&] { visit(v, c.curriculum); });
  v.section("ppo", [&] { visit(v, c.ppo); });
}

// ---- reading ----

// keys of older configs and their names now: reading an old one is an error naming the new one
const std::pair<const char*, const char*> kRenamedKeys[] = {{"curriculum.strategy", "curriculum.method"}};

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

class Reader {
 public:
  Reader(const YAML::Node& root, std::string source, std::set<std::string> override_keys)
      : source_(std::move(source)), overrides_(std::move(override_keys)) {
    stack_.push_back(root);
  }

  template <class T>
  void field(const char* key, T& out) {
    const YAML::Node& cur = stack_.back();
    used_.back().insert(key);
    if (!cur[key]) return;
    convert(cur[key], path(key), out);
  }

  void section(const char* key, const std::function<void()>& body) {
    const YAML::Node cur = stack_.back();
    used_.back().insert(key);
    if (!cur[key]) return;
    const YAML::Node sub = cur[key];
    if (!sub.IsMap()) throw std::invalid_argument(where(path(key)) + ": key '" + path(key) + "' must be a map, not '" + scalar_text(sub) + "'");
    stack_.push_back(sub);
    used_.emplace_back();
    prefix_.push_back(key);
    body();
    check_unknown();
    prefix_.pop_back();
    used_.pop_back();
    stack_.pop_back();
  }

  // the keys of the current map that no field consumed; a renamed key names its new name
  void check_unknown() const {
    for (const auto& kv : stack_.back()) {
      const std::string k = kv.first.as<std::string>(), p = path(k);
      if (used_.back().count(k)) continue;
      for (const auto& [old_key, new_key] : kRenamedKeys)
        if (p == old_key) throw std::invalid_argument(where(p) + ": key '" + p + "' was renamed to '" + new_key + "'");
      throw std::invalid_argument(where(p) + ": unknown key '" + p + "'");
    }
  }

 private:
  std::string path(const std::string& key) const {
    std::string p;
    for (const auto& s : prefix_) p += s + ".";
    return p + key;
  }
  // the override that set a key, else the file
  std::string where(const std::string& key) const {
    for (const auto& o : overrides_)
      if (o == key || key.rfind(o + ".", 0) == 0) return "override '" + o + "'";
    return source_;
  }
  [[noreturn]] void bad(const YAML::Node& n, const std::string& key, const char* expected) const {
    throw std::invalid_argument(where(key) + ": bad value '" + scalar_text(n) + "' for key '" + key + "': expected " + expected);
  }
  template <class T>
  void as_scalar(const YAML::Node& n, const std::string& key, T& out, const char* expected) {
    if (!n.IsScalar()) bad(n, key, expected);
    try {
      out = n.as<T>();
    } catch (const YAML::Exception&) {
      bad(n, key, expected);
    }
  }
  void convert(const YAML::Node& n, const std::string& key, double& out) { as_scalar(n, key, out, "a number"); }
  void convert(const YAML::Node& n, const std::string& key, int& out) { as_scalar(n, key, out, "an integer"); }
  void convert(const YAML::Node& n, const std::string& key, uint64_t& out) {
    if (n.IsScalar() && !n.Scalar().empty() && n.Scalar()[0] == '-') bad(n, key, "a non-negative integer");
    as_scalar(n, key, out, "a non-negative integer");
  }
  void convert(const YAML::Node& n, const std::string& key, bool& out) { as_scalar(n, key, out, "true or false"); }
  void convert(const YAML::Node& n, const std::string& key, std::string& out) {
    if (n.IsNull()) {
      out.clear();
      return;
    }
    as_scalar(n, key, out, "a string");
  }
  void convert(const YAML::Node& n, const std::string& key, rl::LrSchedule& out) {
    std::string s;
    as_scalar(n, key, s, "adaptive or fixed");
    if (s == "adaptive") out = rl::LrSchedule::Adaptive;
    else if (s == "fixed") out = rl::LrSchedule::Fixed;
    else bad(n, key, "adaptive or fixed");
  }
  void convert(const YAML::Node& n, const std::string& key, rl::Backend& out) {
    std::string s;
    as_scalar(n, key, s, "eigen or onednn");
    if (s == "eigen") out = rl::Backend::Eigen;
    else if (s == "onednn") out = rl::Backend::Onednn;
    else bad(n, key, "eigen or onednn");
  }
  void convert(const YAML::Node& n, const std::string& key, curriculum::EstimatorKind& out) {
    std::string s;
    as_scalar(n, key, s, "mean, ema or window");
    try {
      out = curriculum::estimator_from_name(s);
    } catch (const std::exception&) {
      bad(n, key, "mean, ema or window");
    }
  }
  void convert(const YAML::Node& n, const std::string& key, curriculum::UnsampledPolicy& out) {
    std::string s;
    as_scalar(n, key, s, "carry or hold");
    try {
      out = curriculum::unsampled_from_name(s);
    } catch (const std::exception&) {
      bad(n, key, "carry or hold");
    }
  }
  template <class T>
  void convert(const YAML::Node& n, const std::string& key, std::vector<T>& out) {
    if (!n.IsSequence()) bad(n, key, "a list");
    std::vector<T> v(n.size());
    for (size_t i = 0; i < n.size(); ++i) convert(n[i], key + "[" + std::to_string(i) + "]", v[i]);
    out = std::move(v);
  }

  std::string source_;
  std::set<std::string> overrides_;
  std::vector<YAML::Node> stack_;
  std::vector<std::set<std::string>> used_{1};
  std::vector<std::string> prefix_;
};

// ---- writing ----

class Writer {
 public:
  explicit Writer(YAML::Emitter& e) : e_(e) {}
  template <class T>
  void field(const char* key, const T& x) {
    e_ << YAML::Key << key << YAML::Value;
    put(x);
  }
  void section(const char* key, const std::function<void()>& body) {
    e_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body();
    e_ << YAML::EndMap;
  }

 private:
  void put(double x) { e_ << base::num_double(x); }
  void put(int x) { e_ << x; }
  void put(uint64_t x) { e_ << x; }
  void put(bool x) { e_ << (x ? "true" : "false"); }
  void put(const std::string& x) { e_ << YAML::DoubleQuoted << x; }
  void put(curriculum::EstimatorKind x) { e_ << curriculum::estimator_name(x); }
  void put(curriculum::UnsampledPolicy x) { e_ << curriculum::unsampled_name(x); }
  void put(rl::LrSchedule x) { e_ << (x == rl::LrSchedule::Adaptive ? "adaptive" : "fixed"); }
  void put(rl::Backend x) { e_ << (x == rl::Backend::Onednn ? "onednn" : "eigen"); }
  template <class T>
  void put(const std::vector<T>& v) {
    e_ << YAML::Flow << YAML::BeginSeq;
    for (const auto& x : v) put(x);
    e_ << YAML::EndSeq;
  }
  YAML::Emitter& e_;
};

// a key given twice in one map is an error (YAML keeps the first silently); at most kMaxNodes nodes
// are walked, so aliases cannot make the walk explode
void check_duplicate_keys(const YAML::Node& n, const std::string& path, const std::string& source, long& budget) {
  constexpr long kMaxNodes = 100000;
  if (--budget < 0) throw std::invalid_argument(source + ": more than " + std::to_string(kMaxNodes) + " YAML nodes");
  if (n.IsSequence())
    for (const YAML::Node& e : n) check_duplicate_keys(e, path, source, budget);
  if (!n.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string k = scalar_text(kv.first), p = path.empty() ? k : path + "." + k;
    if (!seen.insert(k).second) throw std::invalid_argument(source + ": key '" + p + "' appears twice");
    check_duplicate_keys(kv.second, p, source, budget);
  }
}

// "a.b.c=value" -> the node at a.b.c set to YAML::Load(value) (maps created on the way)
std::string apply_override(YAML::Node& root, const std::string& ov) {
  const size_t eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("override '" + ov + "': expected key.path=value");
  const std::string key = ov.substr(0, eq), text = ov.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("override '" + ov + "': bad value '" + text + "': " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw std::invalid_argument("override '" + ov + "': empty key component in '" + key + "'");
    parts.push_back(p);
  }
  // walk with fresh node handles (yaml-cpp node assignment rebinds)
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap()) throw std::invalid_argument("override '" + ov + "': '" + parts[i] + "' is not a section");
    if (!next) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  return key;
}

}  // namespace

TrainConfig parse_train_config(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": malformed YAML: " + e.what());
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw std::invalid_argument(source + ": the config must be a map of keys");
  long budget = 100000;
  check_duplicate_keys(root, "", source, budget);
  std::set<std::string> keys;
  for (const auto& ov : overrides) keys.insert(apply_override(root, ov));
  TrainConfig c;
  Reader r(root, source, keys);
  visit(r, c);
  r.check_unknown();
  validate(c);
  return c;
}

TrainConfig load_train_config(const std::string& file, const std::vector<std::string>& overrides) {
  // a directory reads as nothing and a device (/dev/zero) without end: refuse both before reading
  constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(file, ec);
  if (std::filesystem::is_directory(st)) throw std::invalid_argument("config file " + file + ": is a directory");
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw std::invalid_argument("config file " + file + ": not a regular file");
  if (std::filesystem::exists(st) && std::filesystem::file_size(file, ec) > kMaxConfigBytes)
    throw std::invalid_argument("config file " + file + ": " + std::to_string(std::filesystem::file_size(file, ec)) +
                                " bytes, more than a config's 1 MiB");
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("cannot read config file " + file);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_train_config(ss.str(), file, overrides);
}

std::string to_yaml(const TrainConfig& c) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  Writer w(e);
  visit(w, const_cast<TrainConfig&>(c));
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void validate(const TrainConfig& c) {
  auto req = [](bool ok, const std::string& key, const std::string& value, const char* what) {
    if (!ok) throw std::invalid_argument("config key '" + key + "' = " + value + ": " + what);
  };
  req(!c.experiment_name.empty() && c.experiment_name.find('/') == std::string::npos, "experiment_name",
      "'" + c.experiment_name + "'", "must be a non-empty name without '/'");
  req(c.run_name.find('/') == std::string::npos, "run_name", "'" + c.run_name + "'", "must not contain '/'");
  req(c.logger == "tensorboard" || c.logger == "none", "logger", "'" + c.logger + "'", "must be tensorboard or none");
  req(c.num_envs >= 1, "num_envs", std::to_string(c.num_envs), "must be >= 1");
  req(c.max_iterations >= 0, "max_iterations", std::to_string(c.max_iterations), "must be >= 0");
  req(c.save_interval >= 1, "save_interval", std::to_string(c.save_interval), "must be >= 1");
  req(c.num_threads >= 1, "num_threads", std::to_string(c.num_threads), "must be >= 1");
  // more threads than 4 per core only add contention (and 1e5 of them exhaust the machine)
  const int cores = std::max(1u, std::thread::hardware_concurrency()), max_threads = 4 * cores;
  const std::string per_core = "must be <= 4 x this machine's " + std::to_string(cores) + " cores (" + std::to_string(max_threads) + ")";
  req(c.num_threads <= max_threads, "num_threads", std::to_string(c.num_threads), per_core.c_str());
  req(c.ppo.num_threads <= max_threads, "ppo.num_threads", std::to_string(c.ppo.num_threads), per_core.c_str());
  // stated limits, checked before the networks and storage are allocated
  constexpr int kMaxWidth = 8192, kMaxLayers = 16, kMaxCells = 100000, kMaxTasks = 1000000;
  for (const auto& [name, widths] : {std::pair{"ppo.actor_hidden", &c.ppo.actor_hidden}, {"ppo.critic_hidden", &c.ppo.critic_hidden}}) {
    req(widths->size() <= size_t(kMaxLayers), name, std::to_string(widths->size()) + " layers", "must have at most 16 layers");
    for (size_t i = 0; i < widths->size(); ++i)
      req((*widths)[i] <= kMaxWidth, std::string(name) + "[" + std::to_string(i) + "]", std::to_string((*widths)[i]),
          "must be <= 8192");
  }
  req(int64_t(c.num_envs) * std::max(1, c.ppo.num_steps_per_env) <= INT_MAX, "num_envs", std::to_string(c.num_envs),
      "times ppo.num_steps_per_env must fit an int");
  int64_t tasks = 1;
  req(c.max_blown_up_share >= 0 && c.max_blown_up_share <= 1, "max_blown_up_share", base::num(c.max_blown_up_share),
      "must be in [0, 1]");
  for (const auto& [name, a] : {std::pair{"vx", c.tasks.vx}, {"vy", c.tasks.vy}, {"wz", c.tasks.wz}}) {
    req(std::isfinite(a.lo) && a.lo >= 0, std::string("tasks.") + name + ".lo", std::to_string(a.lo), "must be >= 0 (a |command| range)");
    req(std::isfinite(a.hi) && a.hi >= a.lo, std::string("tasks.") + name + ".hi", std::to_string(a.hi), "must be >= lo");
    req(a.cells >= 1 && a.cells <= kMaxCells, std::string("tasks.") + name + ".cells", std::to_string(a.cells),
        "must be in 1..100000");
    tasks *= a.cells;
  }
  req(tasks * int64_t(std::max<size_t>(1, c.tasks.terrain.size())) <= kMaxTasks, "tasks.*.cells",
      std::to_string(tasks) + " cells", "the task space may have at most 1000000 tasks");
  req(!c.tasks.terrain.empty(), "tasks.terrain", "[]", "needs at least one terrain type");
  for (const auto& t : c.tasks.terrain) {
    try {
      terrain::parse_terrain_type(t);
    } catch (const std::exception& e) {
      req(false, "tasks.terrain", "'" + t + "'", e.what());
    }
  }
  req(c.tasks.terrain_level >= 0 && c.tasks.terrain_level < terrain::kNumLevels, "tasks.terrain_level",
      std::to_string(c.tasks.terrain_level), "must be in 0..3");
  for (size_t i = 0; i < c.tasks.terrain_levels.size(); ++i) {
    const int l = c.tasks.terrain_levels[i];
    req(l >= 0 && l < terrain::kNumLevels, "tasks.terrain_levels[" + std::to_string(i) + "]", std::to_string(l), "must be in 0..3");
    for (size_t k = 0; k < i; ++k)
      req(c.tasks.terrain_levels[k] != l, "tasks.terrain_levels[" + std::to_string(i) + "]", std::to_string(l),
          "appears twice");
  }
  try {
    curriculum::strategy_from_name(c.curriculum.method);
  } catch (const std::exception& e) {
    req(false, "curriculum.method", "'" + c.curriculum.method + "'", e.what());
  }
  rl::validate(c.env);
  rl::validate(c.ppo);
  curriculum::TaskSpace space(task_space_config(c.tasks));
  curriculum::validate(c.curriculum, space);
}

curriculum::TaskSpaceConfig task_space_config(const TaskSpaceSpec& t) {
  curriculum::TaskSpaceConfig cfg;
  for (const auto& [name, a] : {std::pair{"vx", t.vx}, {"vy", t.vy}, {"wz", t.wz}}) {
    if (a.hi <= a.lo) continue;  // a constant |command|: not a dimension
    curriculum::DimensionConfig d;
    d.name = name;
    d.kind = curriculum::DimKind::Continuous;
    d.lo = a.lo;
    d.hi = a.hi;
    d.cells = a.cells;
    cfg.dims.push_back(d);
  }
  if (t.terrain.size() > 1 || cfg.dims.empty()) {
    curriculum::DimensionConfig d;
    d.name = "terrain";
    d.kind = curriculum::DimKind::Categorical;
    d.options = t.terrain;
    cfg.dims.push_back(d);
  }
  if (t.terrain_levels.size() > 1) {
    curriculum::DimensionConfig d;
    d.name = "level";
    d.kind = curriculum::DimKind::Categorical;
    for (int l : t.terrain_levels) d.options.push_back("L" + std::to_string(l));
    cfg.dims.push_back(d);
  }
  return cfg;
}

terrain::TerrainKey task_terrain(const TaskSpaceSpec& t, const curriculum::TaskSpace& space, int task) {
  std::string type = t.terrain.front();
  if (space.has_dim("terrain")) type = space.category_name(task, space.dim_index("terrain"));
  int level = t.terrain_levels.empty() ? t.terrain_level : t.terrain_levels.front();
  if (space.has_dim("level")) level = t.terrain_levels.at(space.category(task, space.dim_index("level")));
  return terrain::normalize({terrain::parse_terrain_type(type), level});
}

std::vector<terrain::TerrainKey> task_terrain_keys(const TaskSpaceSpec& t) {
  const std::vector<int> levels = t.terrain_levels.empty() ? std::vector<int>{t.terrain_level} : t.terrain_levels;
  std::vector<terrain::TerrainKey> keys;
  for (const auto& type : t.terrain)
    for (int l : levels) {
      const terrain::TerrainKey k = terrain::normalize({terrain::parse_terrain_type(type), l});
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  return keys;
}

rl::TaskInfo task_info_from_cells(const TaskSpaceSpec& t, const curriculum::TaskSpace& space, int task,
                                  const std::function<curriculum::Interval(int dim)>& interval) {
  if (task < 0 || task >= space.num_tasks())
    throw std::out_of_range("task id " + std::to_string(task) + " outside 0.." + std::to_string(space.num_tasks() - 1));
  rl::TaskInfo info;
  const std::array<std::pair<const char*, CommandAxisConfig>, 3> axes = {{{"vx", t.vx}, {"vy", t.vy}, {"wz", t.wz}}};
  for (int a = 0; a < 3; ++a) {
    const auto& [name, axis] = axes[a];
    if (space.has_dim(name)) {
      const curriculum::Interval iv = interval(space.dim_index(name));
      info.command[a] = {iv.a, iv.b, true};
    } else {
      info.command[a] = {axis.lo, axis.hi, true};
    }
  }
  info.terrain = task_terrain(t, space, task);
  return info;
}

}  // namespace rl
