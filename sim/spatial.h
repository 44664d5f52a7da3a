// Herd's small spatial types over a scalar S (double, float, later a lane type); no Eigen here.
// Notation of Featherstone, "Rigid Body Dynamics Algorithms" (2008), ch. 2: a motion vector is
// (angular; linear) = (omega; v_O), a force vector is (moment; force) = (n_O; f), both taken at the
// origin O of the frame whose coordinates they use.
#pragma once
#include "sim/scalar.h"

namespace sim {

template <class S>
struct Vec3 {
  S x, y, z;
};

template <class S>
inline Vec3<S> operator+(const Vec3<S>& a, const Vec3<S>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class S>
inline Vec3<S> operator-(const Vec3<S>& a, const Vec3<S>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class S>
inline Vec3<S> operator-(const Vec3<S>& a) { return {-a.x, -a.y, -a.z}; }
template <class S>
inline Vec3<S> operator*(const S& s, const Vec3<S>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class S>
inline Vec3<S>& operator+=(Vec3<S>& a, const Vec3<S>& b) { a = a + b; return a; }
template <class S>
inline Vec3<S>& operator-=(Vec3<S>& a, const Vec3<S>& b) { a = a - b; return a; }
template <class S>
inline S dot(const Vec3<S>& a, const Vec3<S>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class S>
inline Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class S>
inline Vec3<S> zero3() { return {S(0), S(0), S(0)}; }

// 3x3 matrix, row-major: m[3*r + c]
template <class S>
struct Mat3 {
  S m[9];
  S& operator()(int r, int c) { return m[3 * r + c]; }
  const S& operator()(int r, int c) const { return m[3 * r + c]; }
};

template <class S>
inline Mat3<S> identity3() { return {{S(1), S(0), S(0), S(0), S(1), S(0), S(0), S(0), S(1)}}; }
template <class S>
inline Mat3<S> zeros3() { return {{S(0), S(0), S(0), S(0), S(0), S(0), S(0), S(0), S(0)}}; }
template <class S>
inline Vec3<S> operator*(const Mat3<S>& a, const Vec3<S>& v) {
  return {a.m[0] * v.x + a.m[1] * v.y + a.m[2] * v.z, a.m[3] * v.x + a.m[4] * v.y + a.m[5] * v.z,
          a.m[6] * v.x + a.m[7] * v.y + a.m[8] * v.z};
}
// a^T v
template <class S>
inline Vec3<S> mul_t(const Mat3<S>& a, const Vec3<S>& v) {
  return {a.m[0] * v.x + a.m[3] * v.y + a.m[6] * v.z, a.m[1] * v.x + a.m[4] * v.y + a.m[7] * v.z,
          a.m[2] * v.x + a.m[5] * v.y + a.m[8] * v.z};
}
template <class S>
inline Mat3<S> operator*(const Mat3<S>& a, const Mat3<S>& b) {
  Mat3<S> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = a(i, 0) * b(0, j) + a(i, 1) * b(1, j) + a(i, 2) * b(2, j);
  return r;
}
template <class S>
inline Mat3<S> operator+(const Mat3<S>& a, const Mat3<S>& b) {
  Mat3<S> r;
  for (int i = 0; i < 9; ++i) r.m[i] = a.m[i] + b.m[i];
  return r;
}
template <class S>
inline Mat3<S> operator-(const Mat3<S>& a, const Mat3<S>& b) {
  Mat3<S> r;
  for (int i = 0; i < 9; ++i) r.m[i] = a.m[i] - b.m[i];
  return r;
}
template <class S>
inline Mat3<S> operator*(const S& s, const Mat3<S>& a) {
  Mat3<S> r;
  for (int i = 0; i < 9; ++i) r.m[i] = s * a.m[i];
  return r;
}
template <class S>
inline Mat3<S> transpose(const Mat3<S>& a) {
  return {{a.m[0], a.m[3], a.m[6], a.m[1], a.m[4], a.m[7], a.m[2], a.m[5], a.m[8]}};
}
// [a]x, the cross-product matrix: [a]x b = a x b
template <class S>
inline Mat3<S> skew(const Vec3<S>& a) {
  return {{S(0), -a.z, a.y, a.z, S(0), -a.x, -a.y, a.x, S(0)}};
}
// a b^T
template <class S>
inline Mat3<S> outer(const Vec3<S>& a, const Vec3<S>& b) {
  return {{a.x * b.x, a.x * b.y, a.x * b.z, a.y * b.x, a.y * b.y, a.y * b.z, a.z * b.x, a.z * b.y, a.z * b.z}};
}
// R A R^T (rotation of a tensor into the frame R maps to)
template <class S>
inline Mat3<S> rotate_tensor(const Mat3<S>& r, const Mat3<S>& a) { return r * a * transpose(r); }

// unit quaternion w x y z (Hamilton product, MuJoCo's convention)
template <class S>
struct Quat {
  S w, x, y, z;
};

template <class S>
inline Quat<S> operator*(const Quat<S>& a, const Quat<S>& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
template <class S>
inline Quat<S> normalized(const Quat<S>& q) {
  S inv = S(1) / sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w * inv, q.x * inv, q.y * inv, q.z * inv};
}
// rotation matrix of a unit quaternion (maps body coordinates to world coordinates)
template <class S>
inline Mat3<S> quat_to_mat(const Quat<S>& q) {
  S ww = q.w * q.w, xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  S wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z, xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  return {{ww + xx - yy - zz, S(2) * (xy - wz), S(2) * (xz + wy), S(2) * (xy + wz), ww - xx + yy - zz,
           S(2) * (yz - wx), S(2) * (xz - wy), S(2) * (yz + wx), ww - xx - yy + zz}};
}
// rotation by angle |w| dt about w / |w|: exp of the body angular velocity (MuJoCo mju_quatIntegrate)
template <class S>
inline Quat<S> quat_exp(const Vec3<S>& w, const S& dt) {
  S n = sqrt(dot(w, w));
  Mask<S> moving = n > tiny<S>();
  S half = S(0.5) * n * dt;
  S s, c;
  sin_cos(half, s, c);
  // sin(|w| dt / 2) / |w|, with its limit dt / 2 at rest
  S k = select(moving, s / max(n, tiny<S>()), S(0.5) * dt);
  return {c, k * w.x, k * w.y, k * w.z};
}
// rotation by angle about a unit axis
template <class S>
inline Mat3<S> axis_angle(const Vec3<S>& a, const S& angle) {
  S s, c;
  sin_cos(angle, s, c);
  S t = S(1) - c;
  return {{c + t * a.x * a.x, t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y,
           t * a.x * a.y + s * a.z, c + t * a.y * a.y, t * a.y * a.z - s * a.x,
           t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, c + t * a.z * a.z}};
}

// pose of frame B in frame A (Drake's X_AB): x_A = R x_B + p; R = rotation A <- B, p = origin of B in A
template <class S>
struct Pose {
  Mat3<S> R;
  Vec3<S> p;
};

// X_AC = X_AB * X_BC
template <class S>
inline Pose<S> operator*(const Pose<S>& ab, const Pose<S>& bc) {
  return {ab.R * bc.R, ab.R * bc.p + ab.p};
}
template <class S>
inline Vec3<S> transform_point(const Pose<S>& x, const Vec3<S>& p) { return x.R * p + x.p; }

// motion vector (omega; v_O)
template <class S>
struct Motion {
  Vec3<S> ang, lin;
};
// force vector (n_O; f)
template <class S>
struct Force {
  Vec3<S> ang, lin;
};

template <class S>
inline Motion<S> operator+(const Motion<S>& a, const Motion<S>& b) { return {a.ang + b.ang, a.lin + b.lin}; }
template <class S>
inline Motion<S> operator-(const Motion<S>& a, const Motion<S>& b) { return {a.ang - b.ang, a.lin - b.lin}; }
template <class S>
inline Motion<S> operator*(const S& s, const Motion<S>& a) { return {s * a.ang, s * a.lin}; }
template <class S>
inline Force<S> operator+(const Force<S>& a, const Force<S>& b) { return {a.ang + b.ang, a.lin + b.lin}; }
template <class S>
inline Force<S> operator-(const Force<S>& a, const Force<S>& b) { return {a.ang - b.ang, a.lin - b.lin}; }
template <class S>
inline Force<S> operator*(const S& s, const Force<S>& a) { return {s * a.ang, s * a.lin}; }
// the power pairing m . f (scalar product of motion and force)
template <class S>
inline S dot(const Motion<S>& m, const Force<S>& f) { return dot(m.ang, f.ang) + dot(m.lin, f.lin); }
template <class S>
inline Motion<S> zero_motion() { return {zero3<S>(), zero3<S>()}; }
template <class S>
inline Force<S> zero_force() { return {zero3<S>(), zero3<S>()}; }

// v x m, the motion cross product crm(v) m (Featherstone 2008, sec. 2.9)
template <class S>
inline Motion<S> crm(const Motion<S>& v, const Motion<S>& m) {
  return {cross(v.ang, m.ang), cross(v.ang, m.lin) + cross(v.lin, m.ang)};
}
// v x* f, the force cross product crf(v) f = -crm(v)^T f (Featherstone 2008, sec. 2.9)
template <class S>
inline Force<S> crf(const Motion<S>& v, const Force<S>& f) {
  return {cross(v.ang, f.ang) + cross(v.lin, f.lin), cross(v.ang, f.lin)};
}

// Plucker transforms by the pose X_AB (Featherstone 2008, sec. 2.8: E = R^T, r = p):
// motion in B coordinates -> A coordinates: omega_A = R omega_B, v_A = R v_B + p x (R omega_B)
template <class S>
inline Motion<S> motion_to_parent(const Pose<S>& x, const Motion<S>& m) {
  Vec3<S> w = x.R * m.ang;
  return {w, x.R * m.lin + cross(x.p, w)};
}
// motion in A coordinates -> B coordinates: omega_B = R^T omega_A, v_B = R^T (v_A - p x omega_A)
template <class S>
inline Motion<S> motion_to_child(const Pose<S>& x, const Motion<S>& m) {
  return {mul_t(x.R, m.ang), mul_t(x.R, m.lin - cross(x.p, m.ang))};
}
// force in B coordinates -> A coordinates: f_A = R f_B, n_A = R n_B + p x f_A
template <class S>
inline Force<S> force_to_parent(const Pose<S>& x, const Force<S>& f) {
  Vec3<S> l = x.R * f.lin;
  return {x.R * f.ang + cross(x.p, l), l};
}
// force in A coordinates -> B coordinates: f_B = R^T f_A, n_B = R^T (n_A - p x f_A)
template <class S>
inline Force<S> force_to_child(const Pose<S>& x, const Force<S>& f) {
  return {mul_t(x.R, f.ang - cross(x.p, f.lin)), mul_t(x.R, f.lin)};
}

// rigid-body spatial inertia about the frame origin (Featherstone 2008, sec. 2.13):
// I = [Io, [h]x; [h]x^T, m 1] with h = m c (first moment) and Io = Ic + m [c]x [c]x^T
template <class S>
struct Inertia {
  S m;
  Vec3<S> h;
  Mat3<S> Io;
};

// from mass, centre of mass and rotational inertia about the centre of mass (all in the frame)
template <class S>
inline Inertia<S> inertia_from_com(const S& m, const Vec3<S>& c, const Mat3<S>& ic) {
  // [c]x [c]x^T = |c|^2 1 - c c^T
  Mat3<S> shift = dot(c, c) * identity3<S>() - outer(c, c);
  return {m, m * c, ic + m * shift};
}
template <class S>
inline Inertia<S> operator+(const Inertia<S>& a, const Inertia<S>& b) { return {a.m + b.m, a.h + b.h, a.Io + b.Io}; }
// I v = (Io omega + h x v, m v - h x omega)
template <class S>
inline Force<S> operator*(const Inertia<S>& I, const Motion<S>& v) {
  return {I.Io * v.ang + cross(I.h, v.lin), I.m * v.lin - cross(I.h, v.ang)};
}
// X_AB^* I_B X_AB^-1: a rigid inertia in B coordinates expressed in A (Featherstone 2008, sec. 2.13,
// the parallel-axis theorem)
// m' = m, h' = R h + m p, Io' = R Io R^T + (m |p|^2 + 2 p.h') 1 - m p p^T - p h'^T - h' p^T with h' = R h
template <class S>
inline Inertia<S> inertia_to_parent(const Pose<S>& x, const Inertia<S>& I) {
  Vec3<S> rh = x.R * I.h;
  Mat3<S> io = rotate_tensor(x.R, I.Io);
  S d = I.m * dot(x.p, x.p) + S(2) * dot(x.p, rh);
  io = io + d * identity3<S>() - I.m * outer(x.p, x.p) - outer(x.p, rh) - outer(rh, x.p);
  return {I.m, rh + I.m * x.p, io};
}

// symmetric 6x6 spatial matrix [A B; B^T C] mapping motions to forces: the articulated-body
// inertia of ABA (Featherstone 2008, sec. 7.2), which is not of rigid-body form
template <class S>
struct SpatialMat {
  Mat3<S> A, B, C;  // A, C symmetric
};

template <class S>
inline SpatialMat<S> to_spatial_mat(const Inertia<S>& I) {
  return {I.Io, skew(I.h), I.m * identity3<S>()};
}
template <class S>
inline Force<S> operator*(const SpatialMat<S>& I, const Motion<S>& v) {
  return {I.A * v.ang + I.B * v.lin, mul_t(I.B, v.ang) + I.C * v.lin};
}
template <class S>
inline SpatialMat<S> operator+(const SpatialMat<S>& a, const SpatialMat<S>& b) {
  return {a.A + b.A, a.B + b.B, a.C + b.C};
}
// I - u u^T / d for a force u = I S (the rank-1 update of Featherstone 2008, Table 7.1)
template <class S>
inline SpatialMat<S> minus_outer(const SpatialMat<S>& I, const Force<S>& u, const S& inv_d) {
  Vec3<S> sa = inv_d * u.ang;
  Vec3<S> sl = inv_d * u.lin;
  return {I.A - outer(u.ang, sa), I.B - outer(u.ang, sl), I.C - outer(u.lin, sl)};
}
// X_AB^* I_B X_AB^-1 for a general symmetric spatial matrix: rotate each block (R . R^T), then
// shift by P = [p]x: A' = A - B P + P B^T - P C P, B' = B + P C, C' = C
template <class S>
inline SpatialMat<S> spatial_mat_to_parent(const Pose<S>& x, const SpatialMat<S>& I) {
  Mat3<S> a = rotate_tensor(x.R, I.A), b = rotate_tensor(x.R, I.B), c = rotate_tensor(x.R, I.C);
  Mat3<S> P = skew(x.p);
  Mat3<S> pc = P * c;
  Mat3<S> pbt = P * transpose(b);
  return {a + pbt + transpose(pbt) - pc * P, b + pc, c};
}

// solve I x = f for a symmetric positive definite spatial matrix (Cholesky of the 6x6, no pivoting)
template <class S>
inline Motion<S> solve_spd(const SpatialMat<S>& I, const Force<S>& f) {
  // the full 6x6 in (ang, lin) order, lower triangle used
  S a[6][6];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      a[r][c] = I.A(r, c);
      a[r][c + 3] = I.B(r, c);
      a[r + 3][c] = I.B(c, r);
      a[r + 3][c + 3] = I.C(r, c);
    }
  S L[6][6];
  for (int j = 0; j < 6; ++j) {
    S d = a[j][j];
    for (int k = 0; k < j; ++k) d = d - L[j][k] * L[j][k];
    L[j][j] = sqrt(d);
    S inv = S(1) / L[j][j];
    for (int i = j + 1; i < 6; ++i) {
      S s = a[i][j];
      for (int k = 0; k < j; ++k) s = s - L[i][k] * L[j][k];
      L[i][j] = s * inv;
    }
  }
  S b[6] = {f.ang.x, f.ang.y, f.ang.z, f.lin.x, f.lin.y, f.lin.z};
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < i; ++k) b[i] = b[i] - L[i][k] * b[k];
    b[i] = b[i] / L[i][i];
  }
  for (int i = 5; i >= 0; --i) {
    for (int k = i + 1; k < 6; ++k) b[i] = b[i] - L[k][i] * b[k];
    b[i] = b[i] / L[i][i];
  }
  return {{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
}

}  // namespace sim
