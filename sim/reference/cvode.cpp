#include "sim/reference/cvode.h"

#include <memory>  // before the SUNDIALS headers

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "sim/dynamics.h"
#include "sim/kinematics.h"

namespace sim::reference {

namespace {

// "CV_TOO_MUCH_WORK" for a CVODE return flag
std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

}  // namespace

struct CvodeIntegrator::Impl {
  const Model& model;
  TorqueFn tau_fn;
  Workspace<double> ws;
  std::vector<double> q, tau, qacc;  // scratch of the right-hand side
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  SUNNonlinearSolver nls = nullptr;
  void* mem = nullptr;
  double t = 0.0;
  std::exception_ptr rhs_error;  // an exception thrown inside the right-hand side
  std::string last_message;      // CVODE's last error message

  Impl(const Model& m, TorqueFn fn) : model(m), tau_fn(std::move(fn)), ws(m), q(m.nq), tau(m.nv), qacc(m.nv) {}

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (nls) SUNNonlinSolFree(nls);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }

  // throw with the flag's name when a CVODE call fails
  void check(int flag, const char* call) {
    if (flag >= 0) return;
    if (rhs_error) std::rethrow_exception(rhs_error);
    throw std::runtime_error(std::string("CVODE ") + call + " failed with " + flag_name(flag) + " (flag " +
                             std::to_string(flag) + ") at t = " + std::to_string(t) +
                             (last_message.empty() ? "" : ": " + last_message));
  }

  // xdot = (v_world, 1/2 quat * (0, omega_B), qd, ABA(q, v, tau))
  int rhs(double time, const double* x, double* xdot) {
    const int nq = model.nq, nv = model.nv;
    const double* v = x + nq;
    double n = std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
    if (!(n > 0.0) || !std::isfinite(n)) return 1;  // recoverable: CVODE retries a smaller step
    for (int i = 0; i < nq; ++i) q[i] = x[i];
    for (int i = 3; i < 7; ++i) q[i] /= n;
    for (int i = 0; i < 3; ++i) xdot[i] = v[i];
    // quaternion rate of the unnormalized state, so its norm is a first integral
    double w = x[3], a = x[4], b = x[5], c = x[6], wx = v[3], wy = v[4], wz = v[5];
    xdot[3] = 0.5 * (-a * wx - b * wy - c * wz);
    xdot[4] = 0.5 * (w * wx + b * wz - c * wy);
    xdot[5] = 0.5 * (w * wy - a * wz + c * wx);
    xdot[6] = 0.5 * (w * wz + a * wy - b * wx);
    for (int j = 0; j < model.njnt; ++j) xdot[7 + j] = v[6 + j];
    tau_fn(time, q, std::span<const double>(v, nv), tau);
    aba(model, ws, q.data(), v, tau.data(), xdot + nq);
    return 0;
  }

  // CVODE's C callbacks; an exception must not unwind through CVODE, so it is kept and rethrown
  static int rhs_callback(double t, N_Vector x, N_Vector xdot, void* user) {
    auto* impl = static_cast<Impl*>(user);
    // after an exception every evaluation fails, so CVODE gives up at once instead of retrying
    // ever smaller steps (it treats a failed evaluation inside the corrector as recoverable)
    if (impl->rhs_error) return -1;
    try {
      return impl->rhs(t, N_VGetArrayPointer(x), N_VGetArrayPointer(xdot));
    } catch (...) {
      impl->rhs_error = std::current_exception();
      return -1;  // unrecoverable
    }
  }

  static void error_callback(int, const char* module, const char* function, char* msg, void* user) {
    static_cast<Impl*>(user)->last_message = std::string(module) + "::" + function + ": " + msg;
  }
};

