// Herd's side of `herd bench` (sim::Engine) and the run that interleaves it with MuJoCo's
// (tools/support/bench.h describes the workload and what is measured).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <utility>

#include "sim/engine.h"
#include "sim/lane.h"
#include "terrain/height_scan.h"
#include "tools/support/bench.h"

namespace tools {

namespace {

// the K prototypes' q and v after the drop and settle_steps physics steps towards the default angles
struct HerdPrototypes {
  int count = 0;
  std::vector<float> q, v;  // count x nq, count x nv
};

sim::EngineConfig engine_config(const BenchWorkload& w, int threads, int decimation, bool scan,
                                bool profile = false) {
  sim::EngineConfig c;
  c.profile = profile;
  c.decimation = decimation;
  c.threads = threads;
  c.contacts = w.contacts;
  if (scan) {
    const terrain::HeightScan hs;
    for (int p = 0; p < hs.num_points(); ++p) c.scan_points.push_back({hs.point_x(p), hs.point_y(p)});
  }
  return c;
}

// N envs of one engine on the workload's field, env e starting as prototype e % K
class HerdBenchEnvs {
 public:
  HerdBenchEnvs(const sim::Model& m, const BenchWorkload& w, const HerdPrototypes& p, int envs, int threads,
                int decimation, bool scan, bool profile = false)
      : w_(w), eng_(m, engine_config(w, threads, decimation, scan, profile), envs, w.field.res()) {
    if (envs > w.max_envs)
      throw std::invalid_argument("herd bench: envs " + std::to_string(envs) + " exceed the workload's " +
                                  std::to_string(w.max_envs));
    sim::Params<float> params;  // mu 1, no added mass, kp 80, kd 2: MuJoCo's scene has the same
    params.mu = 1.0f;
    params.added_base_mass = 0.0f;
    params.kp = float(MujocoSceneOptions{}.kp);
    params.kd = float(MujocoSceneOptions{}.kd);
    for (int e = 0; e < envs; ++e) {
      const int k = e % p.count;
      eng_.set_field(e, &w.field);
      eng_.set_params(e, params);
      eng_.reset(e, p.q.data() + std::size_t(k) * m.nq, p.v.data() + std::size_t(k) * m.nv);
    }
    // zero actions: every target at the default angles
    zero_.resize(std::size_t(envs) * m.njnt);
    for (std::size_t i = 0; i < zero_.size(); ++i) zero_[i] = float(w.default_angles[i % m.njnt]);
  }

  int size() const { return eng_.num_envs(); }
  const sim::Engine& engine() const { return eng_; }
  sim::Engine& engine() { return eng_; }

  // `calls` Engine::step calls (decimation physics steps each): the physics measurement holds each
  // table target for decimation steps and counts physics steps; the policy step (zero_actions)
  // holds the default angles and counts policy steps
  BenchTiming run(int calls, bool zero_actions) {
    const int dec = eng_.config().decimation;
    BenchTiming r;
    const double w0 = wall_seconds(), c0 = cpu_seconds();
    for (int k = 0; k < calls; ++k) {
      eng_.step(zero_actions ? zero_.data() : w_.targets_float(step_ / w_.decimation));
      step_ += dec;
    }
    r.wall_s = wall_seconds() - w0;
    r.cpu_s = cpu_seconds() - c0;
    r.env_steps = (long long)size() * calls * (zero_actions ? 1 : dec);
    return r;
  }

  double contacts_per_env() const {
    long long c = 0;
    for (int e = 0; e < size(); ++e) c += eng_.contacts(e);
    return double(c) / double(size());
  }

  double base_z_mean() const {
    double z = 0.0;
    for (int e = 0; e < size(); ++e) {
      const float* q = eng_.q(e);
      z += double(q[2]) - w_.field.height(double(q[0]), double(q[1]));
    }
    return z / double(size());
  }

