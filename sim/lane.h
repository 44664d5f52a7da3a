// The SIMD lane type: one lane = one env. Lane holds W floats (W = 16 with AVX-512, 8 with AVX2, 1 in
// a scalar build), so the algorithms written over S run W envs at once when S = Lane.
//
// The lane rule: lane i of every result equals the scalar float path on env i, bit for bit. It holds
// because every operation here is the same IEEE-754 single-precision operation as the scalar one:
//   + - * / sqrt          correctly rounded on both sides (vaddps ... vsqrtps vs addss ... sqrtss);
//                         the build compiles with -ffp-contract=off, so neither side fuses into FMA
//   abs floor             exact on both sides
//   min max               sim/scalar.h uses std::fmin/std::fmax: min(a, b) = (a < b || isnan(b)) ? a : b
//                         (glibc's definition; max with >). Lanes use that definition verbatim (not
//                         the simd library's min, whose NaN and signed-zero results differ);
//                         lane_test checks it against std::fmin/std::fmax on NaN and +-0 inputs
//   sin cos               per lane with the scalar std::sin/std::cos (float): the simd library's
//                         vectorized sin may differ from libm in the last bit; they are rare (the
//                         quaternion exponential, revolute joints' axis-angle)
//   conversions           Lane(double d) = float(d) in every lane, as S(d) for S = float
// Branches on values become masks: select(m, a, b) = m ? a : b lane-wise (GCC 12's simd has no
// 3-argument where: select writes through where(m, r) = a).
//
// The width comes from the build's HERD_SIMD (the top-level CMakeLists passes -mavx512f for avx512,
// -mavx2 for avx2, nothing for off), read here through the compiler's __AVX512F__ / __AVX2__.
// Saved data uses fixed_size_simd (its layout does not change with the flags of a translation unit).
#pragma once
#include <cmath>
#include <cstdint>
#include <experimental/simd>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "sim/contact.h"
#include "sim/scalar.h"

namespace sim {

namespace stdx = std::experimental;

#if defined(__AVX512F__)
inline constexpr int kLaneWidth = 16;
#elif defined(__AVX2__)
inline constexpr int kLaneWidth = 8;
#else
inline constexpr int kLaneWidth = 1;
#endif

struct LaneMask;
struct LaneInt;

// W floats, one per env
struct Lane {
  using V = stdx::fixed_size_simd<float, kLaneWidth>;
  static constexpr int width = kLaneWidth;
  V v;

  Lane() = default;
  explicit Lane(V x) : v(x) {}
  // broadcasts: as the scalar float conversions float(d), float(i)
  explicit Lane(double d) : v(static_cast<float>(d)) {}
  explicit Lane(float f) : v(f) {}
  explicit Lane(int i) : v(static_cast<float>(i)) {}

  float operator[](int i) const { return v[i]; }
  void set(int i, float x) { v[i] = x; }
  // W contiguous floats
  static Lane load(const float* p) {
    Lane r;
    r.v.copy_from(p, stdx::element_aligned);
    return r;
  }
  void store(float* p) const { v.copy_to(p, stdx::element_aligned); }

  friend Lane operator+(const Lane& a, const Lane& b) { return Lane(a.v + b.v); }
  friend Lane operator-(const Lane& a, const Lane& b) { return Lane(a.v - b.v); }
  friend Lane operator*(const Lane& a, const Lane& b) { return Lane(a.v * b.v); }
  friend Lane operator/(const Lane& a, const Lane& b) { return Lane(a.v / b.v); }
  friend Lane operator-(const Lane& a) { return Lane(-a.v); }
  Lane& operator+=(const Lane& b) { v += b.v; return *this; }
  Lane& operator-=(const Lane& b) { v -= b.v; return *this; }
  Lane& operator*=(const Lane& b) { v *= b.v; return *this; }
  Lane& operator/=(const Lane& b) { v /= b.v; return *this; }

  friend LaneMask operator<(const Lane& a, const Lane& b);
  friend LaneMask operator>(const Lane& a, const Lane& b);
  friend LaneMask operator<=(const Lane& a, const Lane& b);
  friend LaneMask operator>=(const Lane& a, const Lane& b);
  friend LaneMask operator==(const Lane& a, const Lane& b);
  friend LaneMask operator!=(const Lane& a, const Lane& b);
};

// W booleans: the comparison result of Lane
struct LaneMask {
  using M = stdx::fixed_size_simd_mask<float, kLaneWidth>;
  M m;

