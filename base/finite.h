// The loaders' check that every number of a saved state is finite.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>

#include "base/format.h"

namespace base {

// "" when p[0..n) are all finite, else "<what> <i> = <value>" of the first that is not
template <class T>
std::string first_non_finite(const T* p, std::size_t n, const std::string& what) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(double(p[i]))) return what + " " + std::to_string(i) + " = " + num(double(p[i]));
  return "";
}

}  // namespace base