 private:
  const BenchWorkload& w_;
  sim::Engine eng_;
  std::vector<float> zero_;
  long long step_ = 0;  // physics steps so far
};

HerdPrototypes settle_herd_prototypes(const sim::Model& m, const BenchWorkload& w, int settle_steps) {
  const int k = int(w.spawns.size());
  sim::Engine eng(m, engine_config(w, 1, 1, false), k, w.field.res());
  std::vector<float> q(m.nq, 0.0f), v(m.nv, 0.0f);
  for (int e = 0; e < k; ++e) {
    const terrain::Spawn& s = w.spawns[e];
    q[0] = float(s.x);
    q[1] = float(s.y);
    q[2] = float(s.z + w.drop_height);
    q[3] = 1.0f;
    q[4] = q[5] = q[6] = 0.0f;
    for (int j = 0; j < m.njnt; ++j) q[7 + j] = float(w.default_angles[j]);
    eng.set_field(e, &w.field);
    eng.reset(e, q.data(), v.data());
  }
  std::vector<float> target(std::size_t(k) * m.njnt);
  for (std::size_t i = 0; i < target.size(); ++i) target[i] = float(w.default_angles[i % m.njnt]);
  for (int s = 0; s < settle_steps; ++s) eng.step(target.data());
  HerdPrototypes p;
  p.count = k;
  for (int e = 0; e < k; ++e) {
    p.q.insert(p.q.end(), eng.q(e), eng.q(e) + m.nq);
    p.v.insert(p.v.end(), eng.v(e), eng.v(e) + m.nv);
  }
  return p;
}

// physics steps per env per repetition: --steps, or about cell_seconds at the calibration's rate
int steps_per_rep(const BenchOptions& o, const BenchTiming& calibration, int envs) {
  if (o.steps > 0) return o.steps;
  if (!(calibration.wall_s > 0.0)) return o.max_steps;
  const double rate = double(calibration.env_steps) / calibration.wall_s;
  return int(std::clamp<double>(std::llround(o.cell_seconds * rate / envs), 1.0, double(o.max_steps)));
}

std::string cell_line(const BenchCell& h, const BenchCell& mj) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s envs %6d threads %d: herd %12.0f steps/s (%d steps x %zu)  mujoco %12.0f (%d x %zu)",
                bench_scene_name(h.scene), h.envs, h.threads, h.steps_per_s(), h.steps_per_env, h.reps.size(),
                mj.steps_per_s(), mj.steps_per_env, mj.reps.size());
  return buf;
}

// one scene's settled prototypes of both engines and MuJoCo's model of its field
struct SceneSetup {
  const BenchWorkload& w;
  const MujocoScene& ms;
  const mjModel* mjm;
  const std::vector<MjDataPtr>& mj_protos;
  const HerdPrototypes& herd_protos;
};

// bytes per env: of the policy-step engine at its largest N, else of the largest physics engine
struct BytesPerEnv {
  int envs = 0;
  bool policy = false;
  void take(const sim::Engine& e, bool policy_step, BenchReport& rep) {
    if ((policy_step && !policy) || (policy_step == policy && e.num_envs() >= envs)) {
      rep.herd_bytes_per_env = e.bytes_per_env();
      rep.herd_bytes_envs = envs = e.num_envs();
      rep.herd_bytes_policy = policy = policy_step;
    }
  }
};

// both engines on one cell (scene, n envs, t threads), each from its settled prototypes; the
// repetitions alternate which engine goes first, and an engine past the cell budget stops
std::pair<BenchCell, BenchCell> measure_cell(const sim::Model& m, const BenchOptions& o, const SceneSetup& sc,
                                             const MujocoPool& pool, BenchScene scene, int n, int t,
                                             BytesPerEnv& bytes, BenchReport& rep) {
  MujocoBenchEnvs mj(sc.ms, sc.mjm, sc.w, sc.mj_protos, pool, n);
  // physics steps in Engine::step calls of `decimation` steps (a target is held that long)
  HerdBenchEnvs herd(m, sc.w, sc.herd_protos, n, t, o.decimation, false);
  bytes.take(herd.engine(), false, rep);
  // calibration (and warm-up: Herd's reset cleared its warm start)
  BenchCell hc, mc;
  hc.engine = "herd";
  mc.engine = "mujoco";
  hc.scene = mc.scene = scene;
  hc.envs = mc.envs = n;
  hc.threads = mc.threads = t;
  const int hcalls = (steps_per_rep(o, herd.run(1, false), n) + o.decimation - 1) / o.decimation;
  hc.steps_per_env = hcalls * o.decimation;
  mc.steps_per_env = steps_per_rep(o, mj.run(1, t), n);
  double hcon = 0.0, mcon = 0.0;
  double hsum = 0.0, msum = 0.0;
  for (int r = 0; r < o.repeats; ++r) {
    for (int side = 0; side < 2; ++side) {
      if ((side == 0) == (r % 2 == 0)) {
        if (r > 0 && hsum > o.cell_budget) continue;
        hc.reps.push_back(herd.run(hcalls, false));
        hsum += hc.reps.back().wall_s;
        hcon += herd.contacts_per_env();
      } else {
        if (r > 0 && msum > o.cell_budget) continue;
        mc.reps.push_back(mj.run(mc.steps_per_env, t));
        msum += mc.reps.back().wall_s;
        mcon += mj.contacts_per_env();
      }
    }
  }
  hc.contacts_per_env = hcon / double(hc.reps.size());
  mc.contacts_per_env = mcon / double(mc.reps.size());
  hc.base_z_mean = herd.base_z_mean();
  mc.base_z_mean = mj.base_z_mean();
  mc.warnings = mj.warnings();
  return {hc, mc};
}

