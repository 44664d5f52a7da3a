// The lane rule: W envs with different states in one Lane block give, in every lane, the scalar float
// path's results bit for bit (FK, RNEA, CRBA, LTDL, ABA, energy, 1000 semi-implicit Euler steps).
#include "sim/lane.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "robot/anymal_d.h"
#include "robot/urdf.h"
#include "sim/aosoa.h"
#include "sim/dynamics.h"
#include "sim/integrate.h"
#include "sim/kinematics.h"
#include "sim/step.h"
#include "tests/sim/test_models.h"

namespace {

using sim::Lane;
using sim::Model;
constexpr int W = sim::kLaneWidth;

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// W scalar float vectors -> one vector of Lane (lane i = env i)
std::vector<Lane> pack(const std::vector<std::vector<float>>& envs) {
  std::vector<Lane> r(envs[0].size());
  for (size_t k = 0; k < r.size(); ++k)
    for (int i = 0; i < W; ++i) r[k].set(i, envs[i][k]);
  return r;
}

std::vector<float> to_float(const std::vector<double>& x) { return std::vector<float>(x.begin(), x.end()); }

// counts the entries of lane i of `lanes` that differ in bits from env i's scalar `ref`
void expect_lanes_equal(const std::vector<Lane>& lanes, const std::vector<std::vector<float>>& ref,
                        const std::string& what) {
  int bad = 0;
  for (int i = 0; i < W; ++i)
    for (size_t k = 0; k < lanes.size(); ++k)
      if (!same_bits(lanes[k][i], ref[i][k]) && bad++ < 5)
        ADD_FAILURE() << what << "[" << k << "] lane " << i << ": " << lanes[k][i] << " vs " << ref[i][k];
  EXPECT_EQ(bad, 0) << what;
}

// the models: ANYmal D (when the robot description is present) and a random tree with prismatic joints
std::vector<Model> models() {
  std::vector<Model> ms;
  ms.push_back(sim::test::random_tree(7, 9, 0.4));
  ms.push_back(sim::test::anymal_shaped(3));
  ms.push_back(robot::load_urdf(robot::anymal_d_urdf_path()));
  return ms;
}

struct Envs {
  std::vector<std::vector<float>> q, v, x;  // x: tau or qacc
};
Envs random_envs(const Model& m, unsigned seed, double vscale, double tscale) {
  Envs e;
  for (int i = 0; i < W; ++i) {
    auto s = sim::test::random_state(m, seed + 101 * i, vscale, tscale);
    e.q.push_back(to_float(s.q));
    e.v.push_back(to_float(s.v));
    e.x.push_back(to_float(s.tau));
  }
  return e;
}

}  // namespace

// min/max follow std::fmin/std::fmax on NaN and signed zeros; sqrt, sin, cos match the scalar calls
TEST(Lane, HelpersMatchScalarFloat) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> vals{0.0f, -0.0f, 1.0f, -1.5f, nan, -nan, inf, -inf, 1e-38f, 3.3e7f, 0.7853982f,
                                -2.5e3f, 1e-45f, 123.456f, -7.25f, 6.2831855f};
  for (size_t ia = 0; ia < vals.size(); ++ia) {
    Lane a, b;
    for (int i = 0; i < W; ++i) {
      a.set(i, vals[(ia + i) % vals.size()]);
      b.set(i, vals[(ia * 7 + 3 * i + 1) % vals.size()]);
    }
    Lane mn = sim::min(a, b), mx = sim::max(a, b), sq = sim::sqrt(a), ab = sim::abs(a), fl = sim::floor(a);
    Lane sn = sim::sin(a), cs = sim::cos(a), s2, c2;
    sim::sin_cos(a, s2, c2);
    Lane sel = sim::select(a < b, a, b), dv = a / b;
    for (int i = 0; i < W; ++i) {
      float x = a[i], y = b[i];
      float s, c;
      sim::sin_cos(x, s, c);
      EXPECT_TRUE(same_bits(mn[i], sim::min(x, y))) << x << " " << y;
      EXPECT_TRUE(same_bits(mx[i], sim::max(x, y))) << x << " " << y;
      EXPECT_TRUE(same_bits(sq[i], sim::sqrt(x))) << x;
      EXPECT_TRUE(same_bits(ab[i], sim::abs(x))) << x;
      EXPECT_TRUE(same_bits(fl[i], std::floor(x))) << x;
      EXPECT_TRUE(same_bits(sn[i], sim::sin(x))) << x;
      EXPECT_TRUE(same_bits(cs[i], sim::cos(x))) << x;
      EXPECT_TRUE(same_bits(s2[i], s)) << x;
      EXPECT_TRUE(same_bits(c2[i], c)) << x;
      EXPECT_TRUE(same_bits(sel[i], sim::select(x < y, x, y))) << x << " " << y;
      EXPECT_TRUE(same_bits(dv[i], x / y)) << x << " " << y;
    }
  }
  // broadcasts convert as float(d)
  EXPECT_TRUE(same_bits(Lane(0.1)[W - 1], static_cast<float>(0.1)));
  EXPECT_TRUE(same_bits(sim::tiny<Lane>()[0], sim::tiny<float>()));
}

