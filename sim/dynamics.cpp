#include "sim/dynamics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sim/lane.h"

namespace sim {

std::vector<int> dof_parents(const Model& m) {
  std::vector<int> lambda(m.nv);
  // the free joint's six dofs form a chain
  for (int d = 0; d < 6; ++d) lambda[d] = d - 1;
  // body i >= 1 owns dof 5 + i; the base's last dof is 5, so the parent dof is 5 + parent body
  for (int i = 1; i < m.nbody; ++i) lambda[5 + i] = 5 + m.body_parent[i];
  return lambda;
}

template <class S>
Workspace<S>::Workspace(const Model& m)
    : kin(m),
      dof_parent(dof_parents(m)),
      a(m.nbody),
      c(m.nbody),
      f(m.nbody),
      pA(m.nbody),
      U(m.nbody),
      Ic(m.nbody),
      IA(m.nbody),
      D(m.nbody),
      u(m.nbody),
      qacc(m.nv) {
#ifdef HERD_NAN_POISON
  // scratch starts as NaN so that a read before a write shows (debug aid)
  const S nan = S(std::numeric_limits<float>::quiet_NaN());
  const Motion<S> mn{{nan, nan, nan}, {nan, nan, nan}};
  const Force<S> fn{{nan, nan, nan}, {nan, nan, nan}};
  for (int i = 0; i < m.nbody; ++i) {
    a[i] = c[i] = mn;
    f[i] = pA[i] = U[i] = fn;
    D[i] = u[i] = nan;
  }
  for (S& x : qacc) x = nan;
#endif
}

template <class S>
void rnea(const Model& m, Workspace<S>& ws, const S* q, const S* v, const S* qacc, S* tau) {
  Kinematics<S>& k = ws.kin;
  forward_kinematics(m, k, q, v);
  const Mat3<S>& R = k.X_parent[0].R;
  const Motion<S>& v0 = k.v[0];
  // base body-frame acceleration a_B = (qacc_ang, R^T qacc_lin - omega x v_B), offset by -a_g
  // (gravity as a fictitious base acceleration, Featherstone 2008, sec. 5.3)
  Motion<S> a0{Vec3<S>{qacc[3], qacc[4], qacc[5]},
               mul_t(R, Vec3<S>{qacc[0], qacc[1], qacc[2]}) - cross(v0.ang, v0.lin)};
  a0.lin -= mul_t(R, k.tree.gravity);
  ws.a[0] = a0;
  ws.f[0] = k.tree.inertia[0] * a0 + crf(v0, k.tree.inertia[0] * v0);
  // forward pass: a_i = X_i^-1 a_parent + S_i qdd_i + v_i x S_i qd_i; f_i = I_i a_i + v_i x* I_i v_i
  for (int i = 1; i < m.nbody; ++i) {
    Motion<S> s = motion_subspace(k.tree.type[i], k.tree.axis[i]);
    const Inertia<S>& I = k.tree.inertia[i];
    ws.a[i] = motion_to_child(k.X_parent[i], ws.a[m.body_parent[i]]) + qacc[5 + i] * s +
              crm(k.v[i], v[5 + i] * s);
    ws.f[i] = I * ws.a[i] + crf(k.v[i], I * k.v[i]);
  }
  // backward pass: tau_i = S_i^T f_i; f_parent += X_i^* f_i
  for (int i = m.nbody - 1; i >= 1; --i) {
    tau[5 + i] = dot(motion_subspace(k.tree.type[i], k.tree.axis[i]), ws.f[i]);
    int p = m.body_parent[i];
    ws.f[p] = ws.f[p] + force_to_parent(k.X_parent[i], ws.f[i]);
  }
  // base wrench to v's coordinates: tau_lin = R f_B, tau_ang = n_B
  Vec3<S> fl = R * ws.f[0].lin;
  tau[0] = fl.x, tau[1] = fl.y, tau[2] = fl.z;
  tau[3] = ws.f[0].ang.x, tau[4] = ws.f[0].ang.y, tau[5] = ws.f[0].ang.z;
}

template <class S>
void crba(const Model& m, Workspace<S>& ws, const S* q, S* M) {
  Kinematics<S>& k = ws.kin;
  forward_kinematics(m, k, q);
  const int nv = m.nv;
  for (int i = 0; i < nv * nv; ++i) M[i] = S(0);
  // composite inertias: Ic_parent += X_i^* Ic_i X_i^-1 (Featherstone 2008, Table 6.2)
  for (int i = 0; i < m.nbody; ++i) ws.Ic[i] = k.tree.inertia[i];
  for (int i = m.nbody - 1; i >= 1; --i) {
    int p = m.body_parent[i];
    ws.Ic[p] = ws.Ic[p] + inertia_to_parent(k.X_parent[i], ws.Ic[i]);
  }
  const Mat3<S>& R = k.X_parent[0].R;
  // joint columns: F = Ic_i S_i carried up the tree, H_ji = S_j^T F
  for (int i = m.nbody - 1; i >= 1; --i) {
    const int di = 5 + i;
    Force<S> F = ws.Ic[i] * motion_subspace(k.tree.type[i], k.tree.axis[i]);
    M[di * nv + di] = dot(motion_subspace(k.tree.type[i], k.tree.axis[i]), F);
    int j = i;
    while (m.body_parent[j] != 0) {
      F = force_to_parent(k.X_parent[j], F);
      j = m.body_parent[j];
      S h = dot(motion_subspace(k.tree.type[j], k.tree.axis[j]), F);
      M[(5 + j) * nv + di] = h;
      M[di * nv + 5 + j] = h;
    }
    // the base rows: M_nu[base, i] = F in base coordinates; v's linear rows take R F.lin
    F = force_to_parent(k.X_parent[j], F);
    Vec3<S> fl = R * F.lin;
    const S col[6] = {fl.x, fl.y, fl.z, F.ang.x, F.ang.y, F.ang.z};
    for (int r = 0; r < 6; ++r) {
      M[r * nv + di] = col[r];
      M[di * nv + r] = col[r];
    }
  }
  // the base block: T^T [Io, [h]x; [h]x^T, m 1] T = [m 1, -R [h]x; [h]x R^T, Io] in (lin, ang) order
  const Inertia<S>& I0 = ws.Ic[0];
  Mat3<S> rh = S(-1) * (R * skew(I0.h));
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      M[r * nv + c] = r == c ? I0.m : S(0);
      M[r * nv + 3 + c] = rh(r, c);
      M[(3 + c) * nv + r] = rh(r, c);
      M[(3 + r) * nv + 3 + c] = I0.Io(r, c);
    }
}

