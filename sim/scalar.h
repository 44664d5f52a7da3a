// Scalar helpers of the dynamics: every algorithm over S calls these unqualified, so a SIMD lane
// type (one lane = one env) plugs in by adding overloads in namespace sim; no `if` on values of S.
#pragma once
#include <cmath>

namespace sim {

// the comparison result of S: bool for float/double, a lane mask for a lane type
template <class S>
struct MaskOf {
  using type = bool;
};
template <class S>
using Mask = typename MaskOf<S>::type;

// select(mask, a, b) = mask ? a : b, lane-wise for a lane type
inline double select(bool mask, double a, double b) { return mask ? a : b; }
inline float select(bool mask, float a, float b) { return mask ? a : b; }

inline double sqrt(double x) { return std::sqrt(x); }
inline float sqrt(float x) { return std::sqrt(x); }
inline double sin(double x) { return std::sin(x); }
inline float sin(float x) { return std::sin(x); }
inline double cos(double x) { return std::cos(x); }
inline float cos(float x) { return std::cos(x); }
inline double abs(double x) { return std::fabs(x); }
inline float abs(float x) { return std::fabs(x); }
inline double min(double a, double b) { return std::fmin(a, b); }
inline float min(float a, float b) { return std::fmin(a, b); }
inline double max(double a, double b) { return std::fmax(a, b); }
inline float max(float a, float b) { return std::fmax(a, b); }

// sine and cosine together (a lane type may share the range reduction)
inline void sin_cos(double x, double& s, double& c) {
  s = std::sin(x);
  c = std::cos(x);
}
inline void sin_cos(float x, float& s, float& c) {
  s = std::sin(x);
  c = std::cos(x);
}

// the smallest positive value the algorithms divide by safely (guards 0/0 in selects)
template <class S>
inline S tiny() {
  return S(1e-30);
}

}  // namespace sim
