// The contact solve: velocity-level time stepping with Coulomb friction by projected Gauss-Seidel.
//
// Time stepping (Stewart & Trinkle, "An implicit time-stepping scheme for rigid body dynamics with
// inelastic collisions and Coulomb friction", IJNME 1996; Anitescu & Potra, "Formulating dynamic
// multi-rigid-body contact problems with friction as solvable linear complementarity problems",
// Nonlinear Dynamics 1997): impulses instead of forces, one velocity update per step,
//   M (v+ - v) = dt (tau - bias) + J^T lambda,   q+ = q (+) dt v+   (semi-implicit Euler)
// so with v* = v + dt M^-1 (tau - bias) and the Delassus matrix A = J M^-1 J^T the contact-space
// velocity is  w = J v+ = b + A lambda,  b = J v*.
//
// Rows: 3 per slot, the contact normal n (terrain toward body) and two tangents t1, t2; J_p is the
// point Jacobian of the body's material point at the contact point p in v's coordinates (MuJoCo's
// mj_jac): with r = p - p_base, for a direction d
//   base linear (world):  d,    base angular (base frame):  R^T (r x d),
//   revolute joint i (world axis a at origin o):  a . ((p - o) x d),   prismatic:  a . d.
//
// Conditions per active slot (no restitution):
//   lambda_n >= 0,  w_n - target >= 0,  lambda_n (w_n - target) = 0
//   |lambda_t| <= mu lambda_n, and w_t = 0 while inside the cone (stick), lambda_t on its rim otherwise
// Normal target (drift correction, Catto, "Iterative dynamics with temporal coherence", GDC 2005:
// Baumgarte's bias with a slop; speculative contacts for gaps, Catto GDC 2013, Box2D's b2_speculative):
//   target = erp max(depth - slop, 0) / dt   for depth >= 0 (penetrating)
//   target = depth / dt                       for depth < 0 (a gap: approach by at most the gap)
//
// Friction model: the Coulomb cone (a disc of radius mu lambda_n per slot), not a pyramid. The cone
// is isotropic (the stick/slide threshold tan(theta) = mu holds in every direction; a pyramid's
// edges allow sqrt(2) mu along its diagonals). Per slot the tangent pair is one 2x2 block: its exact
// stick solution when that lies in the disc, else a projected-gradient step onto the rim
// (disc_update), so that at convergence a sliding contact's impulse opposes its slip velocity
// (maximal dissipation, the condition MuJoCo's elliptic-cone PGS solves per contact); branch-free.
//
// PGS (Gauss-Seidel on the LCP with projection, Cottle, Pang & Stone 1992, sec. 5.2; Erleben,
// "Velocity-based shock propagation", 2007): sweeps over the slots in order; for slot k
//   lambda_n <- max(0, lambda_n - (w_n - target) / D)
//   lambda_t <- lambda_t - A_tt^-1 w_t if inside the disc |.| <= mu lambda_n, else the rim step
// (w recomputed from the current lambda for each row). The sliding diagonal D: on the rim the next
// tangent step sets lambda_t = mu lambda_n e (e = lambda_t / |lambda_t|), so along Coulomb's sliding
// branch dw_n/dlambda_n = A_nn + mu A_nt.e (the sliding contact's friction folded into its normal
// column: Pfeiffer & Glocker, "Multibody Dynamics with Unilateral Contacts", 1996, ch. 6);
//   D = A_nn + max(0, mu A_nt.e) on the rim, D = A_nn inside it.
// With A_nn alone the normal step overshoots by the factor D / A_nn, and for D > 2 A_nn (a leg
// sliding on a steep face: friction lifts the foot) the normal/tangent split cycles with period 2
// (lambda_n 0, then too large), so the sweeps may stop with lambda_n = 0 on a penetrating contact.
// D > 0 only rescales the step: the fixed points (the conditions above) are unchanged; D < A_nn
// (friction pulling the foot in, down to Painleve's D <= 0) keeps A_nn.
// a fixed number of sweeps (no early exit: one code path for every lane), warm-started with the
// previous step's impulse of the slot projected onto the new contact basis (stored in the world frame).
// Inactive slots have zero rows; their impulses are held at 0 by masks.
#include "sim/contact_solver.h"