// one profiled repetition of Herd's physics at n envs, one thread
BenchProfileCell profile_scene(const sim::Model& m, const BenchOptions& o, const SceneSetup& sc, BenchScene scene, int n) {
  HerdBenchEnvs herd(m, sc.w, sc.herd_protos, n, 1, o.decimation, false, true);
  const int calls = (steps_per_rep(o, herd.run(1, false), n) + o.decimation - 1) / o.decimation;
  herd.engine().clear_profile();
  const BenchTiming t = herd.run(calls, false);
  const sim::EngineProfile p = herd.engine().profile();
  BenchProfileCell pc;
  pc.scene = scene;
  pc.envs = n;
  pc.env_steps = t.env_steps;
  pc.stages = {{"actuation", p.actuation}, {"kinematics", p.kinematics}, {"contacts", p.contacts},
               {"mass", p.mass},           {"bias", p.bias},             {"solve", p.solve},
               {"integrate", p.integrate}, {"outputs", p.outputs}};
  pc.fcl_calls = p.fcl_calls;
  return pc;
}

// Herd's policy step (decimation, height scan, zero actions) at n envs and t threads
BenchPolicyCell measure_policy(const sim::Model& m, const BenchOptions& o, const SceneSetup& sc, BenchScene scene, int n,
                               int t, BytesPerEnv& bytes, BenchReport& rep) {
  HerdBenchEnvs herd(m, sc.w, sc.herd_protos, n, t, o.decimation, true);
  bytes.take(herd.engine(), true, rep);
  BenchPolicyCell pc;
  pc.scene = scene;
  pc.envs = n;
  pc.threads = t;
  // calibration and warm-up; --steps counts physics steps, a policy step is `decimation` of them
  const BenchTiming cal = herd.run(1, true);
  pc.steps_per_env = o.steps > 0 ? std::max(1, o.steps / o.decimation) : steps_per_rep(o, cal, n);
  double sum = 0.0;
  for (int r = 0; r < o.repeats && (r == 0 || sum <= o.cell_budget); ++r) {
    pc.reps.push_back(herd.run(pc.steps_per_env, true));
    sum += pc.reps.back().wall_s;
  }
  return pc;
}

}  // namespace

BenchReport run_bench(const sim::Model& m, const BenchOptions& o, bool quick,
                      const std::function<void(const std::string&)>& progress) {
  check_bench_options(o);
  const double t0 = wall_seconds();
  BenchReport rep;
  rep.options = o;
  rep.quick = quick;
  rep.lanes = sim::kLaneWidth;
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  const int max_physics_envs = *std::max_element(o.envs.begin(), o.envs.end());
  int max_envs = max_physics_envs;
  for (int n : o.policy_envs) max_envs = std::max(max_envs, n);
  std::unique_ptr<MujocoPool> pool;  // MuJoCo's mjData, allocated once for every scene
  BytesPerEnv bytes;

  for (BenchScene scene : o.scenes) {
    const BenchWorkload w = make_bench_workload(m, scene, o, max_envs);
    const MujocoScene ms = make_bench_mujoco_scene(m, w);
    const MjModelPtr mjm = make_bench_mj_model(ms);
    const std::vector<MjDataPtr> mj_protos = settle_mujoco_prototypes(ms, mjm.get(), w, o.settle_steps);
    const HerdPrototypes herd_protos = settle_herd_prototypes(m, w, o.settle_steps);
    if (!pool) {
      pool = std::make_unique<MujocoPool>(mjm.get(), max_physics_envs);
      rep.mujoco_bytes_per_env = mujoco_bytes_per_env(pool->data(0));
    }
    const SceneSetup sc{w, ms, mjm.get(), mj_protos, herd_protos};
    for (int n : o.envs)
      for (int t : o.threads) {
        const auto [hc, mc] = measure_cell(m, o, sc, *pool, scene, n, t, bytes, rep);
        say(cell_line(hc, mc));
        rep.cells.push_back(hc);
        rep.cells.push_back(mc);
      }
    if (o.profile) {
      rep.profile.push_back(profile_scene(m, o, sc, scene, max_physics_envs));
      say(std::string(bench_scene_name(scene)) + ": profiled " + std::to_string(rep.profile.back().env_steps) + " env steps");
    }
    // the policy step on the scenes with contacts
    if (!w.contacts) continue;
    for (int n : o.policy_envs)
      for (int t : o.threads) {
        rep.policy.push_back(measure_policy(m, o, sc, scene, n, t, bytes, rep));
        char buf[160];
        std::snprintf(buf, sizeof buf, "%-12s envs %6d threads %d: herd policy step %12.0f env steps/s",
                      bench_scene_name(scene), n, t, rep.policy.back().env_steps_per_s());
        say(buf);
      }
  }
  rep.ratios = bench_ratios(rep.cells);
  rep.seconds = wall_seconds() - t0;
  return rep;
}

}  // namespace tools
