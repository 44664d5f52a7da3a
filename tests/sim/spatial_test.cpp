#include "sim/spatial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>

namespace {

using namespace sim;

struct Rng {
  std::mt19937 g{42};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  double operator()() { return u(g); }
  Vec3<double> vec() { return {u(g), u(g), u(g)}; }
  Motion<double> motion() { return {vec(), vec()}; }
  Force<double> force() { return {vec(), vec()}; }
  Quat<double> quat() { return normalized(Quat<double>{u(g), u(g), u(g), u(g)}); }
  Pose<double> pose() { return {quat_to_mat(quat()), vec()}; }
  Inertia<double> inertia() {
    Mat3<double> r = quat_to_mat(quat());
    Mat3<double> d = zeros3<double>();
    d(0, 0) = 0.2 + 0.1 * u(g), d(1, 1) = 0.3 + 0.1 * u(g), d(2, 2) = 0.4 + 0.1 * u(g);
    return inertia_from_com(2.0 + u(g), vec(), rotate_tensor(r, d));
  }
};

void expect_near(const Vec3<double>& a, const Vec3<double>& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}
template <class V>
void expect_near6(const V& a, const V& b, double tol) {
  expect_near(a.ang, b.ang, tol);
  expect_near(a.lin, b.lin, tol);
}

// the scalar helpers for float and double
TEST(Scalar, Helpers) {
  EXPECT_EQ(select(true, 1.0, 2.0), 1.0);
  EXPECT_EQ(select(false, 1.0f, 2.0f), 2.0f);
  EXPECT_EQ(sim::min(1.0, -2.0), -2.0);
  EXPECT_EQ(sim::max(1.0f, -2.0f), 1.0f);
  EXPECT_EQ(sim::abs(-3.0), 3.0);
  EXPECT_EQ(sim::sqrt(9.0f), 3.0f);
  double s, c;
  sin_cos(0.3, s, c);
  EXPECT_DOUBLE_EQ(s, std::sin(0.3));
  EXPECT_DOUBLE_EQ(c, std::cos(0.3));
  static_assert(std::is_same_v<Mask<float>, bool>);
}

// crf is minus the adjoint of crm: (v x m) . f = -m . (v x* f); v x v = 0
TEST(Spatial, CrossProductDuality) {
  Rng r;
  for (int k = 0; k < 10; ++k) {
    auto v = r.motion(), m = r.motion();
    auto f = r.force();
    EXPECT_NEAR(dot(crm(v, m), f), -dot(m, crf(v, f)), 1e-14);
    expect_near6(crm(v, v), zero_motion<double>(), 1e-15);
  }
}

// transforms are inverse to each other, compose, and preserve power
TEST(Spatial, TransformsRoundTripAndPower) {
  Rng r;
  for (int k = 0; k < 10; ++k) {
    auto x = r.pose(), y = r.pose();
    auto m = r.motion();
    auto f = r.force();
    expect_near6(motion_to_child(x, motion_to_parent(x, m)), m, 1e-14);
    expect_near6(force_to_child(x, force_to_parent(x, f)), f, 1e-14);
    EXPECT_NEAR(dot(motion_to_parent(x, m), force_to_parent(x, f)), dot(m, f), 1e-13);
    expect_near6(motion_to_parent(x * y, m), motion_to_parent(x, motion_to_parent(y, m)), 1e-14);
    // the linear part is the velocity of the frame origin: a pure rotation about A's origin seen in B
    Motion<double> spin{{0, 0, 1}, {0, 0, 0}};
    Motion<double> in_b = motion_to_child(x, spin);
    expect_near(x.R * in_b.lin, cross(spin.ang, x.p), 1e-14);
  }
}

// the rigid inertia of a point mass and the inertia transform agree with transforming the momentum
TEST(Spatial, InertiaTransforms) {
  Rng r;
  // a point mass m at c: momentum of a motion is m (v + omega x c) at c
  Inertia<double> pm = inertia_from_com(2.0, Vec3<double>{0.1, -0.2, 0.3}, zeros3<double>());
  Motion<double> v{{0.3, 0.1, -0.2}, {1.0, 2.0, 3.0}};
  Force<double> h = pm * v;
  Vec3<double> c{0.1, -0.2, 0.3};
  Vec3<double> lin = 2.0 * (v.lin + cross(v.ang, c));
  expect_near(h.lin, lin, 1e-14);
  expect_near(h.ang, cross(c, lin), 1e-14);
  for (int k = 0; k < 10; ++k) {
    auto x = r.pose();
    auto I = r.inertia();
    auto mp = r.motion();
    // I_A v_A == X^* (I_B (X^-1 v_A))
    Force<double> expect = force_to_parent(x, I * motion_to_child(x, mp));
    expect_near6(inertia_to_parent(x, I) * mp, expect, 1e-13);
    expect_near6(spatial_mat_to_parent(x, to_spatial_mat(I)) * mp, expect, 1e-13);
    // a general symmetric matrix (an articulated inertia after a rank-1 update)
    Force<double> u = I * r.motion();
    SpatialMat<double> Ia = minus_outer(to_spatial_mat(I), u, 0.1);
    expect_near6(spatial_mat_to_parent(x, Ia) * mp, force_to_parent(x, Ia * motion_to_child(x, mp)), 1e-13);
    // solve_spd inverts the product
    Force<double> f = r.force();
    expect_near6(to_spatial_mat(I) * solve_spd(to_spatial_mat(I), f), f, 1e-12);
  }
}

// quaternion maps: orthonormal, homomorphic, and the exponential is the axis-angle rotation
TEST(Spatial, Quaternions) {
  Rng r;
  for (int k = 0; k < 10; ++k) {
    auto a = r.quat(), b = r.quat();
    Mat3<double> ra = quat_to_mat(a);
    Mat3<double> rrt = ra * transpose(ra);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(rrt(i, j), i == j ? 1.0 : 0.0, 1e-14);
    Mat3<double> ab = quat_to_mat(a * b), rab = ra * quat_to_mat(b);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(ab.m[i], rab.m[i], 1e-14);
    Vec3<double> w = r.vec();
    double n = std::sqrt(dot(w, w));
    Mat3<double> e = quat_to_mat(quat_exp(w, 0.7)), aa = axis_angle((1.0 / n) * w, 0.7 * n);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(e.m[i], aa.m[i], 1e-14);
  }
  // at rest the exponential is the identity (the select branch, no 0/0)
  Quat<double> id = quat_exp(zero3<double>(), 0.01);
  EXPECT_EQ(id.w, 1.0);
  EXPECT_EQ(id.x, 0.0);
  Quat<float> idf = quat_exp(zero3<float>(), 0.01f);
  EXPECT_EQ(idf.w, 1.0f);
  EXPECT_TRUE(std::isfinite(idf.x));
}

// the float instantiation of the types agrees with double
TEST(Spatial, FloatAgreesWithDouble) {
  Rng r;
  auto x = r.pose();
  auto I = r.inertia();
  auto mp = r.motion();
  Force<double> fd = inertia_to_parent(x, I) * mp;
  auto fx = [](const Pose<double>& p) {
    Pose<float> o;
    for (int i = 0; i < 9; ++i) o.R.m[i] = float(p.R.m[i]);
    o.p = {float(p.p.x), float(p.p.y), float(p.p.z)};
    return o;
  };
  auto fv = [](const Vec3<double>& v) { return Vec3<float>{float(v.x), float(v.y), float(v.z)}; };
  Inertia<float> If{float(I.m), fv(I.h), {}};
  for (int i = 0; i < 9; ++i) If.Io.m[i] = float(I.Io.m[i]);
  Force<float> ff = inertia_to_parent(fx(x), If) * Motion<float>{fv(mp.ang), fv(mp.lin)};
  auto near3 = [](const Vec3<float>& f, const Vec3<double>& d) {
    for (auto [x, y] : {std::pair{f.x, d.x}, std::pair{f.y, d.y}, std::pair{f.z, d.z}})
      EXPECT_NEAR(x, y, 1e-5 * std::max(1.0, std::fabs(y)));
  };
  near3(ff.ang, fd.ang);
  near3(ff.lin, fd.lin);
}

}  // namespace