template <class S>
void ltdl_factor(const Model& m, const Workspace<S>& ws, S* M) {
  const int nv = m.nv;
  const std::vector<int>& lambda = ws.dof_parent;
  // H = L^T D L, visiting only the ancestors of each dof (Featherstone 2008, sec. 6.5)
  for (int k = nv - 1; k >= 0; --k) {
    S inv = S(1) / M[k * nv + k];
    for (int i = lambda[k]; i != -1; i = lambda[i]) {
      S a = M[k * nv + i] * inv;
      for (int j = i; j != -1; j = lambda[j]) M[i * nv + j] = M[i * nv + j] - M[k * nv + j] * a;
      M[k * nv + i] = a;
    }
  }
}

template <class S>
void ltdl_solve(const Model& m, const Workspace<S>& ws, const S* LD, S* b) {
  const int nv = m.nv;
  const std::vector<int>& lambda = ws.dof_parent;
  // x = L^-1 D^-1 L^-T b (Featherstone 2008, sec. 6.5)
  for (int i = nv - 1; i >= 0; --i)
    for (int j = lambda[i]; j != -1; j = lambda[j]) b[j] = b[j] - LD[i * nv + j] * b[i];
  for (int i = 0; i < nv; ++i) b[i] = b[i] / LD[i * nv + i];
  for (int i = 0; i < nv; ++i)
    for (int j = lambda[i]; j != -1; j = lambda[j]) b[i] = b[i] - LD[i * nv + j] * b[j];
}

