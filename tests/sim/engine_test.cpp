#include "sim/engine.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <random>

#include "base/thread_pool.h"
#include "robot/anymal_d.h"
#include "sim/collision.h"
#include "sim/lane.h"
#include "sim/step.h"
#include "terrain/generators.h"
#include "tests/support/sections_edit.h"

// heap allocations counted while `counting` is set (the engine's step must not allocate)
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (counting) ++allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

constexpr int W = sim::kLaneWidth;

const sim::Model& anymal() {
  static const sim::Model m = robot::load_anymal_d();
  return m;
}

// small fields (8 m x 8 m at 0.1 m): flat, two rough level 3, stairs up level 2 (a 1 m platform)
struct Fields {
  Fields() {
    terrain::GeneratorParams g;
    g.half_size = 4.0;
    g.stairs_platform = 1.0;
    std::mt19937_64 rng(7);
    flat = terrain::generate(g, terrain::TerrainType::Flat, 0, rng);
    rough = terrain::generate(g, terrain::TerrainType::Rough, 3, rng);
    stairs = terrain::generate(g, terrain::TerrainType::StairsUp, 2, rng);
    rough2 = terrain::generate(g, terrain::TerrainType::Rough, 3, rng);
  }
  sim::Heightfield flat, rough, stairs, rough2;
  const sim::Heightfield* pick(int e) const {
    const sim::Heightfield* f[4] = {&rough, &stairs, &rough2, &flat};
    return f[e % 4];
  }
};

const Fields& fields() {
  static const Fields f;
  return f;
}

// env e: spawn pose near the stairs' edges and on the rough patch, per-env params, random-ish joint
// targets per policy step (a fixed sequence per env)
struct Scenario {
  explicit Scenario(int n, std::uint64_t seed = 1) : n(n) {
    const sim::Model& m = anymal();
    qdef = robot::anymal_d_default_joint_angles(m);
    std::mt19937 rng{static_cast<unsigned>(seed)};
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int e = 0; e < n; ++e) {
      const sim::Heightfield& hf = *fields().pick(e);
      std::vector<float> q(m.nq, 0.0f), v(m.nv, 0.0f);
      const double x = 0.6 + 1.0 * u(rng), y = 0.8 * u(rng), yaw = 3.0 * u(rng);
      q[0] = float(x), q[1] = float(y), q[2] = float(hf.height(x, y) + 0.62 + 0.05 * u(rng));
      q[3] = float(std::cos(0.5 * yaw)), q[4] = float(0.03 * u(rng)), q[5] = float(0.03 * u(rng));
      q[6] = float(std::sin(0.5 * yaw));
      for (int j = 0; j < m.njnt; ++j) q[7 + j] = float(qdef[j] + 0.1 * u(rng));
      for (int i = 0; i < m.nv; ++i) v[i] = float(0.2 * u(rng));
      q0.push_back(q), v0.push_back(v);
      sim::Params<float> p;
      p.mu = float(0.8 + 0.3 * u(rng));
      p.added_base_mass = float(4.0 * u(rng));
      p.kp = float(80.0 + 20.0 * u(rng));
      p.kd = float(2.0 + 0.5 * u(rng));
      params.push_back(p);
      amp.push_back(0.2 + 0.4 * (e % 3));  // some envs kick hard enough to fall on their bodies
      phase.push_back(u(rng));
    }
  }
  // joint targets of policy step t (n x njnt)
  void targets(int t, std::vector<float>& out) const {
    const sim::Model& m = anymal();
    out.resize(std::size_t(n) * m.njnt);
    for (int e = 0; e < n; ++e)
      for (int j = 0; j < m.njnt; ++j)
        out[std::size_t(e) * m.njnt + j] =
            float(qdef[j] + amp[e] * std::sin(0.37 * t + 1.3 * j + 6.0 * phase[e]) * std::cos(0.11 * t * (1 + j % 3)));
  }
  void setup(sim::Engine& eng) const {
    for (int e = 0; e < n; ++e) {
      eng.set_field(e, fields().pick(e));
      eng.set_params(e, params[e]);
      eng.reset(e, q0[e].data(), v0[e].data());
    }
  }
  int n;
  std::vector<double> qdef, amp, phase;
  std::vector<std::vector<float>> q0, v0;
  std::vector<sim::Params<float>> params;
};

