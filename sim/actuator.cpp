#include "sim/actuator.h"

namespace sim {

template <class S>
void dc_motor_torques(const DcMotorParams& p, int n, const S* q_target, const S* q, const S* qdot, S* tau) {
  for (int i = 0; i < n; ++i) tau[i] = dc_motor_torque(p, q_target[i], q[i], qdot[i]);
}

template void dc_motor_torques<double>(const DcMotorParams&, int, const double*, const double*, const double*,
                                       double*);
template void dc_motor_torques<float>(const DcMotorParams&, int, const float*, const float*, const float*,
                                      float*);

}  // namespace sim