template <class S>
void aba(const Model& m, Workspace<S>& ws, const S* q, const S* v, const S* tau, S* qacc) {
  Kinematics<S>& k = ws.kin;
  forward_kinematics(m, k, q, v);
  const Mat3<S>& R = k.X_parent[0].R;
  // first pass: c_i = v_i x S_i qd_i, I^A_i = I_i, p^A_i = v_i x* I_i v_i
  for (int i = 0; i < m.nbody; ++i) {
    const Inertia<S>& I = k.tree.inertia[i];
    ws.IA[i] = to_spatial_mat(I);
    ws.pA[i] = crf(k.v[i], I * k.v[i]);
  }
  for (int i = 1; i < m.nbody; ++i)
    ws.c[i] = crm(k.v[i], v[5 + i] * motion_subspace(k.tree.type[i], k.tree.axis[i]));
  // second pass (Featherstone 2008, Table 7.1): U = I^A S, D = S^T U, u = tau - S^T p^A,
  // I^a = I^A - U U^T / D, p^a = p^A + I^a c + U u / D, accumulated into the parent
  for (int i = m.nbody - 1; i >= 1; --i) {
    Motion<S> s = motion_subspace(k.tree.type[i], k.tree.axis[i]);
    ws.U[i] = ws.IA[i] * s;
    ws.D[i] = dot(s, ws.U[i]);
    ws.u[i] = tau[5 + i] - dot(s, ws.pA[i]);
    S inv_d = S(1) / ws.D[i];
    SpatialMat<S> Ia = minus_outer(ws.IA[i], ws.U[i], inv_d);
    Force<S> pa = ws.pA[i] + Ia * ws.c[i] + (ws.u[i] * inv_d) * ws.U[i];
    int p = m.body_parent[i];
    ws.IA[p] = ws.IA[p] + spatial_mat_to_parent(k.X_parent[i], Ia);
    ws.pA[p] = ws.pA[p] + force_to_parent(k.X_parent[i], pa);
  }
  // the floating base: I^A_0 a'_0 = tau_nu - p^A_0, with a'_0 = a_0 - a_g (Featherstone 2008, ch. 9)
  Force<S> tau0{Vec3<S>{tau[3], tau[4], tau[5]}, mul_t(R, Vec3<S>{tau[0], tau[1], tau[2]})};
  ws.a[0] = solve_spd(ws.IA[0], tau0 - ws.pA[0]);
  // third pass: a_i = X_i^-1 a_parent + c_i, qdd_i = (u_i - U_i^T a_i) / D_i, a_i += S_i qdd_i
  for (int i = 1; i < m.nbody; ++i) {
    Motion<S> s = motion_subspace(k.tree.type[i], k.tree.axis[i]);
    Motion<S> ai = motion_to_child(k.X_parent[i], ws.a[m.body_parent[i]]) + ws.c[i];
    S qdd = (ws.u[i] - dot(ai, ws.U[i])) / ws.D[i];
    ws.a[i] = ai + qdd * s;
    qacc[5 + i] = qdd;
  }
  // back to v's coordinates: a_0 = a'_0 + a_g; qacc_lin = R (a_0.lin + omega x v_B), qacc_ang = a_0.ang
  const Motion<S>& v0 = k.v[0];
  Vec3<S> lin = R * (ws.a[0].lin + mul_t(R, k.tree.gravity) + cross(v0.ang, v0.lin));
  qacc[0] = lin.x, qacc[1] = lin.y, qacc[2] = lin.z;
  qacc[3] = ws.a[0].ang.x, qacc[4] = ws.a[0].ang.y, qacc[5] = ws.a[0].ang.z;
}

template <class S>
Energy<S> energy(const Model& m, Workspace<S>& ws, const S* q, const S* v) {
  Kinematics<S>& k = ws.kin;
  forward_kinematics(m, k, q, v);
  S kin = S(0);
  Vec3<S> moment = zero3<S>();  // sum_i m_i com_i (world)
  for (int i = 0; i < m.nbody; ++i) {
    const Inertia<S>& I = k.tree.inertia[i];
    kin = kin + S(0.5) * dot(k.v[i], I * k.v[i]);
    moment += I.m * k.X_world[i].p + k.X_world[i].R * I.h;
  }
  return {kin, S(0) - dot(k.tree.gravity, moment)};
}