TEST(Lane, MaskAndIntegerLanes) {
  Lane a, b;
  for (int i = 0; i < W; ++i) a.set(i, float(i)), b.set(i, float(W - 1 - i));
  sim::LaneMask m = a < b;
  for (int i = 0; i < W; ++i) EXPECT_EQ(m[i], i < W - 1 - i);
  EXPECT_EQ(sim::any_of(a > b), W > 1);
  EXPECT_TRUE(sim::all_of(a == a));
  EXPECT_TRUE(sim::none_of(a != a));
  // gather of per-lane indices and truncation as static_cast<int>
  std::vector<float> table(3 * W);
  for (int k = 0; k < 3 * W; ++k) table[k] = 0.5f * k;
  Lane x;
  for (int i = 0; i < W; ++i) x.set(i, 2.9f * i - 0.5f);
  sim::LaneInt idx = sim::to_int(x);
  for (int i = 0; i < W; ++i) EXPECT_EQ(idx[i], static_cast<int>(2.9f * i - 0.5f));
  sim::LaneInt pos;
  for (int i = 0; i < W; ++i) pos.set(i, (5 * i + 2) % (3 * W));
  Lane g = sim::gather(table.data(), pos);
  for (int i = 0; i < W; ++i) EXPECT_EQ(g[i], table[(5 * i + 2) % (3 * W)]);
  Lane g2 = sim::gather(table.data(), sim::LaneInt(1), 3, 2);
  EXPECT_EQ(g2[0], table[5]);
  sim::LaneInt s = sim::select(m, pos, sim::LaneInt(-1));
  for (int i = 0; i < W; ++i) EXPECT_EQ(s[i], m[i] ? pos[i] : -1);
}