CvodeIntegrator::CvodeIntegrator(const Model& m, std::span<const double> q0, std::span<const double> v0,
                                 TorqueFn tau, CvodeOptions o) {
  check_input(q0, m.nq, "q0");
  check_input(v0, m.nv, "v0");
  if (!(q0[3] * q0[3] + q0[4] * q0[4] + q0[5] * q0[5] + q0[6] * q0[6] > 1e-20))
    throw std::invalid_argument("q0[3:7]: the base quaternion has zero norm");
  if (!tau) throw std::invalid_argument("CvodeIntegrator: the torque function is empty");
  if (!(o.rtol > 0.0) || !(o.atol > 0.0))
    throw std::invalid_argument("CvodeOptions: rtol and atol must be positive, got rtol = " + std::to_string(o.rtol) +
                                ", atol = " + std::to_string(o.atol));
  if (o.max_steps <= 0 || !(o.max_step >= 0.0))
    throw std::invalid_argument("CvodeOptions: max_steps must be > 0 and max_step >= 0");
  impl_ = std::make_unique<Impl>(m, std::move(tau));
  Impl& s = *impl_;
  if (SUNContext_Create(nullptr, &s.ctx) != 0) throw std::runtime_error("CVODE: SUNContext_Create failed");
  s.y = N_VNew_Serial(m.nq + m.nv, s.ctx);
  if (!s.y) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  double* y = N_VGetArrayPointer(s.y);
  for (int i = 0; i < m.nq; ++i) y[i] = q0[i];
  for (int i = 0; i < m.nv; ++i) y[m.nq + i] = v0[i];
  s.mem = CVodeCreate(CV_ADAMS, s.ctx);
  if (!s.mem) throw std::runtime_error("CVODE: CVodeCreate failed");
  s.check(CVodeSetErrHandlerFn(s.mem, Impl::error_callback, &s), "CVodeSetErrHandlerFn");
  s.check(CVodeInit(s.mem, Impl::rhs_callback, 0.0, s.y), "CVodeInit");
  s.check(CVodeSetUserData(s.mem, &s), "CVodeSetUserData");
  s.check(CVodeSStolerances(s.mem, o.rtol, o.atol), "CVodeSStolerances");
  s.check(CVodeSetMaxNumSteps(s.mem, o.max_steps), "CVodeSetMaxNumSteps");
  if (o.max_step > 0.0) s.check(CVodeSetMaxStep(s.mem, o.max_step), "CVodeSetMaxStep");
  s.nls = SUNNonlinSol_FixedPoint(s.y, 0, s.ctx);
  if (!s.nls) throw std::runtime_error("CVODE: SUNNonlinSol_FixedPoint failed");
  s.check(CVodeSetNonlinearSolver(s.mem, s.nls), "CVodeSetNonlinearSolver");
}

CvodeIntegrator::CvodeIntegrator(const Model& m, std::span<const double> q0, std::span<const double> v0,
                                 std::span<const double> tau, CvodeOptions o)
    : CvodeIntegrator(
          m, q0, v0,
          [&m, t = (check_input(tau, m.nv, "tau"), std::vector<double>(tau.begin(), tau.end()))](
              double, std::span<const double>, std::span<const double>, std::span<double> out) {
            for (int i = 0; i < m.nv; ++i) out[i] = t[i];
          },
          o) {}

CvodeIntegrator::~CvodeIntegrator() = default;

CvodeSample CvodeIntegrator::advance_to(double t) {
  Impl& s = *impl_;
  if (!std::isfinite(t) || !(t > s.t))
    throw std::invalid_argument("CvodeIntegrator::advance_to: t = " + std::to_string(t) +
                                " must be finite and after the current time " + std::to_string(s.t));
  double reached = s.t;
  s.check(CVode(s.mem, t, s.y, &reached, CV_NORMAL), "CVode");
  s.t = reached;
  const Model& m = s.model;
  const double* y = N_VGetArrayPointer(s.y);
  CvodeSample out;
  out.t = reached;
  out.q.assign(y, y + m.nq);
  out.v.assign(y + m.nq, y + m.nq + m.nv);
  double n = std::sqrt(out.q[3] * out.q[3] + out.q[4] * out.q[4] + out.q[5] * out.q[5] + out.q[6] * out.q[6]);
  for (int i = 3; i < 7; ++i) out.q[i] /= n;
  return out;
}

double CvodeIntegrator::time() const { return impl_->t; }

long CvodeIntegrator::num_steps() const {
  long n = 0;
  CVodeGetNumSteps(impl_->mem, &n);
  return n;
}

long CvodeIntegrator::num_rhs() const {
  long n = 0;
  CVodeGetNumRhsEvals(impl_->mem, &n);
  return n;
}

std::vector<CvodeSample> simulate(const Model& m, std::span<const double> q0, std::span<const double> v0,
                                  TorqueFn tau, std::span<const double> times, CvodeOptions options) {
  CvodeIntegrator integrator(m, q0, v0, std::move(tau), options);
  std::vector<CvodeSample> out;
  out.reserve(times.size());
  for (double t : times) out.push_back(integrator.advance_to(t));
  return out;
}

}  // namespace sim::reference