namespace {

// size, finiteness and a usable quaternion
void check_q(const Model& m, std::span<const double> q) {
  check_input(q, m.nq, "q");
  double n2 = q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6];
  if (!(n2 > 1e-20)) throw std::invalid_argument("q[3:7]: the base quaternion has zero norm");
}

void check_state(const Model& m, std::span<const double> q, std::span<const double> v) {
  check_q(m, q);
  check_input(v, m.nv, "v");
}

}  // namespace

std::vector<double> forward_dynamics(const Model& m, std::span<const double> q, std::span<const double> v,
                                     std::span<const double> tau) {
  check_state(m, q, v);
  check_input(tau, m.nv, "tau");
  Workspace<double> ws(m);
  std::vector<double> qacc(m.nv);
  aba(m, ws, q.data(), v.data(), tau.data(), qacc.data());
  return qacc;
}

std::vector<double> inverse_dynamics(const Model& m, std::span<const double> q, std::span<const double> v,
                                     std::span<const double> qacc) {
  check_state(m, q, v);
  check_input(qacc, m.nv, "qacc");
  Workspace<double> ws(m);
  std::vector<double> tau(m.nv);
  rnea(m, ws, q.data(), v.data(), qacc.data(), tau.data());
  return tau;
}

std::vector<double> mass_matrix(const Model& m, std::span<const double> q) {
  check_q(m, q);
  Workspace<double> ws(m);
  std::vector<double> M(static_cast<size_t>(m.nv) * m.nv);
  crba(m, ws, q.data(), M.data());
  return M;
}

std::vector<double> bias_forces(const Model& m, std::span<const double> q, std::span<const double> v) {
  return inverse_dynamics(m, q, v, std::vector<double>(m.nv, 0.0));
}

Energy<double> energy(const Model& m, std::span<const double> q, std::span<const double> v) {
  check_state(m, q, v);
  Workspace<double> ws(m);
  return energy(m, ws, q.data(), v.data());
}

template struct Workspace<double>;
template struct Workspace<float>;
template void rnea<double>(const Model&, Workspace<double>&, const double*, const double*, const double*, double*);
template void rnea<float>(const Model&, Workspace<float>&, const float*, const float*, const float*, float*);
template void crba<double>(const Model&, Workspace<double>&, const double*, double*);
template void crba<float>(const Model&, Workspace<float>&, const float*, float*);
template void ltdl_factor<double>(const Model&, const Workspace<double>&, double*);
template void ltdl_factor<float>(const Model&, const Workspace<float>&, float*);
template void ltdl_solve<double>(const Model&, const Workspace<double>&, const double*, double*);
template void ltdl_solve<float>(const Model&, const Workspace<float>&, const float*, float*);
template void aba<double>(const Model&, Workspace<double>&, const double*, const double*, const double*, double*);
template void aba<float>(const Model&, Workspace<float>&, const float*, const float*, const float*, float*);
template Energy<double> energy<double>(const Model&, Workspace<double>&, const double*, const double*);
template Energy<float> energy<float>(const Model&, Workspace<float>&, const float*, const float*);

template struct Workspace<Lane>;
template void rnea<Lane>(const Model&, Workspace<Lane>&, const Lane*, const Lane*, const Lane*, Lane*);
template void crba<Lane>(const Model&, Workspace<Lane>&, const Lane*, Lane*);
template void ltdl_factor<Lane>(const Model&, const Workspace<Lane>&, Lane*);
template void ltdl_solve<Lane>(const Model&, const Workspace<Lane>&, const Lane*, Lane*);
template void aba<Lane>(const Model&, Workspace<Lane>&, const Lane*, const Lane*, const Lane*, Lane*);
template Energy<Lane> energy<Lane>(const Model&, Workspace<Lane>&, const Lane*, const Lane*);

}  // namespace sim