bool same_bits(const float* a, const float* b, int n) { return std::memcmp(a, b, sizeof(float) * n) == 0; }

float norm(const sim::Vec3<float>& f) { return std::sqrt(f.x * f.x + f.y * f.y + f.z * f.z); }
// the force of foot f: the sum over its sphere slots (sim::Engine's rule)
sim::Vec3<float> foot_force(const sim::ContactLayout& lay, const sim::StepWorkspace<float>& ws, int f) {
  sim::Vec3<float> sum = ws.slot_force[lay.sphere_slot(f)];
  for (int j = 1; j < lay.sphere_contacts; ++j) sum = sum + ws.slot_force[lay.sphere_slot(f, j)];
  return sum;
}

sim::EngineConfig config(int threads = 1) {
  sim::EngineConfig c;
  c.threads = threads;
  c.scan_points = {{0.0, 0.0}, {0.5, -0.3}, {-0.8, 0.4}};
  return c;
}

}  // namespace

// lane i of a block equals sim::step<float> on env i bit for bit: 1000 physics steps (250 policy
// steps) on two rough level 3 fields, stairs level 2 and flat ground (a field per lane), with per-env
// params and targets, some kicking hard enough to fall onto their bodies (the shared body slots then
// hold different bodies in different lanes, counted below); the outputs
// (torques, foot forces, contact, air time, body force maxima, contact count, scan) follow the
// scalar state the same way
TEST(Engine, LanesEqualScalarFloatBitForBit) {
  const sim::Model& m = anymal();
  const int n = W;  // one block (padding: ThreadsAndEnvCountDoNotChangeResults)
  const Scenario sc(n);
  const sim::EngineConfig cfg = config();
  sim::Engine eng(m, cfg, n, 0.1);
  sc.setup(eng);
  // the scalar reference
  const sim::ContactLayout lay(m, cfg.sim.contact);
  const int ns = int(lay.sphere_geoms.size());  // feet
  const int nss = lay.sphere_slots;              // their slots (sphere_contacts per foot)
  sim::StepWorkspace<float> ws(m, lay);
  sim::CollisionWorkspace cws(m, lay, cfg.sim.contact, 0.1);
  std::vector<sim::State<float>> s(n, sim::State<float>(m, lay));
  std::vector<std::vector<float>> air(n, std::vector<float>(ns, 0.0f));
  std::vector<std::vector<char>> was(n, std::vector<char>(ns, 0));
  for (int e = 0; e < n; ++e) s[e].q = sc.q0[e], s[e].v = sc.v0[e];
  std::vector<float> tg;
  long body_slot_contacts = 0, mixed = 0, second_slot_contacts = 0;
  const float dt = float(cfg.sim.dt);
  for (int t = 0; t < 250; ++t) {
    sc.targets(t, tg);
    // the scalar reference first (so that a failure in detection names the scalar path too)
    std::vector<std::vector<float>> fmax(n, std::vector<float>(m.nbody, 0.0f)), tda(n, std::vector<float>(ns, 0.0f));
    std::vector<std::vector<float>> tau(n), ff(n);
    std::vector<std::vector<int>> td(n, std::vector<int>(ns, 0));
    std::vector<int> active(n, 0);
    // which bodies the envs of block 0 hold in the shared slots at the last physics step
    std::vector<std::vector<int>> bodies(W, std::vector<int>(lay.nslot, -1));
    for (int e = 0; e < n; ++e) {
      for (int k = 0; k < cfg.decimation; ++k) {
        sim::step(m, cfg.sim, lay, *fields().pick(e), sc.params[e], s[e], ws, cws, sim::Drive::JointTarget,
                  tg.data() + std::size_t(e) * m.njnt);
        for (int f = 0; f < ns; ++f)
          for (int j = 1; j < lay.sphere_contacts; ++j) second_slot_contacts += ws.contacts[lay.sphere_slot(f, j)].active;
        for (int c = nss; c < lay.nslot; ++c)
          if (ws.contacts[c].body >= 0) {
            body_slot_contacts += ws.contacts[c].active;
            fmax[e][ws.contacts[c].body] = std::fmax(fmax[e][ws.contacts[c].body], norm(ws.slot_force[c]));
          }
        for (int f = 0; f < ns; ++f) {
          const bool on = norm(foot_force(lay, ws, f)) > float(cfg.foot_contact_threshold);
          if (on && !was[e][f]) ++td[e][f], tda[e][f] += air[e][f] + dt;
          air[e][f] = on ? 0.0f : air[e][f] + dt;
          was[e][f] = on;
        }
      }
      for (int j = 0; j < m.njnt; ++j) tau[e].push_back(ws.tau[6 + j]);
      for (int f = 0; f < ns; ++f) ff[e].push_back(norm(foot_force(lay, ws, f)));
      for (int c = 0; c < lay.nslot; ++c) active[e] += ws.contacts[c].active;
      if (e < W)
        for (int c = 0; c < lay.nslot; ++c) bodies[e][c] = ws.contacts[c].body;
      for (float x : s[e].q) ASSERT_TRUE(std::isfinite(x)) << "policy step " << t << ", env " << e;
    }
    eng.step(tg.data());
    for (int e = 0; e < n; ++e) {
      SCOPED_TRACE("policy step " + std::to_string(t) + ", env " + std::to_string(e));
      ASSERT_TRUE(same_bits(eng.q(e), s[e].q.data(), m.nq));
      ASSERT_TRUE(same_bits(eng.v(e), s[e].v.data(), m.nv));
      ASSERT_TRUE(same_bits(eng.joint_torque(e), tau[e].data(), m.njnt));
      ASSERT_TRUE(same_bits(eng.body_force_max(e), fmax[e].data(), m.nbody));
      ASSERT_EQ(eng.contacts(e), active[e]);
      for (int f = 0; f < ns; ++f) {
        ASSERT_EQ(eng.foot_force(e)[f], ff[e][f]);
        ASSERT_EQ(eng.foot_contact(e)[f], was[e][f]);
        ASSERT_EQ(eng.foot_air_time(e)[f], air[e][f]);
        ASSERT_EQ(eng.foot_touchdowns(e)[f], td[e][f]);
        ASSERT_EQ(eng.foot_touchdown_air(e)[f], tda[e][f]);
      }
    }
    // lanes of block 0 holding different bodies in one shared slot (the per-lane body ids)
    for (int c = nss; c < lay.nslot; ++c)
      for (int e = 1; e < W; ++e)
        if (bodies[e][c] != bodies[0][c] && bodies[e][c] >= 0) {
          ++mixed;
          break;
        }
  }
  // the run exercised the shared body slots, not only the feet
  EXPECT_GT(body_slot_contacts, 100);
  EXPECT_GT(mixed, 20);
  // and the feet's second (concave-corner) slots
  EXPECT_GT(second_slot_contacts, 0);
  // scan heights at the final pose: the field under each rotated pattern point
  for (int e = 0; e < n; ++e) {
    const float* q = eng.q(e);
    const double yaw = std::atan2(2.0 * (double(q[3]) * q[6] + double(q[4]) * q[5]),
                                  1.0 - 2.0 * (double(q[5]) * q[5] + double(q[6]) * q[6]));
    for (std::size_t p = 0; p < cfg.scan_points.size(); ++p) {
      const double px = cfg.scan_points[p][0], py = cfg.scan_points[p][1];
      const double x = q[0] + std::cos(yaw) * px - std::sin(yaw) * py, y = q[1] + std::sin(yaw) * px + std::cos(yaw) * py;
      EXPECT_EQ(eng.scan_heights(e)[p], float(fields().pick(e)->height(x, y)));
    }
  }
}

