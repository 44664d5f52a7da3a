#include "tools/support/bench.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <thread>

#include "base/format.h"
#include "rl/runner/rollout.h"
#include "robot/anymal_d.h"

namespace tools {

namespace {

// the training layout's fields, and the half size of the square the prototypes spawn in
struct SceneSpec {
  BenchScene scene;
  const char* name;
  terrain::TerrainKey key;
  bool contacts;
  double spawn_half;  // m; 0: every prototype at the origin
};

const SceneSpec kScenes[] = {
    {BenchScene::Flat, "flat", {terrain::TerrainType::Flat, 0}, true, 0.0},
    {BenchScene::Rough, "rough", {terrain::TerrainType::Rough, 3}, true, 8.0},
    {BenchScene::Stairs, "stairs", {terrain::TerrainType::StairsUp, 2}, true, 3.0},
    {BenchScene::NoContacts, "no_contacts", {terrain::TerrainType::Flat, 0}, false, 0.0},
};

const SceneSpec& spec(BenchScene s) {
  for (const SceneSpec& x : kScenes)
    if (x.scene == s) return x;
  throw std::invalid_argument("bench: unknown scene id " + std::to_string(int(s)));
}

void check_list(const std::vector<int>& xs, const char* flag, int lo, int hi, bool allow_empty) {
  if (xs.empty() && !allow_empty) throw std::invalid_argument(std::string(flag) + " needs at least one value");
  for (int x : xs)
    if (x < lo || x > hi)
      throw std::invalid_argument(std::string(flag) + " " + std::to_string(x) + " must be in [" + std::to_string(lo) +
                                  ", " + std::to_string(hi) + "]");
}

void check_int(int x, const char* flag, int lo, int hi) {
  if (x < lo || x > hi)
    throw std::invalid_argument(std::string(flag) + " " + std::to_string(x) + " must be in [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

std::vector<double> rates(const std::vector<BenchTiming>& reps, bool cpu) {
  std::vector<double> r;
  for (const BenchTiming& t : reps) {
    const double s = cpu ? t.cpu_s : t.wall_s;
    if (s > 0.0) r.push_back(double(t.env_steps) / s);
  }
  return r;
}

}  // namespace

const std::vector<BenchScene>& all_bench_scenes() {
  static const std::vector<BenchScene> all = {BenchScene::Flat, BenchScene::Rough, BenchScene::Stairs,
                                              BenchScene::NoContacts};
  return all;
}

const char* bench_scene_name(BenchScene s) { return spec(s).name; }

BenchScene parse_bench_scene(const std::string& name) {
  for (const SceneSpec& x : kScenes)
    if (name == x.name) return x.scene;
  throw std::invalid_argument("unknown scene '" + name + "' (valid: flat, rough, stairs, no_contacts)");
}

BenchOptions full_bench_options() { return BenchOptions{}; }

BenchOptions quick_bench_options() {
  BenchOptions o;
  o.envs = {1, 64, 4096};
  o.repeats = 3;
  o.cell_seconds = 0.1;
  o.cell_budget = 1.5;
  o.prototypes = 16;
  o.policy_envs = {4096};
  return o;
}

void check_bench_options(const BenchOptions& o) {
  if (o.scenes.empty()) throw std::invalid_argument("--scenes needs at least one scene");
  check_list(o.envs, "--envs", 1, 1 << 20, false);
  check_list(o.threads, "--threads", 1, 256, false);
  check_list(o.policy_envs, "--policy-envs", 1, 1 << 20, true);
  check_int(o.repeats, "--repeats", 1, 1000);
  check_int(o.steps, "--steps", 0, 10000000);
  check_int(o.max_steps, "max_steps", 1, 10000000);
  check_int(o.settle_steps, "--settle", 0, 1000000);
  check_int(o.prototypes, "--prototypes", 1, 1 << 20);
  check_int(o.patterns, "patterns", 1, 1024);
  check_int(o.decimation, "decimation", 1, 100);
  if (!std::isfinite(o.cell_seconds) || o.cell_seconds <= 0.0 || o.cell_seconds > 600.0)
    throw std::invalid_argument("--cell-seconds " + base::num_double(o.cell_seconds) + " must be in (0, 600]");
  if (!std::isfinite(o.cell_budget) || o.cell_budget <= 0.0 || o.cell_budget > 3600.0)
    throw std::invalid_argument("--cell-budget " + base::num_double(o.cell_budget) + " must be in (0, 3600]");
  if (!std::isfinite(o.noise) || o.noise < 0.0 || o.noise > 1.0)
    throw std::invalid_argument("--noise " + base::num_double(o.noise) + " must be in [0, 1] rad");
}

// ---- the workload ----

const float* BenchWorkload::targets_float(long long round) const {
  return targets_f.data() + std::size_t(round % patterns) * max_envs * njnt;
}

const double* BenchWorkload::targets_double(long long round) const {
  return targets_d.data() + std::size_t(round % patterns) * max_envs * njnt;
}

BenchWorkload make_bench_workload(const sim::Model& m, BenchScene scene, const BenchOptions& o, int max_envs) {
  check_bench_options(o);
  if (max_envs < 1) throw std::invalid_argument("bench: max_envs " + std::to_string(max_envs) + " must be >= 1");
  const SceneSpec& sp = spec(scene);
  BenchWorkload w;
  w.scene = scene;
  w.key = terrain::normalize(sp.key);
  w.contacts = sp.contacts;
  w.field = terrain::make_field(terrain::LayoutParams{}, w.key, o.seed);
  w.drop_height = robot::anymal_d_spawn_height;
  w.default_angles = robot::anymal_d_default_joint_angles(m);
  w.njnt = m.njnt;
  w.max_envs = max_envs;
  w.patterns = o.patterns;
  w.decimation = o.decimation;

  // prototypes: uniform in the scene's spawn square, on the highest ground under the footprint
  std::mt19937_64 rng(o.seed * 1000003ULL + std::uint64_t(scene) + 17);
  std::uniform_real_distribution<double> u(-sp.spawn_half, sp.spawn_half);
  const int k = std::min(o.prototypes, max_envs);
  for (int e = 0; e < k; ++e) {
    terrain::Spawn s;
    if (sp.spawn_half > 0.0) {
      s.x = u(rng);
      s.y = u(rng);
    }
    s.z = rl::footprint_ground(w.field, s.x, s.y);
    w.spawns.push_back(s);
  }

  // the target table: default + U(-noise, noise), patterns x envs x joints
  std::uniform_real_distribution<double> n(-o.noise, o.noise);
  const std::size_t size = std::size_t(w.patterns) * max_envs * w.njnt;
  w.targets_f.resize(size);
  w.targets_d.resize(size);
  for (std::size_t i = 0; i < size; ++i) {
    w.targets_f[i] = float(w.default_angles[i % w.njnt] + n(rng));
    w.targets_d[i] = double(w.targets_f[i]);  // both engines get the very same values
  }
  return w;
}

double wall_seconds() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> xs) {
  if (xs.empty()) return 0.0;
  std::sort(xs.begin(), xs.end());
  const std::size_t n = xs.size();
  return n % 2 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
}

// ---- MuJoCo's side ----

MujocoScene make_bench_mujoco_scene(const sim::Model& m, const BenchWorkload& w) {
  MujocoSceneOptions so;
  so.contacts = w.contacts;
  so.window_half = w.window_half;
  return MujocoScene(m, &w.field, so);
}

MjModelPtr make_bench_mj_model(const MujocoScene& scene) {
  mjModel* m = mj_copyModel(nullptr, scene.model());
  if (!m) throw std::runtime_error("mujoco bench: mj_copyModel failed");
  m->njmax = 100;
  m->nconmax = 50;
  m->nstack = 20000;
  return MjModelPtr(m);
}

void bench_mj_step(const MujocoScene& scene, const mjModel* model, mjData* d, const double* q_target) {
  scene.motor_torques(d, q_target, d->qfrc_applied + 6);
  for (int k = 0; k < 6; ++k) d->qfrc_applied[k] = 0.0;
  mj_step(model, d);
}

std::vector<MjDataPtr> settle_mujoco_prototypes(const MujocoScene& scene, const mjModel* model,
                                                const BenchWorkload& w, int settle_steps) {
  std::vector<MjDataPtr> protos;
  for (const terrain::Spawn& s : w.spawns) {
    mjData* d = mj_makeData(model);
    if (!d) throw std::runtime_error("mujoco bench: mj_makeData failed");
    protos.emplace_back(d);
    // MujocoScene::reset on the bench model: level base at the drop point, default angles, at rest
    mj_resetData(model, d);
    d->qpos[0] = s.x;
    d->qpos[1] = s.y;
    d->qpos[2] = s.z + w.drop_height;
    d->qpos[3] = 1.0;
    for (int j = 0; j < w.njnt; ++j) d->qpos[7 + j] = w.default_angles[j];
    mj_forward(model, d);
  }
  for (int k = 0; k < settle_steps; ++k)
    for (auto& d : protos) bench_mj_step(scene, model, d.get(), scene.default_angles().data());
  return protos;
}

std::size_t mujoco_bytes_per_env(const mjData* d) {
  return sizeof(mjData) + std::size_t(d->nbuffer) + std::size_t(d->nstack) * sizeof(mjtNum);
}

namespace {
// mjModel's size fields: the ints from nq up to and including nbuffer
std::vector<int> model_sizes(const mjModel* m) {
  const int* first = &m->nq;
  const int* last = &m->nbuffer;
  return std::vector<int>(first, last + 1);
}
}  // namespace

MujocoPool::MujocoPool(const mjModel* model, int size) : sizes_(model_sizes(model)), data_(std::size_t(size)) {
  if (size < 1) throw std::invalid_argument("mujoco pool: size " + std::to_string(size) + " must be >= 1");
  // two threads halve the page-fault time where a core is free
  auto make = [&](int begin, int end) {
    for (int e = begin; e < end; ++e) data_[e].reset(mj_makeData(model));
  };
  std::thread other(make, size / 2, size);
  make(0, size / 2);
  other.join();
  for (int e = 0; e < size; ++e)
    if (!data_[e]) throw std::runtime_error("mujoco pool: mj_makeData failed at env " + std::to_string(e));
}

void MujocoPool::check(const mjModel* model) const {
  if (model_sizes(model) != sizes_)
    throw std::logic_error("mujoco pool: the scene's mjModel sizes differ from the pool's (hfield window?)");
}

MujocoBenchEnvs::MujocoBenchEnvs(const MujocoScene& scene, const mjModel* model, const BenchWorkload& w,
                                 const std::vector<MjDataPtr>& prototypes, const MujocoPool& pool, int envs)
    : scene_(scene), model_(model), w_(w), pool_(pool), n_(envs) {
  if (envs < 1 || envs > pool.size())
    throw std::invalid_argument("mujoco bench: envs " + std::to_string(envs) + " must be in [1, " +
                                std::to_string(pool.size()) + "]");
  if (prototypes.empty()) throw std::invalid_argument("mujoco bench: no prototypes");
  pool.check(model);
  for (int e = 0; e < envs; ++e) {
    mjData* d = pool.data(e);
    const mjData* p = prototypes[e % prototypes.size()].get();
    mj_resetData(model, d);
    std::copy(p->qpos, p->qpos + model->nq, d->qpos);
    std::copy(p->qvel, p->qvel + model->nv, d->qvel);
    std::copy(p->qacc_warmstart, p->qacc_warmstart + model->nv, d->qacc_warmstart);
    d->time = p->time;
  }
}

BenchTiming MujocoBenchEnvs::run(int steps, int threads) {
  if (steps < 1 || threads < 1)
    throw std::invalid_argument("mujoco bench: steps " + std::to_string(steps) + " and threads " +
                                std::to_string(threads) + " must be >= 1");
  const int n = n_, nj = w_.njnt, parts = std::min(threads, n);
  const long long first = step_;
  // thread t steps envs [n t / parts, n (t + 1) / parts), every env one step before the next step
  auto work = [&](int t) {
    const int begin = int((long long)n * t / parts), end = int((long long)n * (t + 1) / parts);
    for (int k = 0; k < steps; ++k) {
      const double* target = w_.targets_double((first + k) / w_.decimation);
      for (int e = begin; e < end; ++e) bench_mj_step(scene_, model_, pool_.data(e), target + std::size_t(e) * nj);
    }
  };
  BenchTiming r;
  const double w0 = wall_seconds(), c0 = cpu_seconds();
  std::vector<std::thread> pool;
  for (int t = 1; t < parts; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  r.wall_s = wall_seconds() - w0;
  r.cpu_s = cpu_seconds() - c0;
  r.env_steps = (long long)n * steps;
  step_ += steps;
  return r;
}

double MujocoBenchEnvs::contacts_per_env() const {
  long long c = 0;
  for (int e = 0; e < n_; ++e) c += robot_terrain_contacts(scene_, pool_.data(e));
  return double(c) / double(size());
}

double MujocoBenchEnvs::base_z_mean() const {
  double z = 0.0;
  for (int e = 0; e < n_; ++e) {
    const mjData* d = pool_.data(e);
    z += d->qpos[2] - w_.field.height(d->qpos[0], d->qpos[1]);
  }
  return z / double(size());
}

long long MujocoBenchEnvs::warnings() const {
  long long n = 0;
  for (int e = 0; e < n_; ++e)
    for (int i = 0; i < mjNWARNING; ++i) n += pool_.data(e)->warning[i].number;
  return n;
}

// ---- statistics ----

double BenchCell::steps_per_s() const { return median(rates(reps, false)); }
double BenchCell::steps_per_cpu_s() const { return median(rates(reps, true)); }

double BenchCell::steps_per_s_min() const {
  const std::vector<double> r = rates(reps, false);
  return r.empty() ? 0.0 : *std::min_element(r.begin(), r.end());
}

double BenchCell::steps_per_s_max() const {
  const std::vector<double> r = rates(reps, false);
  return r.empty() ? 0.0 : *std::max_element(r.begin(), r.end());
}

double BenchPolicyCell::env_steps_per_s() const { return median(rates(reps, false)); }
double BenchPolicyCell::env_steps_per_cpu_s() const { return median(rates(reps, true)); }

std::vector<BenchRatio> bench_ratios(const std::vector<BenchCell>& cells) {
  std::vector<BenchRatio> out;
  for (const BenchCell& h : cells) {
    if (h.engine != "herd") continue;
    for (const BenchCell& mj : cells) {
      if (mj.engine != "mujoco" || mj.scene != h.scene || mj.envs != h.envs || mj.threads != h.threads) continue;
      BenchRatio r;
      r.scene = h.scene;
      r.envs = h.envs;
      r.threads = h.threads;
      const double hs = h.steps_per_s() / h.threads, ms = mj.steps_per_s() / mj.threads;
      r.herd_over_mujoco_per_core = ms > 0.0 ? hs / ms : 0.0;
      const double hc = h.steps_per_cpu_s(), mc = mj.steps_per_cpu_s();
      r.herd_over_mujoco_cpu = mc > 0.0 ? hc / mc : 0.0;
      out.push_back(r);
      break;
    }
  }
  return out;
}

// ---- the report ----

nlohmann::json bench_json(const BenchReport& r) {
  using nlohmann::json;
  json j;
  const BenchOptions& o = r.options;
  json scenes = json::array();
  for (BenchScene s : o.scenes) scenes.push_back(bench_scene_name(s));
  j["options"] = {{"quick", r.quick},           {"scenes", scenes},
                  {"envs", o.envs},             {"threads", o.threads},
                  {"repeats", o.repeats},       {"cell_seconds", o.cell_seconds},
                  {"cell_budget", o.cell_budget},
                  {"steps", o.steps},           {"settle_steps", o.settle_steps},
                  {"prototypes", o.prototypes}, {"noise", o.noise},
                  {"decimation", o.decimation}, {"policy_envs", o.policy_envs},
                  {"seed", o.seed},             {"dt", 0.005},
                  {"profile", o.profile}};
  j["results"] = json::array();
  for (const BenchCell& c : r.cells) {
    json reps = json::array();
    for (const BenchTiming& t : c.reps) reps.push_back({{"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}, {"env_steps", t.env_steps}});
    j["results"].push_back({{"engine", c.engine},
                            {"scene", bench_scene_name(c.scene)},
                            {"envs", c.envs},
                            {"threads", c.threads},
                            {"steps_per_s", c.steps_per_s()},
                            {"steps_per_cpu_s", c.steps_per_cpu_s()},
                            {"steps_per_s_min", c.steps_per_s_min()},
                            {"steps_per_s_max", c.steps_per_s_max()},
                            {"contacts_per_env", c.contacts_per_env},
                            {"base_z_mean", c.base_z_mean},
                            {"warnings", c.warnings},
                            {"steps_per_env", c.steps_per_env},
                            {"repetitions", reps}});
  }
  j["ratios"] = json::array();
  for (const BenchRatio& x : r.ratios)
    j["ratios"].push_back({{"scene", bench_scene_name(x.scene)},
                           {"envs", x.envs},
                           {"threads", x.threads},
                           {"herd_over_mujoco_per_core", x.herd_over_mujoco_per_core},
                           {"herd_over_mujoco_cpu", x.herd_over_mujoco_cpu}});
  j["policy_steps"] = json::array();
  for (const BenchPolicyCell& p : r.policy) {
    json reps = json::array();
    for (const BenchTiming& t : p.reps) reps.push_back({{"wall_s", t.wall_s}, {"cpu_s", t.cpu_s}, {"env_steps", t.env_steps}});
    j["policy_steps"].push_back({{"engine", "herd"},
                                 {"scene", bench_scene_name(p.scene)},
                                 {"envs", p.envs},
                                 {"threads", p.threads},
                                 {"env_steps_per_s", p.env_steps_per_s()},
                                 {"env_steps_per_cpu_s", p.env_steps_per_cpu_s()},
                                 {"physics_steps_per_s", p.env_steps_per_s() * o.decimation},
                                 {"steps_per_env", p.steps_per_env},
                                 {"repetitions", reps}});
  }
  j["profile"] = json::array();
  for (const BenchProfileCell& p : r.profile) {
    json stages = json::object();
    double total = 0.0;
    for (const auto& [name, sec] : p.stages) total += sec;
    for (const auto& [name, sec] : p.stages)
      stages[name] = {{"seconds", sec}, {"share", total > 0.0 ? sec / total : 0.0},
                      {"us_per_env_step", p.env_steps > 0 ? 1e6 * sec / double(p.env_steps) : 0.0}};
    j["profile"].push_back({{"engine", "herd"},
                            {"scene", bench_scene_name(p.scene)},
                            {"envs", p.envs},
                            {"threads", p.threads},
                            {"env_steps", p.env_steps},
                            {"stages", stages},
                            {"fcl_calls_per_env_step", p.env_steps > 0 ? double(p.fcl_calls) / double(p.env_steps) : 0.0}});
  }
  j["memory"] = {{"herd_bytes_per_env", r.herd_bytes_per_env},
                 {"herd_bytes_engine", {{"envs", r.herd_bytes_envs}, {"policy_step", r.herd_bytes_policy}}},
                 {"mujoco_bytes_per_env", r.mujoco_bytes_per_env}};
  j["lanes"] = r.lanes;
  j["hardware_threads"] = int(std::thread::hardware_concurrency());
  j["seconds"] = r.seconds;
  return j;
}

std::string bench_table(const BenchReport& r) {
  std::string s;
  char line[512];
  auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    s += line;
  };
  const BenchOptions& o = r.options;
  add("herd bench%s: physics steps/s of all envs (wall clock), medians of %d repetitions; Herd %d lanes\n",
      r.quick ? " --quick" : "", o.repeats, r.lanes);
  add("%-12s %6s %3s %14s %14s %9s %9s %8s %8s %7s %7s\n", "scene", "envs", "thr", "herd", "mujoco", "ratio/core",
      "ratio/cpu", "con herd", "con mj", "z herd", "z mj");
  for (const BenchCell& h : r.cells) {
    if (h.engine != "herd") continue;
    const BenchCell* mj = nullptr;
    for (const BenchCell& c : r.cells)
      if (c.engine == "mujoco" && c.scene == h.scene && c.envs == h.envs && c.threads == h.threads) mj = &c;
    const BenchRatio* ratio = nullptr;
    for (const BenchRatio& x : r.ratios)
      if (x.scene == h.scene && x.envs == h.envs && x.threads == h.threads) ratio = &x;
    add("%-12s %6d %3d %14.0f %14.0f %9.2fx %8.2fx %8.2f %8.2f %7.3f %7.3f\n", bench_scene_name(h.scene), h.envs,
        h.threads, h.steps_per_s(), mj ? mj->steps_per_s() : 0.0, ratio ? ratio->herd_over_mujoco_per_core : 0.0,
        ratio ? ratio->herd_over_mujoco_cpu : 0.0, h.contacts_per_env, mj ? mj->contacts_per_env : 0.0, h.base_z_mean,
        mj ? mj->base_z_mean : 0.0);
  }
  long long warnings = 0;
  for (const BenchCell& c : r.cells) warnings += c.warnings;
  if (warnings > 0) add("MuJoCo warnings (contact/constraint/stack full, bad qacc) over all cells: %lld\n", warnings);
  if (!r.policy.empty()) {
    add("\nHerd policy step (decimation %d, DC motor, 275-point height scan, zero actions)\n", o.decimation);
    add("%-12s %6s %3s %14s %14s %16s\n", "scene", "envs", "thr", "env steps/s", "per cpu s", "physics steps/s");
    for (const BenchPolicyCell& p : r.policy)
      add("%-12s %6d %3d %14.0f %14.0f %16.0f\n", bench_scene_name(p.scene), p.envs, p.threads, p.env_steps_per_s(),
          p.env_steps_per_cpu_s(), p.env_steps_per_s() * o.decimation);
  }
  if (!r.profile.empty()) {
    add("\nwhere Herd's physics time goes (sim::EngineProfile, share of the stage times; us per env step)\n");
    add("%-12s %6s", "scene", "envs");
    for (const auto& [name, sec] : r.profile[0].stages) add(" %10s", name.c_str());
    add(" %9s %8s\n", "us/step", "fcl/step");
    for (const BenchProfileCell& p : r.profile) {
      double total = 0.0;
      for (const auto& [name, sec] : p.stages) total += sec;
      add("%-12s %6d", bench_scene_name(p.scene), p.envs);
      for (const auto& [name, sec] : p.stages) add(" %9.1f%%", total > 0.0 ? 100.0 * sec / total : 0.0);
      const double steps = double(std::max<long long>(p.env_steps, 1));
      add(" %9.3f %8.3f\n", 1e6 * total / steps, double(p.fcl_calls) / steps);
    }
  }
  add("\nbytes per env: herd %zu (sim::Engine State + scratch, %s engine of %d envs), mujoco %zu (mjData + buffer + "
      "stack)\n",
      r.herd_bytes_per_env, r.herd_bytes_policy ? "policy-step" : "physics", r.herd_bytes_envs, r.mujoco_bytes_per_env);
  add("total %.1f s\n", r.seconds);
  return s;
}

}  // namespace tools