#include <stdexcept>
#include <string>

#include "sim/lane.h"

namespace sim {

template <class S>
void tangent_basis(const Vec3<S>& n, Vec3<S>& t1, Vec3<S>& t2) {
  // helper axis a = ex, or ey when n is within ~53 degrees of ex; t1 = a - (a.n) n normalized
  Mask<S> use_x = abs(n.x) < S(0.6);
  Vec3<S> a{select(use_x, S(1), S(0)), select(use_x, S(0), S(1)), S(0)};
  Vec3<S> t = a - dot(a, n) * n;
  t1 = (S(1) / sqrt(dot(t, t))) * t;
  t2 = cross(n, t1);
}

namespace {

// the bodies on the path from a slot's body to the base, and the test "is body i on it" (joint i - 1
// moves body i). The int form walks the parent chain; the lane form holds one bit set per lane
// (bit i: body i on the path of that lane's body; Engine checks nbody <= 32)
inline int path_set(const Model&, int body) { return body; }
inline bool on_path(const Model& m, int body, int i) {
  int j = body;
  while (j > i) j = m.body_parent[j];
  return j == i;
}
inline LaneInt path_set(const Model& m, const LaneInt& body) {
  LaneInt bits(0);
  for (int l = 0; l < kLaneWidth; ++l) {
    std::uint32_t b = 0;
    for (int j = body[l]; j > 0; j = m.body_parent[j]) b |= std::uint32_t(1) << j;
    bits.set(l, int(b));
  }
  return bits;
}
inline LaneMask on_path(const Model&, const LaneInt& bits, int i) {
  return to_lane_mask((bits.v & LaneInt::V(1 << i)) != 0);
}

template <class S>
inline Vec3<S> select3(const Mask<S>& k, const Vec3<S>& a, const Vec3<S>& b) {
  return {select(k, a.x, b.x), select(k, a.y, b.y), select(k, a.z, b.z)};
}

}  // namespace

template <class S>
[[gnu::flatten]] void contact_jacobian(const Model& m, const Kinematics<S>& k, const Contact<S>* c, int nslot, Vec3<S>* t1,
                      Vec3<S>* t2, S* J) {
  const int nv = m.nv;
  const Pose<S>& X0 = k.X_world[0];
  for (int s = 0; s < nslot; ++s) {
    S* row[3] = {J + (3 * s) * nv, J + (3 * s + 1) * nv, J + (3 * s + 2) * nv};
    for (int r = 0; r < 3; ++r)
      for (int i = 0; i < nv; ++i) row[r][i] = S(0);
    tangent_basis(c[s].n, t1[s], t2[s]);
    if (!any_body(c[s].body)) continue;  // an empty slot has no body (an int, not an S value)
    // lanes without a body keep zero rows (+0, as the scalar path's skipped slot)
    const Mask<S> hb = has_body(c[s].body);
    // directions masked by the slot's activity
    const S on = select(c[s].active, S(1), S(0));
    const Vec3<S> d[3] = {on * c[s].n, on * t1[s], on * t2[s]};
    const Vec3<S>& p = c[s].p;
    const Vec3<S> r = p - X0.p;
    for (int q = 0; q < 3; ++q) {
      // base: linear (world) d, angular (base frame) R^T (r x d)
      const Vec3<S> lin = select3<S>(hb, d[q], zero3<S>());
      const Vec3<S> ang = select3<S>(hb, mul_t(X0.R, cross(r, d[q])), zero3<S>());
      row[q][0] = lin.x, row[q][1] = lin.y, row[q][2] = lin.z;
      row[q][3] = ang.x, row[q][4] = ang.y, row[q][5] = ang.z;
    }
    // the joints on the path from the body to the base (per lane: the lane's body)
    const auto path = path_set(m, c[s].body);
    for (int i = m.nbody - 1; i > 0; --i) {
      const Mask<S> on_i = on_path(m, path, i);
      if (none_of(on_i)) continue;  // an int test: no lane's body has joint i on its path
      const Pose<S>& Xi = k.X_world[i];
      const Vec3<S> a = Xi.R * k.tree.axis[i];
      const Vec3<S> po = p - Xi.p;
      const bool prismatic = k.tree.type[i] == JointType::Prismatic;
      for (int q = 0; q < 3; ++q)
        row[q][5 + i] = select(on_i, prismatic ? dot(a, d[q]) : dot(a, cross(po, d[q])), S(0));
    }
  }
}

template <class S>
[[gnu::flatten]] void delassus(const Model& m, const Workspace<S>& ws, const S* LD, const Contact<S>* c, int nslot, const S* J,
              S* MinvJt, S* A) {
  const int nv = m.nv, nrow = 3 * nslot;
  // MinvJt_r = M^-1 J_r^T by the tree-sparse LTDL solve (Featherstone 2008, Table 6.4)
  for (int k = 0; k < nslot; ++k) {
    if (!any_body(c[k].body)) continue;  // an empty slot: zero rows, never read
    for (int r = 3 * k; r < 3 * k + 3; ++r) {
      S* y = MinvJt + r * nv;
      for (int i = 0; i < nv; ++i) y[i] = J[r * nv + i];
      ltdl_solve(m, ws, LD, y);
    }
  }
  // A_rs = J_r M^-1 J_s^T (symmetric: the upper triangle, mirrored), between non-empty slots
  for (int k = 0; k < nslot; ++k) {
    if (!any_body(c[k].body)) continue;
    for (int l = k; l < nslot; ++l) {
      if (!any_body(c[l].body)) continue;
      for (int r = 3 * k; r < 3 * k + 3; ++r)
        for (int s = (l == k ? r : 3 * l); s < 3 * l + 3; ++s) {
          S a = S(0);
          for (int i = 0; i < nv; ++i) a = a + J[r * nv + i] * MinvJt[s * nv + i];
          A[r * nrow + s] = a;
          A[s * nrow + r] = a;
        }
    }
  }
}

namespace {

// the slots PGS visits (a body in some lane), in slot order, with their lane masks
template <class S>
struct LiveSlots {
  int n = 0;
  int slot[kMaxPgsSlots];
  bool full[kMaxPgsSlots];      // a body in every lane
  Mask<S> lanes[kMaxPgsSlots];  // the lanes holding a body
};

// w_r = b_r + sum_j A_rj lambda_j over the live slots (empty slots' impulses are 0): the contact-space
// velocity of row r at the current impulses; w2 likewise for row r2 (the two tangent rows together)
template <class S>
inline S row_velocity(const LiveSlots<S>& live, int nrow, const S* A, const S* b, const S* lambda, int r) {
  S w = b[r];
  const S* a = A + r * nrow;
  for (int i = 0; i < live.n; ++i) {
    const int j = 3 * live.slot[i];
    const S wk = w + a[j] * lambda[j] + a[j + 1] * lambda[j + 1] + a[j + 2] * lambda[j + 2];
    // lanes without a body in slot k skip it (adding their +0 terms would turn a -0 into +0)
    w = live.full[i] ? wk : select(live.lanes[i], wk, w);
  }
  return w;
}

template <class S>
inline void row_velocity2(const LiveSlots<S>& live, int nrow, const S* A, const S* b, const S* lambda, int r1,
                          S& w1, S& w2) {
  w1 = b[r1], w2 = b[r1 + 1];
  const S* a1 = A + r1 * nrow;
  const S* a2 = a1 + nrow;
  for (int i = 0; i < live.n; ++i) {
    const int j = 3 * live.slot[i];
    const S l0 = lambda[j], l1 = lambda[j + 1], l2 = lambda[j + 2];
    const S u1 = w1 + a1[j] * l0 + a1[j + 1] * l1 + a1[j + 2] * l2;
    const S u2 = w2 + a2[j] * l0 + a2[j + 1] * l1 + a2[j + 2] * l2;
    w1 = live.full[i] ? u1 : select(live.lanes[i], u1, w1);
    w2 = live.full[i] ? u2 : select(live.lanes[i], u2, w2);
  }
}

// the friction update of one slot, x ~ argmin over |x| <= r of 1/2 x^T B x + (w - B l)^T x, for the 2x2
// block B = [a11 a12; a12 a22], the current impulse l and tangential velocity w (the slot's friction
// subproblem with the other impulses fixed):
//   u = l - B^-1 w, the unconstrained minimizer: exact when |u| <= r (stick);
//   otherwise one projected-gradient step onto the rim, x = r g / |g| with g = l - w / e_max
//   (e_max the largest eigenvalue of B: a descent step). Its fixed point on the rim has w = -k x,
//   k >= 0: the slip opposes the impulse (maximal dissipation). Radially projecting u instead is not
//   the minimizer when B is anisotropic: it lets a sliding box accelerate ~15% too fast.
// The block's constants (1 / det B, 1 / e_max) do not change over the sweeps: DiscBlock holds them.
template <class S>
struct DiscBlock {
  S a11, a12, a22, inv_det, inv_e;
};

template <class S>
inline DiscBlock<S> disc_block(const S& a11, const S& a12, const S& a22) {
  const S det = max(a11 * a22 - a12 * a12, S(1e-9) * a11 * a22 + tiny<S>());
  const S half = S(0.5) * (a11 - a22);
  const S e_max = S(0.5) * (a11 + a22) + sqrt(half * half + a12 * a12);
  return {a11, a12, a22, S(1) / det, S(1) / max(e_max, tiny<S>())};
}

template <class S>
inline void disc_update(const DiscBlock<S>& B, const S& w1, const S& w2, const S& r, S& l1, S& l2) {
  const S u1 = l1 - (B.a22 * w1 - B.a12 * w2) * B.inv_det;
  const S u2 = l2 - (B.a11 * w2 - B.a12 * w1) * B.inv_det;
  const Mask<S> inside = u1 * u1 + u2 * u2 <= r * r;
  const S g1 = l1 - w1 * B.inv_e, g2 = l2 - w2 * B.inv_e;
  const S k = r / max(sqrt(g1 * g1 + g2 * g2), tiny<S>());
  l1 = select(inside, u1, k * g1);
  l2 = select(inside, u2, k * g2);
}

}  // namespace

template <class S>
[[gnu::flatten]] S pgs(const Contact<S>* c, int nslot, const S* A, const S* b, const S* target, const S& mu, int iterations,
      S* lambda) {
  if (nslot > kMaxPgsSlots)
    throw std::invalid_argument("pgs: " + std::to_string(nslot) + " contact slots, at most " +
                                std::to_string(kMaxPgsSlots));
  const int nrow = 3 * nslot;
  // the slots holding a body in some lane (an int test, not an S value) and their sweep constants
  LiveSlots<S> live;
  S ann[kMaxPgsSlots], ant1[kMaxPgsSlots], ant2[kMaxPgsSlots];
  DiscBlock<S> disc[kMaxPgsSlots];
  for (int s = 0; s < nslot; ++s) {
    if (!any_body(c[s].body)) continue;  // empty slot: impulse stays 0
    const int i = live.n++;
    live.slot[i] = s;
    live.full[i] = all_body(c[s].body);
    live.lanes[i] = has_body(c[s].body);
    const int rn = 3 * s, r1 = rn + 1, r2 = rn + 2;
    ann[i] = max(A[rn * nrow + rn], tiny<S>());
    ant1[i] = A[rn * nrow + r1];
    ant2[i] = A[rn * nrow + r2];
    disc[i] = disc_block(A[r1 * nrow + r1], A[r1 * nrow + r2], A[r2 * nrow + r2]);
  }
  S change2 = S(0);
  for (int it = 0; it < iterations; ++it) {
    change2 = S(0);
    for (int i = 0; i < live.n; ++i) {
      const int s = live.slot[i];
      const Mask<S> on = c[s].active;
      const int rn = 3 * s, r1 = rn + 1, r2 = rn + 2;
      // normal row: lambda_n <- max(0, lambda_n - (w_n - target) / D), D = A_nn + max(0, mu A_nt.e) on
      // the rim, A_nn inside it (see the top of this file: the sliding diagonal)
      const S wn = row_velocity(live, nrow, A, b, lambda, rn);
      const S lt = sqrt(lambda[r1] * lambda[r1] + lambda[r2] * lambda[r2]);
      const S feed = mu * (ant1[i] * lambda[r1] + ant2[i] * lambda[r2]) / max(lt, tiny<S>());
      const S dn_diag = select(lt >= S(0.999) * mu * lambda[rn], ann[i] + max(feed, S(0)), ann[i]);
      const S ln = select(on, max(S(0), lambda[rn] - (wn - target[s]) / dn_diag), S(0));
      const S dn = ln - lambda[rn];
      lambda[rn] = ln;
      // tangent block: the exact minimizer of the slot's quadratic over the disc |lambda_t| <= mu lambda_n
      S w1, w2;
      row_velocity2(live, nrow, A, b, lambda, r1, w1, w2);
      S l1 = lambda[r1], l2 = lambda[r2];
      disc_update(disc[i], w1, w2, mu * ln, l1, l2);
      l1 = select(on, l1, S(0));
      l2 = select(on, l2, S(0));
      const S d1 = l1 - lambda[r1], d2 = l2 - lambda[r2];
      lambda[r1] = l1;
      lambda[r2] = l2;
      change2 = change2 + dn * dn + d1 * d1 + d2 * d2;
    }
  }
  return sqrt(change2);
}

template <class S>
[[gnu::flatten]] void solve_contacts(const Model& m, const ContactSolverParams& sp, const S& dt, const Params<S>& p, State<S>& s,
                    StepWorkspace<S>& ws) {
  const int nv = m.nv, nslot = ws.nslot, nrow = ws.nrow;
  const Contact<S>* c = ws.contacts.data();
  // rows and the Delassus matrix
  contact_jacobian(m, ws.dyn.kin, c, nslot, ws.t1.data(), ws.t2.data(), ws.J.data());
  delassus(m, ws.dyn, ws.M.data(), c, nslot, ws.J.data(), ws.MinvJt.data(), ws.A.data());
  // b = J v* (rows of empty slots are never read)
  for (int r = 0; r < nrow; ++r) {
    if (!any_body(c[r / 3].body)) continue;
    S a = S(0);
    for (int i = 0; i < nv; ++i) a = a + ws.J[r * nv + i] * ws.vstar[i];
    ws.b[r] = a;
  }
  const S inv_dt = S(1) / dt, erp(sp.erp), slop(sp.slop);
  for (int k = 0; k < nslot; ++k) {
    // normal target: Baumgarte bias beyond the slop, or the speculative gap
    const S d = c[k].depth;
    const S push = erp * max(d - slop, S(0)) * inv_dt;
    ws.target[k] = select(c[k].active, select(d >= S(0), push, d * inv_dt), S(0));
    // warm start: the stored world impulse in the new basis, clamped into the cone
    const Vec3<S> P{s.impulse[3 * k], s.impulse[3 * k + 1], s.impulse[3 * k + 2]};
    const S ln = select(c[k].active, max(dot(P, c[k].n), S(0)), S(0));
    S l1 = dot(P, ws.t1[k]), l2 = dot(P, ws.t2[k]);
    const S scale = min(S(1), p.mu * ln / max(sqrt(l1 * l1 + l2 * l2), tiny<S>()));
    ws.lambda[3 * k] = ln;
    ws.lambda[3 * k + 1] = select(c[k].active, l1 * scale, S(0));
    ws.lambda[3 * k + 2] = select(c[k].active, l2 * scale, S(0));
  }
  ws.residual = pgs(c, nslot, ws.A.data(), ws.b.data(), ws.target.data(), p.mu, sp.iterations, ws.lambda.data());
  // v+ = v* + M^-1 J^T lambda
  for (int i = 0; i < nv; ++i) s.v[i] = ws.vstar[i];
  for (int r = 0; r < nrow; ++r) {
    const BodyId<S>& body = c[r / 3].body;
    if (!any_body(body)) continue;
    const S l = ws.lambda[r];
    const S* y = ws.MinvJt.data() + r * nv;
    if (all_body(body))
      for (int i = 0; i < nv; ++i) s.v[i] = s.v[i] + l * y[i];
    else  // lanes without a body in the slot: untouched (as the scalar path's skipped slot)
      for (int i = 0; i < nv; ++i) s.v[i] = select(has_body(body), s.v[i] + l * y[i], s.v[i]);
  }
  // impulses (world) for the next warm start; forces = impulse / dt per slot and per body
  for (int b = 0; b < m.nbody; ++b) ws.body_force[b] = zero3<S>();
  for (int k = 0; k < nslot; ++k) {
    const S ln = ws.lambda[3 * k], l1 = ws.lambda[3 * k + 1], l2 = ws.lambda[3 * k + 2];
    const Vec3<S> P = ln * c[k].n + l1 * ws.t1[k] + l2 * ws.t2[k];
    s.impulse[3 * k] = P.x, s.impulse[3 * k + 1] = P.y, s.impulse[3 * k + 2] = P.z;
    ws.slot_force[k] = inv_dt * P;
    ws.normal_force[k] = inv_dt * ln;
    for_each_body(c[k].body, [&](int b, const Mask<S>& lanes) {
      Vec3<S>& f = ws.body_force[b];
      f = all_of(lanes) ? f + ws.slot_force[k] : select3<S>(lanes, f + ws.slot_force[k], f);
    });
  }
}

template void tangent_basis<double>(const Vec3<double>&, Vec3<double>&, Vec3<double>&);
template void tangent_basis<float>(const Vec3<float>&, Vec3<float>&, Vec3<float>&);
template void contact_jacobian<double>(const Model&, const Kinematics<double>&, const Contact<double>*, int,
                                       Vec3<double>*, Vec3<double>*, double*);
template void contact_jacobian<float>(const Model&, const Kinematics<float>&, const Contact<float>*, int,
                                      Vec3<float>*, Vec3<float>*, float*);
template void delassus<double>(const Model&, const Workspace<double>&, const double*, const Contact<double>*,
                               int, const double*, double*, double*);
template void delassus<float>(const Model&, const Workspace<float>&, const float*, const Contact<float>*, int,
                              const float*, float*, float*);
template double pgs<double>(const Contact<double>*, int, const double*, const double*, const double*,
                            const double&, int, double*);
template float pgs<float>(const Contact<float>*, int, const float*, const float*, const float*, const float&,
                          int, float*);
template void solve_contacts<double>(const Model&, const ContactSolverParams&, const double&,
                                     const Params<double>&, State<double>&, StepWorkspace<double>&);
template void solve_contacts<float>(const Model&, const ContactSolverParams&, const float&, const Params<float>&,
                                    State<float>&, StepWorkspace<float>&);

template void tangent_basis<Lane>(const Vec3<Lane>&, Vec3<Lane>&, Vec3<Lane>&);
template void contact_jacobian<Lane>(const Model&, const Kinematics<Lane>&, const Contact<Lane>*, int, Vec3<Lane>*, Vec3<Lane>*, Lane*);
template void delassus<Lane>(const Model&, const Workspace<Lane>&, const Lane*, const Contact<Lane>*, int, const Lane*, Lane*, Lane*);
template Lane pgs<Lane>(const Contact<Lane>*, int, const Lane*, const Lane*, const Lane*, const Lane&, int, Lane*);
template void solve_contacts<Lane>(const Model&, const ContactSolverParams&, const Lane&, const Params<Lane>&, State<Lane>&, StepWorkspace<Lane>&);

}  // namespace sim