namespace {

// n envs of the scenario for `policy_steps` steps (on a given pool, or on the engine's own of
// `threads` threads); returns the saved state
std::string run(int n, int threads, int policy_steps, bool contacts = true, base::ThreadPool* pool = nullptr) {
  sim::EngineConfig cfg = config(threads);
  cfg.contacts = contacts;
  std::unique_ptr<sim::Engine> made = pool ? std::make_unique<sim::Engine>(anymal(), cfg, n, 0.1, *pool)
                                           : std::make_unique<sim::Engine>(anymal(), cfg, n, 0.1);
  sim::Engine& eng = *made;
  const Scenario sc(n);
  sc.setup(eng);
  std::vector<float> tg;
  for (int t = 0; t < policy_steps; ++t) {
    sc.targets(t, tg);
    eng.step(tg.data());
  }
  return eng.save_state();
}

// the records of envs 0 .. first - 1 of a saved state (sections "env <e>")
std::string env_records(const std::string& blob, int first) {
  std::string out;
  for (int e = 0; e < first; ++e) out += test_support::section_payload(blob, "env " + std::to_string(e));
  return out;
}

}  // namespace

// env i does not depend on the thread count or on its neighbours: 1 vs 2 threads and N = 1000 vs
// N = 1024 give bitwise-identical states (q, v, warm start, params, air time) for envs 0..999
TEST(Engine, ThreadsAndEnvCountDoNotChangeResults) {
  const std::string one = run(1000, 1, 4);
  const std::string two = run(1000, 2, 4);
  EXPECT_TRUE(one == two) << "1 vs 2 threads";
  const std::string big = run(1024, 2, 4);
  EXPECT_TRUE(env_records(one, 1000) == env_records(big, 1000)) << "N = 1000 vs 1024";
  // a pool handed in (the run's one pool) gives the same bits as the engine's own
  base::ThreadPool shared(3);
  EXPECT_TRUE(run(1000, 1, 4, true, &shared) == one) << "a given pool of 3 threads";
}

