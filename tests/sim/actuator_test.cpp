#include "sim/actuator.h"

#include <gtest/gtest.h>

#include <experimental/simd>

namespace {
const sim::DcMotorParams p;  // SPEC §1: kp 80, kd 2, saturation 120, effort 80, vmax 7.5
}

// the defaults are SPEC §1's ANYdrive
TEST(Actuator, DefaultParameters) {
  EXPECT_EQ(p.kp, 80.0);
  EXPECT_EQ(p.kd, 2.0);
  EXPECT_EQ(p.saturation, 120.0);
  EXPECT_EQ(p.effort, 80.0);
  EXPECT_EQ(p.vmax, 7.5);
}

// small errors: the plain PD law, tau = kp (q* - q) - kd qdot
TEST(Actuator, LinearPdRegime) {
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, 0.1, 0.0, 0.0), 8.0);
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, 0.1, 0.0, 1.0), 6.0);    // 8 - 2
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, -0.3, 0.2, -1.5), -37.0);  // -40 + 3
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, 0.5, 0.5, 0.0), 0.0);
}

// large errors at low speed: clipped to the effort limit, both signs
TEST(Actuator, EffortClip) {
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, 2.0, 0.0, 0.0), 80.0);     // 160 -> 80
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, -2.0, 0.0, 0.0), -80.0);
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(p, 2.0, 0.0, 2.0), 80.0);     // tau_max = min(120 (1 - 2/7.5), 80) = 80
}

// high speed: the torque-speed line sat (1 - qdot / vmax) limits the torque along the motion
TEST(Actuator, TorqueSpeedLine) {
  // qdot = +5: tau_max = 120 (1 - 2/3) = 40; against the motion the effort limit still holds
  EXPECT_NEAR(sim::dc_motor_torque(p, 2.0, 0.0, 5.0), 40.0, 1e-12);    // 150 -> 40
  EXPECT_NEAR(sim::dc_motor_torque(p, -2.0, 0.0, 5.0), -80.0, 1e-12);  // -170 -> max(-200, -80)
  // qdot = -5: mirrored
  EXPECT_NEAR(sim::dc_motor_torque(p, -2.0, 0.0, -5.0), -40.0, 1e-12);  // -150 -> -40
  EXPECT_NEAR(sim::dc_motor_torque(p, 2.0, 0.0, -5.0), 80.0, 1e-12);
  // beyond vmax no torque along the motion, braking still allowed
  EXPECT_EQ(sim::dc_motor_torque(p, 0.5, 0.0, 10.0), 0.0);           // 20 -> tau_max = 0
  EXPECT_NEAR(sim::dc_motor_torque(p, -0.5, 0.0, 10.0), -60.0, 1e-12);  // within [-80, 0]
  EXPECT_NEAR(sim::dc_motor_torque(p, -2.0, 0.0, 10.0), -80.0, 1e-12);
  EXPECT_EQ(sim::dc_motor_torque(p, -0.5, 0.0, -10.0), 0.0);
  // exactly at vmax the line reaches zero
  EXPECT_EQ(sim::dc_motor_torque(p, 1.0, 0.0, 7.5), 0.0);
}

// other gains go through the struct; float and the batch form agree with the scalar double
TEST(Actuator, ParamsFloatAndBatch) {
  sim::DcMotorParams q{300.0, 5.0, 120.0, 80.0, 7.5};
  EXPECT_DOUBLE_EQ(sim::dc_motor_torque(q, 0.1, 0.0, 1.0), 25.0);  // 30 - 5
  const double qt[5] = {0.1, 2.0, -2.0, 0.5, -0.3}, qq[5] = {0, 0, 0, 0, 0.2}, qd[5] = {1, 5, -5, 10, -1.5};
  double td[5];
  float tf[5], qtf[5], qqf[5], qdf[5];
  for (int i = 0; i < 5; ++i) qtf[i] = float(qt[i]), qqf[i] = float(qq[i]), qdf[i] = float(qd[i]);
  sim::dc_motor_torques(p, 5, qt, qq, qd, td);
  sim::dc_motor_torques(p, 5, qtf, qqf, qdf, tf);
  const double expect[5] = {6, 40, -40, 0, -37};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(td[i], expect[i], 1e-12) << i;
    EXPECT_EQ(td[i], sim::dc_motor_torque(p, qt[i], qq[i], qd[i])) << i;
    EXPECT_NEAR(tf[i], expect[i], 1e-4) << i;
  }
}

// the same template runs lane-wise on a SIMD type (its min/max found by argument-dependent lookup)
TEST(Actuator, SimdLanesMatchScalar) {
  namespace stdx = std::experimental;
  using Lane = stdx::fixed_size_simd<double, 4>;
  const double qt[4] = {0.1, 2.0, -2.0, -0.5}, qq[4] = {0, 0, 0, 0}, qd[4] = {1, 5, -5, 10};
  Lane t(qt, stdx::element_aligned), q(qq, stdx::element_aligned), v(qd, stdx::element_aligned);
  Lane tau = sim::dc_motor_torque(p, t, q, v);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(tau[i], sim::dc_motor_torque(p, qt[i], qq[i], qd[i])) << i;
}