TEST(Lane, DynamicsMatchScalarFloatBitForBit) {
  for (const Model& m : models()) {
    SCOPED_TRACE(m.name + " nbody " + std::to_string(m.nbody));
    Envs e = random_envs(m, 11, 1.0, 3.0);
    std::vector<Lane> q = pack(e.q), v = pack(e.v), x = pack(e.x);
    sim::Workspace<Lane> wl(m);
    sim::Workspace<float> wf(m);
    const int nv = m.nv;

    // forward kinematics: body poses and velocities
    sim::forward_kinematics(m, wl.kin, q.data(), v.data());
    std::vector<Lane> kl;
    std::vector<std::vector<float>> kf(W);
    for (int b = 0; b < m.nbody; ++b) {
      for (int r = 0; r < 9; ++r) kl.push_back(wl.kin.X_world[b].R.m[r]);
      for (const auto* c : {&wl.kin.X_world[b].p, &wl.kin.v[b].ang, &wl.kin.v[b].lin})
        kl.insert(kl.end(), {c->x, c->y, c->z});
    }
    for (int i = 0; i < W; ++i) {
      sim::forward_kinematics(m, wf.kin, e.q[i].data(), e.v[i].data());
      for (int b = 0; b < m.nbody; ++b) {
        for (int r = 0; r < 9; ++r) kf[i].push_back(wf.kin.X_world[b].R.m[r]);
        for (const auto* c : {&wf.kin.X_world[b].p, &wf.kin.v[b].ang, &wf.kin.v[b].lin})
          kf[i].insert(kf[i].end(), {c->x, c->y, c->z});
      }
    }
    expect_lanes_equal(kl, kf, "fk");

    // RNEA with x as qacc
    std::vector<Lane> tl(nv);
    std::vector<std::vector<float>> tf(W, std::vector<float>(nv));
    sim::rnea(m, wl, q.data(), v.data(), x.data(), tl.data());
    for (int i = 0; i < W; ++i) sim::rnea(m, wf, e.q[i].data(), e.v[i].data(), e.x[i].data(), tf[i].data());
    expect_lanes_equal(tl, tf, "rnea");

    // CRBA, then its LTDL factor, then a solve
    std::vector<Lane> Ml(nv * nv);
    std::vector<std::vector<float>> Mf(W, std::vector<float>(nv * nv));
    sim::crba(m, wl, q.data(), Ml.data());
    for (int i = 0; i < W; ++i) sim::crba(m, wf, e.q[i].data(), Mf[i].data());
    expect_lanes_equal(Ml, Mf, "crba");
    sim::ltdl_factor(m, wl, Ml.data());
    for (int i = 0; i < W; ++i) sim::ltdl_factor(m, wf, Mf[i].data());
    expect_lanes_equal(Ml, Mf, "ltdl_factor");
    std::vector<Lane> bl = x;
    std::vector<std::vector<float>> bf = e.x;
    sim::ltdl_solve(m, wl, Ml.data(), bl.data());
    for (int i = 0; i < W; ++i) sim::ltdl_solve(m, wf, Mf[i].data(), bf[i].data());
    expect_lanes_equal(bl, bf, "ltdl_solve");

    // ABA with x as tau
    std::vector<Lane> al(nv);
    std::vector<std::vector<float>> af(W, std::vector<float>(nv));
    sim::aba(m, wl, q.data(), v.data(), x.data(), al.data());
    for (int i = 0; i < W; ++i) sim::aba(m, wf, e.q[i].data(), e.v[i].data(), e.x[i].data(), af[i].data());
    expect_lanes_equal(al, af, "aba");

    // energy
    sim::Energy<Lane> el = sim::energy(m, wl, q.data(), v.data());
    std::vector<std::vector<float>> ef(W);
    for (int i = 0; i < W; ++i) {
      sim::Energy<float> f = sim::energy(m, wf, e.q[i].data(), e.v[i].data());
      ef[i] = {f.kinetic, f.potential};
    }
    expect_lanes_equal({el.kinetic, el.potential}, ef, "energy");
  }
}

// 1000 semi-implicit Euler steps (free flight under gravity and constant random torques; joints and
// base spin, so the quaternion exponential's sin/cos and the renormalization run in every step)
TEST(Lane, ThousandEulerStepsMatchScalarFloatBitForBit) {
  for (const Model& m : models()) {
    SCOPED_TRACE(m.name + " nbody " + std::to_string(m.nbody));
    Envs e = random_envs(m, 5, 2.0, 1.0);
    std::vector<Lane> q = pack(e.q), v = pack(e.v), tau = pack(e.x);
    sim::Workspace<Lane> wl(m);
    sim::Workspace<float> wf(m);
    const float dt = 0.002f;
    // step by step, so that a failure names the first step that differs
    for (int s = 0; s < 1000; ++s) {
      sim::semi_implicit_euler(m, q.data(), v.data(), wl, tau.data(), Lane(dt));
      for (int i = 0; i < W; ++i) sim::semi_implicit_euler(m, e.q[i].data(), e.v[i].data(), wf, e.x[i].data(), dt);
      SCOPED_TRACE("step " + std::to_string(s));
      expect_lanes_equal(q, e.q, "q");
      expect_lanes_equal(v, e.v, "v");
      if (::testing::Test::HasFailure()) break;
    }
    // the run stayed finite (a NaN trajectory would compare equal too)
    for (int i = 0; i < W; ++i)
      for (float y : e.v[i]) ASSERT_TRUE(std::isfinite(y));
  }
}