// the float lanes stay near the double reference: 1 s (50 policy steps, 200 physics steps) of the
// same targets on flat and rough ground, base position within 1 cm and joint angles within 0.02 rad.
// Why: float rounds at 6e-8 relative, but the contact solve amplifies differences: 30 PGS sweeps
// stop far from convergence (the iterate differs from the exact impulse by far more than rounding,
// and the difference depends on rounding), and stick/slip and contact on/off switch on thresholds,
// so a rounding-level difference becomes a different friction state for a step. Measured on this
// scenario (kicking in place, 8 envs): 1.8 mm base position, 4.7 mrad joints (printed below). The
// bound is ~5x that and is small against what a policy observes (the base height noise of the
// task's observation is 0.1 m scale; joint noise 0.01 rad)
TEST(Engine, FloatLanesStayNearDoubleReference) {
  const sim::Model& m = anymal();
  const int n = 8;
  sim::EngineConfig cfg = config();
  sim::Engine eng(m, cfg, n, 0.1);
  Scenario sc(n);
  for (int e = 0; e < n; ++e) sc.amp[e] = 0.15;  // standing and kicking, not falling (chaotic)
  const sim::ContactLayout lay(m, cfg.sim.contact);
  sim::StepWorkspace<double> ws(m, lay);
  sim::CollisionWorkspace cws(m, lay, cfg.sim.contact, 0.1);
  std::vector<sim::State<double>> s(n, sim::State<double>(m, lay));
  std::vector<sim::Params<double>> p(n);
  const sim::Heightfield* f[2] = {&fields().flat, &fields().rough};
  for (int e = 0; e < n; ++e) {
    eng.set_field(e, f[e % 2]);
    eng.set_params(e, sc.params[e]);
    eng.reset(e, sc.q0[e].data(), sc.v0[e].data());
    for (int i = 0; i < m.nq; ++i) s[e].q[i] = sc.q0[e][i];
    for (int i = 0; i < m.nv; ++i) s[e].v[i] = sc.v0[e][i];
    p[e] = {sc.params[e].mu, sc.params[e].added_base_mass, sc.params[e].kp, sc.params[e].kd};
  }
  std::vector<float> tg;
  std::vector<double> td(m.njnt);
  for (int t = 0; t < 50; ++t) {
    sc.targets(t, tg);
    eng.step(tg.data());
    for (int e = 0; e < n; ++e) {
      for (int j = 0; j < m.njnt; ++j) td[j] = tg[std::size_t(e) * m.njnt + j];
      for (int k = 0; k < cfg.decimation; ++k)
        sim::step(m, cfg.sim, lay, *f[e % 2], p[e], s[e], ws, cws, sim::Drive::JointTarget, td.data());
    }
  }
  double pos_err = 0.0, jnt_err = 0.0;
  for (int e = 0; e < n; ++e) {
    for (int i = 0; i < 3; ++i) pos_err = std::fmax(pos_err, std::fabs(eng.q(e)[i] - s[e].q[i]));
    for (int j = 0; j < m.njnt; ++j) jnt_err = std::fmax(jnt_err, std::fabs(eng.q(e)[7 + j] - s[e].q[7 + j]));
  }
  std::printf("float vs double after 1 s: base position %.3g m, joints %.3g rad\n", pos_err, jnt_err);
  EXPECT_LT(pos_err, 1e-2);
  EXPECT_LT(jnt_err, 2e-2);
}

