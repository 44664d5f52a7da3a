// The ANYdrive as a DC motor (IsaacLab's DCMotor): a PD law, then a torque-speed limit (SPEC §1).
#pragma once
#include "sim/scalar.h"

namespace sim {

struct DcMotorParams {
  double kp = 80.0;           // stiffness, N m / rad
  double kd = 2.0;            // damping, N m s / rad
  double saturation = 120.0;  // stall torque of the torque-speed line, N m
  double effort = 80.0;       // continuous effort limit, N m
  double vmax = 7.5;          // speed at which the line reaches zero torque, rad/s
};

// tau = kp (q* - q) - kd qdot, clipped to [tau_min(qdot), tau_max(qdot)] with
//   tau_max = clip(sat (1 - qdot / vmax), 0, effort),  tau_min = clip(sat (-1 - qdot / vmax), -effort, 0)
// (IsaacLab, isaaclab/actuators/actuator_pd.py, DCMotor._clip_effort). Branch-free over S: min and
// max are sim/scalar.h's helpers found by overload, so a SIMD lane type with its overloads plugs in.
// The gains may be per env (kp, kd of type S: domain randomization, sim::Params); the limits are shared.
template <class S>
inline S dc_motor_torque(const DcMotorParams& p, const S& kp, const S& kd, const S& q_target, const S& q,
                         const S& qdot) {
  using sim::max;
  using sim::min;
  const S zero(0), one(1), sat(p.saturation), eff(p.effort), vmax(p.vmax);
  const S tau = kp * (q_target - q) - kd * qdot;
  const S ratio = qdot / vmax;
  const S tau_max = min(max(sat * (one - ratio), zero), eff);
  const S tau_min = min(max(sat * (-one - ratio), -eff), zero);
  return min(max(tau, tau_min), tau_max);
}

// as above with the gains of p (kp, kd)
template <class S>
inline S dc_motor_torque(const DcMotorParams& p, const S& q_target, const S& q, const S& qdot) {
  return dc_motor_torque(p, S(p.kp), S(p.kd), q_target, q, qdot);
}

// n joints at once: tau[i] = dc_motor_torque(p, q_target[i], q[i], qdot[i])
template <class S>
void dc_motor_torques(const DcMotorParams& p, int n, const S* q_target, const S* q, const S* qdot, S* tau);

extern template void dc_motor_torques<double>(const DcMotorParams&, int, const double*, const double*,
                                              const double*, double*);
extern template void dc_motor_torques<float>(const DcMotorParams&, int, const float*, const float*,
                                             const float*, float*);

}  // namespace sim