namespace {

// sphere slots against the horizontal plane z = ground (ground per lane): written once over S, so the
// lanes and the scalar float path fill their slots by the same operations
template <class S>
void sphere_plane_contacts(const Model& m, const sim::ContactLayout& lay, double margin, const sim::Kinematics<S>& k,
                           const S& ground, sim::Contact<S>* slots) {
  for (size_t i = 0; i < lay.sphere_geoms.size(); ++i) {
    const int g = lay.sphere_geoms[i];
    const sim::Vec3<S> gp{S(m.geom_pos[g][0]), S(m.geom_pos[g][1]), S(m.geom_pos[g][2])};
    const sim::Vec3<S> c = sim::transform_point(k.X_world[m.geom_body[g]], gp);
    const S dist = c.z - ground - S(m.geom_size[g][0]);
    for (int j = 0; j < lay.sphere_contacts; ++j) {  // a plane has no second face
      sim::Contact<S>& out = slots[lay.sphere_slot(int(i), j)];
      out.n = {S(0), S(0), S(1)};
      out.p = {c.x, c.y, ground};
      out.depth = S(0) - dist;
      out.body = m.geom_body[g];
      out.geom = g;
      out.active = sim::Mask<S>(j == 0) & (dist < S(margin));
    }
  }
}

// one step of the full pipeline with the plane contacts in the slots
template <class S>
void plane_step(const Model& m, const sim::SimParams& sp, const sim::ContactLayout& lay, const sim::Params<S>& p,
                const S& ground, sim::State<S>& s, sim::StepWorkspace<S>& ws, const S* target) {
  sim::stage_kinematics(m, sp, p, s, ws);
  sphere_plane_contacts(m, lay, sp.contact.margin, ws.dyn.kin, ground, ws.contacts.data());
  sim::step_given_contacts(m, sp, p, s, ws, sim::Drive::JointTarget, target);
}

}  // namespace

// the step (DC motor, added base mass, CRBA/LTDL, RNEA, PGS contact solve with masks for contact on/off
// and the friction cone, integration) on ANYmal D dropped onto the ground: per-lane Params (mu, added
// mass, kp, kd), per-lane ground height, initial state and joint targets; 1000 steps (5 s), every step
// of every lane equal to the scalar float path bit for bit
TEST(Lane, ThousandContactStepsMatchScalarFloatBitForBit) {
  const Model m = robot::load_urdf(robot::anymal_d_urdf_path());
  sim::SimParams sp;
  sp.contact.body_slots = 0;  // the feet's sphere slots only (body slots come from FCL detection)
  const sim::ContactLayout lay(m, sp.contact);
  ASSERT_EQ(lay.nslot, lay.sphere_slots);
  const std::vector<double> qdef = robot::anymal_d_default_joint_angles(m);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);

  std::vector<sim::Params<float>> pf(W);
  std::vector<sim::State<float>> sf(W, sim::State<float>(m, lay));
  std::vector<float> ground(W);
  std::vector<std::vector<float>> target(W, std::vector<float>(m.njnt));
  for (int i = 0; i < W; ++i) {
    pf[i].mu = float(0.6 + 0.4 * u(rng));
    pf[i].added_base_mass = float(5.0 * u(rng));
    pf[i].kp = float(80.0 + 20.0 * u(rng));
    pf[i].kd = float(2.0 + 0.5 * u(rng));
    ground[i] = float(0.05 * u(rng));
    sf[i].q[0] = float(0.2 * u(rng)), sf[i].q[1] = float(0.2 * u(rng));
    sf[i].q[2] = ground[i] + float(0.58 + 0.05 * u(rng));
    sf[i].q[3] = 1.0f, sf[i].q[4] = float(0.03 * u(rng)), sf[i].q[5] = float(0.03 * u(rng));
    for (int j = 0; j < m.njnt; ++j) {
      sf[i].q[7 + j] = float(qdef[j] + 0.1 * u(rng));
      target[i][j] = float(qdef[j] + 0.3 * u(rng));
    }
    for (int k = 0; k < m.nv; ++k) sf[i].v[k] = float(0.3 * u(rng));
  }
  // the same envs in one block
  sim::Params<Lane> pl;
  sim::State<Lane> sl(m, lay);
  Lane gl;
  std::vector<Lane> tl(m.njnt);
  for (int i = 0; i < W; ++i) {
    sim::set_lane(pl, i, pf[i]);
    sim::set_lane(sl, i, sf[i]);
    gl.set(i, ground[i]);
    for (int j = 0; j < m.njnt; ++j) tl[j].set(i, target[i][j]);
  }
  sim::StepWorkspace<Lane> wl(m, lay);
  sim::StepWorkspace<float> wf(m, lay);
  int active_steps = 0;   // foot-steps in contact
  float max_depth = 0.0f;  // deepest foot penetration of the scalar path
  for (int step = 0; step < 1000; ++step) {
    plane_step(m, sp, lay, pl, gl, sl, wl, tl.data());
    std::vector<std::vector<float>> q(W), v(W), imp(W), force(W);
    for (int i = 0; i < W; ++i) {
      plane_step(m, sp, lay, pf[i], ground[i], sf[i], wf, target[i].data());
      q[i] = sf[i].q, v[i] = sf[i].v, imp[i] = sf[i].impulse;
      for (int k = 0; k < lay.nslot; ++k) {
        force[i].push_back(wf.normal_force[k]);
        if (wf.contacts[k].active) ++active_steps;
        max_depth = std::max(max_depth, float(wf.contacts[k].depth));
      }
    }
    SCOPED_TRACE("step " + std::to_string(step));
    expect_lanes_equal(sl.q, q, "q");
    expect_lanes_equal(sl.v, v, "v");
    expect_lanes_equal(sl.impulse, imp, "impulse");
    expect_lanes_equal(wl.normal_force, force, "normal_force");
    if (::testing::Test::HasFailure()) break;
  }
  // the feet landed: contacts were on most of the time (so the masks for contact on/off and the
  // friction cone ran in both states). With foot slots only, a robot whose legs fold may put its
  // base through the ground; the deepest foot penetration is recorded, not checked (physics is the
  // solver's tests' business, this test checks lanes against the scalar path)
  EXPECT_GT(active_steps, 1000 * W * 2);
  RecordProperty("max_foot_depth_m", std::to_string(max_depth));
  // the AoSoA helpers move an env out of its lane unchanged
  for (int i = 0; i < W; ++i) {
    sim::State<float> out(m, lay);
    sim::Params<float> po;
    sim::get_lane(sl, i, out);
    sim::get_lane(pl, i, po);
    EXPECT_EQ(std::memcmp(out.q.data(), sf[i].q.data(), m.nq * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(out.impulse.data(), sf[i].impulse.data(), out.impulse.size() * sizeof(float)), 0);
    EXPECT_TRUE(same_bits(po.kp, pf[i].kp) && same_bits(po.mu, pf[i].mu));
  }
  EXPECT_EQ(sim::block_count(1000), (1000 + W - 1) / W);
  for (int i = 0; i < W; ++i)
    for (float x : sf[i].v) ASSERT_TRUE(std::isfinite(x));
}