// no heap allocation in step() after the first call, for everything Herd's code does: detection's
// sphere fast path and height cull, the solve and the outputs (envs dropped from 1.5 m over flat
// and rough ground: the feet's slots are computed every step and the body geoms are culled), and
// with contacts off. FCL allocates inside its narrow phase (sim/collision.h) when a body geom
// passes the cull (e.g. a shank within the margin of the ground), so standing envs are not used here.
TEST(Engine, StepDoesNotAllocate) {
  const sim::Model& m = anymal();
  for (bool contacts : {true, false}) {
    sim::EngineConfig cfg = config(2);
    cfg.contacts = contacts;
    const int n = 2 * W + 3;
    sim::Engine eng(m, cfg, n, 0.1);
    Scenario sc(n);
    for (int e = 0; e < n; ++e) sc.amp[e] = 0.05;
    const sim::Heightfield* f[2] = {&fields().flat, &fields().rough};
    for (int e = 0; e < n; ++e) {
      eng.set_field(e, f[e % 2]);
      sc.q0[e][2] = 1.5f;
      eng.reset(e, sc.q0[e].data(), sc.v0[e].data());
    }
    std::vector<float> tg;
    sc.targets(0, tg);
    eng.step(tg.data());
    allocations = 0;
    counting = true;
    for (int t = 1; t < 12; ++t) eng.step(tg.data());  // 0.24 s of free fall: still airborne
    counting = false;
    EXPECT_EQ(allocations.load(), 0) << "contacts " << contacts;
    for (int e = 0; e < n; ++e) EXPECT_GT(eng.q(e)[2], 0.7f);
  }
}

// save then load into a fresh engine: the next steps are bitwise identical
TEST(Engine, SaveLoadResumesBitForBit) {
  const sim::Model& m = anymal();
  const int n = W + 2;
  const Scenario sc(n);
  sim::Engine a(m, config(), n, 0.1);
  sc.setup(a);
  std::vector<float> tg;
  for (int t = 0; t < 20; ++t) sc.targets(t, tg), a.step(tg.data());
  const std::string blob = a.save_state();
  sim::Engine b(m, config(), n, 0.1);
  for (int e = 0; e < n; ++e) b.set_field(e, fields().pick(e));
  b.load_state(blob);
  EXPECT_EQ(b.save_state(), blob);
  for (int e = 0; e < n; ++e) EXPECT_EQ(b.params(e).kp, sc.params[e].kp);
  for (int t = 20; t < 30; ++t) sc.targets(t, tg), a.step(tg.data()), b.step(tg.data());
  for (int e = 0; e < n; ++e) {
    EXPECT_TRUE(same_bits(a.q(e), b.q(e), m.nq)) << e;
    EXPECT_TRUE(same_bits(a.v(e), b.v(e), m.nv)) << e;
    EXPECT_TRUE(same_bits(a.foot_air_time(e), b.foot_air_time(e), a.num_feet())) << e;
  }
}