  LaneMask() : m(false) {}
  explicit LaneMask(M x) : m(x) {}
  explicit LaneMask(bool b) : m(b) {}

  bool operator[](int i) const { return m[i]; }
  void set(int i, bool b) { m[i] = b; }

  friend LaneMask operator&&(const LaneMask& a, const LaneMask& b) { return LaneMask(a.m && b.m); }
  friend LaneMask operator||(const LaneMask& a, const LaneMask& b) { return LaneMask(a.m || b.m); }
  friend LaneMask operator&(const LaneMask& a, const LaneMask& b) { return LaneMask(a.m && b.m); }
  friend LaneMask operator|(const LaneMask& a, const LaneMask& b) { return LaneMask(a.m || b.m); }
  friend LaneMask operator!(const LaneMask& a) { return LaneMask(!a.m); }
};

inline LaneMask operator<(const Lane& a, const Lane& b) { return LaneMask(a.v < b.v); }
inline LaneMask operator>(const Lane& a, const Lane& b) { return LaneMask(a.v > b.v); }
inline LaneMask operator<=(const Lane& a, const Lane& b) { return LaneMask(a.v <= b.v); }
inline LaneMask operator>=(const Lane& a, const Lane& b) { return LaneMask(a.v >= b.v); }
inline LaneMask operator==(const Lane& a, const Lane& b) { return LaneMask(a.v == b.v); }
inline LaneMask operator!=(const Lane& a, const Lane& b) { return LaneMask(a.v != b.v); }

inline bool any_of(const LaneMask& a) { return stdx::any_of(a.m); }
inline bool all_of(const LaneMask& a) { return stdx::all_of(a.m); }
inline bool none_of(const LaneMask& a) { return stdx::none_of(a.m); }
// the scalar counterparts, so that code over S may ask "any lane?" (bool: the value itself)
inline bool any_of(bool a) { return a; }
inline bool all_of(bool a) { return a; }
inline bool none_of(bool a) { return !a; }

template <>
struct MaskOf<Lane> {
  using type = LaneMask;
};

// W ints (body ids, heightfield cell indices per env)
struct LaneInt {
  using V = stdx::fixed_size_simd<std::int32_t, kLaneWidth>;
  V v;
  LaneInt() = default;
  explicit LaneInt(V x) : v(x) {}
  LaneInt(int i) : v(i) {}  // broadcast (implicit, as an int id is assigned to a slot)
  int operator[](int i) const { return v[i]; }
  void set(int i, int x) { v[i] = x; }
  friend LaneInt operator+(const LaneInt& a, const LaneInt& b) { return LaneInt(a.v + b.v); }
  friend LaneInt operator-(const LaneInt& a, const LaneInt& b) { return LaneInt(a.v - b.v); }
  friend LaneInt operator*(const LaneInt& a, const LaneInt& b) { return LaneInt(a.v * b.v); }
};

// a slot's body id per lane (Contact<Lane>::body): the shared body slots of a block hold different
// bodies in different lanes; the solver forms each row per distinct body and merges by mask
template <>
struct BodyIdOf<Lane> {
  using type = LaneInt;
};

// the int mask of LaneInt as the float mask of Lane (same width, fixed_size ABI)
inline LaneMask to_lane_mask(const LaneInt::V::mask_type& m) { return LaneMask(LaneMask::M(m)); }

inline bool any_body(const LaneInt& b) { return stdx::any_of(b.v >= 0); }
inline bool all_body(const LaneInt& b) { return stdx::all_of(b.v >= 0); }
inline LaneMask has_body(const LaneInt& b) { return to_lane_mask(b.v >= 0); }
inline LaneMask is_body(const LaneInt& b, int x) { return to_lane_mask(b.v == x); }
// f(body, mask) once per distinct id >= 0 among the lanes, in increasing id order
template <class F>
inline void for_each_body(const LaneInt& b, F&& f) {
  int lo = -1;
  for (;;) {
    // the smallest id above lo
    LaneInt::V cand = b.v;
    where(cand <= lo, cand) = LaneInt::V(0x7fffffff);
    const int id = stdx::hmin(cand);
    if (id == 0x7fffffff) break;
    f(id, is_body(b, id));
    lo = id;
  }
}

// float -> int truncation toward zero per lane, as static_cast<int>(float)
inline LaneInt to_int(const Lane& a) { return LaneInt(stdx::static_simd_cast<LaneInt::V>(a.v)); }
// int -> float per lane, as static_cast<float>(int)
inline Lane to_float(const LaneInt& a) { return Lane(stdx::static_simd_cast<Lane::V>(a.v)); }

// lane i = base[idx[i]] (the heightfield corners, per-env parameters)
inline Lane gather(const float* base, const LaneInt& idx) {
  Lane r;
  for (int i = 0; i < kLaneWidth; ++i) r.v[i] = base[idx.v[i]];
  return r;
}
// lane i = base[idx[i] * stride + offset] for strided records
inline Lane gather(const float* base, const LaneInt& idx, int stride, int offset) {
  Lane r;
  for (int i = 0; i < kLaneWidth; ++i) r.v[i] = base[idx.v[i] * stride + offset];
  return r;
}

// select(m, a, b) = m ? a : b per lane
inline Lane select(const LaneMask& m, const Lane& a, const Lane& b) {
  Lane r = b;
  where(m.m, r.v) = a.v;
  return r;
}
inline LaneInt select(const LaneMask& m, const LaneInt& a, const LaneInt& b) {
  LaneInt r = b;
  where(LaneInt::V::mask_type(m.m), r.v) = a.v;
  return r;
}
inline LaneMask select(const LaneMask& m, const LaneMask& a, const LaneMask& b) {
  return LaneMask((m.m && a.m) || (!m.m && b.m));
}
inline bool select(bool m, bool a, bool b) { return m ? a : b; }

// sqrt: vsqrtps (correctly rounded). With AVX-512 through the zero-masked intrinsic: GCC 12's
// _mm512_sqrt_ps (behind stdx::sqrt) trips -Wuninitialized on its _mm512_undefined_ps pass-through
inline Lane sqrt(const Lane& x) {
#if defined(__AVX512F__)
  static_assert(kLaneWidth == 16);
  alignas(64) float buf[16];
  x.v.copy_to(buf, stdx::vector_aligned);
  _mm512_store_ps(buf, _mm512_maskz_sqrt_ps(__mmask16(0xFFFF), _mm512_load_ps(buf)));
  Lane r;
  r.v.copy_from(buf, stdx::vector_aligned);
  return r;
#else
  return Lane(stdx::sqrt(x.v));
#endif
}
inline Lane abs(const Lane& x) { return Lane(stdx::abs(x.v)); }
inline Lane floor(const Lane& x) { return Lane(stdx::floor(x.v)); }
inline LaneMask isnan(const Lane& x) { return LaneMask(x.v != x.v); }

// min(a, b) = (a < b || isnan(b)) ? a : b: std::fmin's result for every input (glibc)
inline Lane min(const Lane& a, const Lane& b) {
  Lane r = b;
  where(a.v < b.v || b.v != b.v, r.v) = a.v;
  return r;
}
// max(a, b) = (a > b || isnan(b)) ? a : b: std::fmax's result for every input (glibc)
inline Lane max(const Lane& a, const Lane& b) {
  Lane r = b;
  where(a.v > b.v || b.v != b.v, r.v) = a.v;
  return r;
}

// per lane with libm (bit-identical to the scalar float path)
inline Lane sin(const Lane& x) {
  Lane r;
  for (int i = 0; i < kLaneWidth; ++i) r.v[i] = std::sin(static_cast<float>(x.v[i]));
  return r;
}
inline Lane cos(const Lane& x) {
  Lane r;
  for (int i = 0; i < kLaneWidth; ++i) r.v[i] = std::cos(static_cast<float>(x.v[i]));
  return r;
}
inline void sin_cos(const Lane& x, Lane& s, Lane& c) {
  for (int i = 0; i < kLaneWidth; ++i) {
    const float xi = x.v[i];
    s.v[i] = std::sin(xi);
    c.v[i] = std::cos(xi);
  }
}

template <>
inline Lane tiny<Lane>() {
  return Lane(1e-30);
}

}  // namespace sim
