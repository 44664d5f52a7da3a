// The double-precision reference integrator of the contact-free system: SUNDIALS CVODE on
// x = (q, v), qdot = (v_world, 1/2 quat * (0, omega_B), qd), vdot = ABA(q, v, tau(t, q, v)).
//
// Method: Adams-Moulton (variable order up to 12) with fixed-point (functional) iteration. The
// passive rigid-body system has no springs, dampers or contacts, so it is not stiff: the step is set
// by accuracy, and at rtol 1e-10 the high-order Adams method takes far fewer right-hand sides than
// BDF (order <= 5), with no Jacobian (a dense difference-quotient Jacobian would cost nq + nv ABA
// calls per evaluation).
#pragma once
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "sim/model.h"

namespace sim::reference {

// generalized force tau (nv) at time t and state (q, v); q's quaternion is unit
using TorqueFn = std::function<void(double t, std::span<const double> q, std::span<const double> v,
                                    std::span<double> tau)>;

struct CvodeOptions {
  double rtol = 1e-10;        // relative tolerance
  double atol = 1e-12;        // absolute tolerance (every component)
  long max_steps = 10000000;  // internal steps allowed per advance_to
  double max_step = 0.0;      // largest internal step, 0 = unlimited
};

// the state at an output time; q's quaternion renormalized
struct CvodeSample {
  double t = 0.0;
  std::vector<double> q, v;
};

class CvodeIntegrator {
 public:
  // starts at t = 0 from (q0, v0); m must outlive the integrator; throws std::invalid_argument on bad sizes, non-finite values,
  // a zero quaternion or bad options, std::runtime_error (naming the CVODE flag) on CVODE failure
  CvodeIntegrator(const Model& m, std::span<const double> q0, std::span<const double> v0, TorqueFn tau,
                  CvodeOptions options = {});
  // a constant generalized force tau (nv)
  CvodeIntegrator(const Model& m, std::span<const double> q0, std::span<const double> v0,
                  std::span<const double> tau, CvodeOptions options = {});
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  // integrate to time t (> the current time) and return the state there
  CvodeSample advance_to(double t);
  double time() const;
  long num_steps() const;  // internal CVODE steps so far
  long num_rhs() const;    // right-hand-side evaluations so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// the states at the increasing output times (each > 0)
std::vector<CvodeSample> simulate(const Model& m, std::span<const double> q0, std::span<const double> v0,
                                  TorqueFn tau, std::span<const double> times, CvodeOptions options = {});

}  // namespace sim::reference