namespace {

template <class E, class F>
void expect_error(F&& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    for (const std::string& w : words) EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
  }
}

}  // namespace

// bad input gives a clear error naming the env and the field
TEST(Engine, BadInputIsAClearError) {
  const sim::Model& m = anymal();
  sim::Engine eng(m, config(), 3, 0.1);
  terrain::GeneratorParams g;
  g.half_size = 2.0;
  g.resolution = 0.05;
  const sim::Heightfield fine = terrain::flat_field(g);
  expect_error<std::invalid_argument>([&] { eng.set_field(1, &fine); }, {"env 1", "resolution", "0.05"});
  expect_error<std::out_of_range>([&] { eng.set_field(3, &fields().flat); }, {"env 3"});
  for (int e = 0; e < 3; ++e) eng.set_field(e, &fields().flat);
  std::vector<float> q(m.nq, 0.0f), v(m.nv, 0.0f);
  q[2] = 0.6f, q[3] = 1.0f;
  q[9] = std::nanf("");
  expect_error<std::invalid_argument>([&] { eng.reset(2, q.data(), v.data()); }, {"env 2", "q[9]"});
  q[9] = 0.0f;
  v[4] = INFINITY;
  expect_error<std::invalid_argument>([&] { eng.reset(0, q.data(), v.data()); }, {"env 0", "v[4]"});
  v[4] = 0.0f;
  for (int e = 0; e < 3; ++e) eng.reset(e, q.data(), v.data());
  sim::Params<float> p;
  p.mu = -1.0f;
  expect_error<std::invalid_argument>([&] { eng.set_params(1, p); }, {"env 1", "mu"});
  // a truncated blob, a NaN inside a blob, a foreign blob, the old layout: the engine stays unchanged
  const std::string blob = eng.save_state();
  expect_error<std::runtime_error>([&] { eng.load_state(blob.substr(0, blob.size() - 3)); }, {"truncated", "env 2"});
  const std::string bad = test_support::poke(blob, "env 1", 5 * sizeof(float), std::nanf(""));  // q[5]
  expect_error<std::runtime_error>([&] { eng.load_state(bad); }, {"engine state: section 'env 1'", "q[5]"});
  expect_error<std::runtime_error>([&] { eng.load_state("not a blob at all, no"); }, {"not an engine blob"});
  expect_error<std::runtime_error>([&] { eng.load_state(std::string("herd.engine.v1") + '\0' + "old bytes"); },
                                   {"version 1 is not supported", "herd.engine.v1 layout"});
  EXPECT_EQ(eng.save_state(), blob);
  sim::Engine other(m, config(), 4, 0.1);
  expect_error<std::runtime_error>([&] { other.load_state(blob); }, {"3 envs", "this engine 4"});
  // config and construction
  sim::EngineConfig c = config();
  c.decimation = 0;
  expect_error<std::invalid_argument>([&] { sim::check_engine_config(c); }, {"decimation"});
  c = config();
  c.scan_points[1][0] = NAN;
  expect_error<std::invalid_argument>([&] { sim::Engine x(m, c, 2, 0.1); }, {"scan_points[1][0]"});
  expect_error<std::invalid_argument>([&] { sim::Engine x(m, config(), 0, 0.1); }, {"num_envs"});
  // a step before every env has a field
  sim::Engine fresh(m, config(), 2, 0.1);
  std::vector<float> tg(2 * m.njnt, 0.0f);
  expect_error<std::invalid_argument>([&] { fresh.step(tg.data()); }, {"env 0", "field"});
}
