// Time stepping of the contact-free system x = (q, v): semi-implicit Euler over S.
#pragma once
#include <span>
#include <vector>

#include "sim/dynamics.h"
#include "sim/model.h"

namespace sim {

// q <- q (+) dt v, MuJoCo's mj_integratePos: base position += dt v[0:3] (world frame); base
// quaternion <- quat * exp(omega_B dt) (rotation by |omega_B| dt about omega_B, body frame), then
// renormalized; joints += dt v
template <class S>
void integrate_position(const Model& m, S* q, const S* v, S dt);

// one semi-implicit (symplectic) Euler step: qacc = ABA(q, v, tau); v += dt qacc; q <- q (+) dt v
// with the new v (MuJoCo's Euler integrator without damping)
template <class S>
void semi_implicit_euler(const Model& m, S* q, S* v, Workspace<S>& ws, const S* tau, S dt);

// double convenience: n steps of semi_implicit_euler with a constant tau (checked inputs)
void semi_implicit_euler(const Model& m, std::vector<double>& q, std::vector<double>& v,
                         std::span<const double> tau, double dt, int steps);

}  // namespace sim
