#include "sim/state.h"

#include <limits>

namespace sim {

template <class S>
State<S>::State(const Model& m, const ContactLayout& lay)
    : q(m.nq, S(0)), v(m.nv, S(0)), impulse(3 * static_cast<size_t>(lay.nslot), S(0)) {
  // the identity base orientation, so a fresh State is a valid configuration
  q[3] = S(1);
}

template <class S>
StepWorkspace<S>::StepWorkspace(const Model& m, const ContactLayout& lay)
    : dyn(m),
      base_inertia(dyn.kin.tree.inertia[0]),
      nslot(lay.nslot),
      nrow(3 * lay.nslot),
      tau(m.nv, S(0)),
      contacts(lay.nslot),
      M(static_cast<size_t>(m.nv) * m.nv, S(0)),
      bias(m.nv, S(0)),
      vstar(m.nv, S(0)),
      t1(lay.nslot),
      t2(lay.nslot),
      J(static_cast<size_t>(nrow) * m.nv, S(0)),
      MinvJt(static_cast<size_t>(nrow) * m.nv, S(0)),
      A(static_cast<size_t>(nrow) * nrow, S(0)),
      b(nrow, S(0)),
      target(lay.nslot, S(0)),
      lambda(nrow, S(0)),
      slot_force(lay.nslot, zero3<S>()),
      body_force(m.nbody, zero3<S>()),
      normal_force(lay.nslot, S(0)) {
  for (Contact<S>& c : contacts) c = Contact<S>{zero3<S>(), zero3<S>(), S(0), -1, -1, Mask<S>(false)};
#ifdef HERD_NAN_POISON
  // scratch starts as NaN so that a read before a write shows (debug aid); the rows of empty slots
  // in MinvJt and A stay NaN: they are never read
  const S nan = S(std::numeric_limits<float>::quiet_NaN());
  for (std::vector<S>* x : {&M, &bias, &vstar, &J, &MinvJt, &A, &b, &target, &lambda})
    for (S& e : *x) e = nan;
#endif
}

template struct State<double>;
template struct State<float>;
template struct StepWorkspace<double>;
template struct StepWorkspace<float>;

}  // namespace sim
