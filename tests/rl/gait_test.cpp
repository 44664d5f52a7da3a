// An open-loop trot on rl::Physics: the engine supports locomotion with stiff gains, and the sign of
// the fore-aft swing sets the direction (a check of the feet's friction and swing clearance that no
// standing test makes). Measured with this script (4 s, flat ground, mu 1): kp 300 / kd 5 moves the
// base +1.01 / -1.13 m with each foot in contact 46-57% of the time; kp 80 / kd 2 (SPEC's default)
// keeps every foot in contact 73-88% of the time (the stance legs sag under the trot's load) and moves
// the base -0.22 / -0.08 m, backwards both ways.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "base/thread_pool.h"
#include "rl/locomotion_physics.h"
#include "robot/anymal_d.h"
#include "terrain/layout.h"

namespace {

struct TrotResult {
  double dx = 0.0;                    // base x after the 4 s of trot, m
  std::array<double, 4> contact{};    // fraction of policy steps each foot was in contact
};

// diagonal pairs (LF, RH) and (RF, LH) in antiphase at f Hz: a swing flexes HFE and KFE by
// lift * max(0, sin) and every leg swings fore-aft by swing * cos (relative to the default pose)
std::vector<TrotResult> trot(double kp, double kd, const std::vector<double>& swings) {
  sim::Model model = robot::load_anymal_d();
  terrain::TerrainSet ts{terrain::LayoutParams{}, {{terrain::TerrainType::Flat, 0}}, 1};
  const sim::Heightfield& hf = ts.field(ts.keys()[0]);
  rl::LocomotionConfig c;
  c.kp = kp, c.kd = kd;
  const int n = int(swings.size());
  base::ThreadPool pool(1);
  rl::Physics ph(model, c, n, pool, hf.res());
  const std::vector<double> qd = robot::anymal_d_default_joint_angles(model);
  for (int e = 0; e < n; ++e) {
    ph.set_field(e, &hf);
    ph.set_params(e, 1.0f, 0.0f);
    float q[19] = {0.0f, 0.0f, float(hf.height(0.0, 0.0) + robot::anymal_d_spawn_height), 1.0f, 0.0f, 0.0f, 0.0f};
    for (int j = 0; j < 12; ++j) q[7 + j] = float(qd[j]);
    ph.reset(e, q);
  }
  const double f = 1.5, lift = 0.5, dt = c.physics_dt * c.decimation;
  const int settle = 50, steps = 200;
  std::vector<float> targets(12 * n);
  std::vector<TrotResult> out(n);
  std::vector<double> x0(n);
  for (int k = 0; k < settle + steps; ++k) {
    const double t = k * dt;
    for (int e = 0; e < n; ++e)
      for (int leg = 0; leg < 4; ++leg) {
        const double sign = leg < 2 ? 1.0 : -1.0;  // front legs flex HFE +, KFE -; hind legs mirrored
        const double p = 2 * M_PI * f * t + ((leg == 0 || leg == 3) ? 0.0 : M_PI);
        const double up = k < settle ? 0.0 : std::max(0.0, std::sin(p));
        const double fa = k < settle ? 0.0 : std::cos(p);
        float* u = targets.data() + 12 * e + 3 * leg;
        u[0] = float(qd[3 * leg]);
        u[1] = float(qd[3 * leg + 1] + sign * 0.5 * lift * up + swings[e] * fa);
        u[2] = float(qd[3 * leg + 2] - sign * lift * up);
      }
    ph.step(targets.data());
    for (int e = 0; e < n; ++e) {
      if (k == settle - 1) x0[e] = ph.q(e)[0];
      if (k < settle) continue;
      const std::array<bool, 4> fc = ph.foot_contact(e);
      for (int i = 0; i < 4; ++i) out[e].contact[i] += fc[i] ? 1.0 / steps : 0.0;
    }
  }
  for (int e = 0; e < n; ++e) out[e].dx = ph.q(e)[0] - x0[e];
  return out;
}

TEST(Gait, OpenLoopTrotWalksBothWaysWithStiffGains) {
  const std::vector<TrotResult> r = trot(300.0, 5.0, {0.15, -0.15});
  EXPECT_GT(r[0].dx, 0.5);
  EXPECT_LT(r[1].dx, -0.5);
  for (const TrotResult& x : r)
    for (double c : x.contact) {
      EXPECT_GT(c, 0.3);  // the swing feet leave the ground, the stance feet hold it
      EXPECT_LT(c, 0.8);
    }
}

}  // namespace