namespace {

// the quaternion product as compiled (the vectorizer may pair its lanes)
__attribute__((noinline)) sim::Quat<float> quat_mul(const sim::Quat<float>& a, const sim::Quat<float>& b) {
  return a * b;
}

// the same product with every rounding forced by volatile temporaries (one IEEE op at a time)
sim::Quat<float> quat_mul_sequenced(const sim::Quat<float>& a, const sim::Quat<float>& b) {
  auto mul = [](float x, float y) {
    volatile float r = x * y;
    return float(r);
  };
  auto add = [](float x, float y) {
    volatile float r = x + y;
    return float(r);
  };
  auto sub = [](float x, float y) {
    volatile float r = x - y;
    return float(r);
  };
  return {sub(sub(sub(mul(a.w, b.w), mul(a.x, b.x)), mul(a.y, b.y)), mul(a.z, b.z)),
          sub(add(add(mul(a.w, b.x), mul(a.x, b.w)), mul(a.y, b.z)), mul(a.z, b.y)),
          add(add(sub(mul(a.w, b.y), mul(a.x, b.z)), mul(a.y, b.w)), mul(a.z, b.x)),
          add(sub(add(mul(a.w, b.z), mul(a.x, b.y)), mul(a.y, b.x)), mul(a.z, b.w))};
}

}  // namespace

// the scalar float path rounds every operation as written: GCC 12's SLP vectorizer fused this product
// into vfmaddsub despite -ffp-contract=off until the build turned it off (-fno-tree-slp-vectorize)
TEST(Lane, ScalarFloatQuaternionProductIsNotFused) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int bad = 0;
  for (int k = 0; k < 10000; ++k) {
    sim::Quat<float> a{u(rng), u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng), u(rng)};
    sim::Quat<float> x = quat_mul(a, b), y = quat_mul_sequenced(a, b);
    bad += !same_bits(x.w, y.w) + !same_bits(x.x, y.x) + !same_bits(x.y, y.y) + !same_bits(x.z, y.z);
  }
  EXPECT_EQ(bad, 0);
}
