#include "sim/integrate.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/lane.h"

namespace sim {

template <class S>
void integrate_position(const Model& m, S* q, const S* v, S dt) {
  // base position in the world frame
  for (int i = 0; i < 3; ++i) q[i] = q[i] + dt * v[i];
  // base orientation: right-multiply by the exponential of the body angular velocity
  Quat<S> quat{q[3], q[4], q[5], q[6]};
  quat = normalized(quat * quat_exp(Vec3<S>{v[3], v[4], v[5]}, dt));
  q[3] = quat.w, q[4] = quat.x, q[5] = quat.y, q[6] = quat.z;
  // 1-DoF joints
  for (int j = 0; j < m.njnt; ++j) q[7 + j] = q[7 + j] + dt * v[6 + j];
}

template <class S>
void semi_implicit_euler(const Model& m, S* q, S* v, Workspace<S>& ws, const S* tau, S dt) {
  S* qacc = ws.qacc.data();
  aba(m, ws, q, v, tau, qacc);
  for (int i = 0; i < m.nv; ++i) v[i] = v[i] + dt * qacc[i];
  integrate_position(m, q, v, dt);
}

void semi_implicit_euler(const Model& m, std::vector<double>& q, std::vector<double>& v,
                         std::span<const double> tau, double dt, int steps) {
  check_input(q, m.nq, "q");
  check_input(v, m.nv, "v");
  check_input(tau, m.nv, "tau");
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("dt must be positive and finite, got " + std::to_string(dt));
  if (steps < 0) throw std::invalid_argument("steps must be >= 0, got " + std::to_string(steps));
  Workspace<double> ws(m);
  for (int s = 0; s < steps; ++s) semi_implicit_euler(m, q.data(), v.data(), ws, tau.data(), dt);
}

template void integrate_position<double>(const Model&, double*, const double*, double);
template void integrate_position<float>(const Model&, float*, const float*, float);
template void semi_implicit_euler<double>(const Model&, double*, double*, Workspace<double>&, const double*, double);
template void semi_implicit_euler<float>(const Model&, float*, float*, Workspace<float>&, const float*, float);

template void integrate_position<Lane>(const Model&, Lane*, const Lane*, Lane);
template void semi_implicit_euler<Lane>(const Model&, Lane*, Lane*, Workspace<Lane>&, const Lane*, Lane);

}  // namespace sim
