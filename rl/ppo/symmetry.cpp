// Checks of mirror maps and the mirror of normalized observations.
#include "rl/ppo/symmetry.h"

#include <sstream>
#include <stdexcept>

namespace rl {

void SignedPermutation::validate(int n, const std::string& what) const {
  auto fail = [&](const std::string& why) { throw std::invalid_argument("symmetry: " + what + ": " + why); };
  if (int(perm.size()) != n || int(sign.size()) != n)
    fail("the map has " + std::to_string(perm.size()) + " indices and " + std::to_string(sign.size()) +
         " signs for " + std::to_string(n) + " entries");
  std::vector<int> seen(n, 0);
  for (int i = 0; i < n; ++i) {
    if (perm[i] < 0 || perm[i] >= n)
      fail("entry " + std::to_string(i) + " maps to " + std::to_string(perm[i]) + ", outside 0.." + std::to_string(n - 1));
    if (seen[perm[i]]++) fail("entry " + std::to_string(perm[i]) + " is the image of two entries");
    if (sign[i] != 1.0f && sign[i] != -1.0f) {
      std::ostringstream v;
      v << sign[i];
      fail("the sign of entry " + std::to_string(i) + " is " + v.str() + ", not +1 or -1");
    }
  }
  // M M = I: perm is an involution and the signs of a swapped pair agree
  for (int i = 0; i < n; ++i) {
    const int j = perm[i];
    if (perm[j] != i)
      fail("entry " + std::to_string(i) + " maps to " + std::to_string(j) + " but " + std::to_string(j) + " maps to " +
           std::to_string(perm[j]) + " (a mirror is its own inverse)");
    if (sign[i] != sign[j])
      fail("entries " + std::to_string(i) + " and " + std::to_string(j) + " swap with different signs");
  }
}

template <class S>
void NormalizedMirror<S>::set(const SignedPermutation& m, const EmpiricalNormalizer<S>* norm) {
  const int n = m.size();
  perm = m.perm;
  a.resize(n);
  b.resize(n);
  for (int i = 0; i < n; ++i) {
    const int p = m.perm[i];
    if (norm) {
      const double si = double(norm->std()[i]) + norm->eps(), sp = double(norm->std()[p]) + norm->eps();
      a[i] = S(m.sign[i] * sp / si);
      b[i] = S((m.sign[i] * double(norm->mean()[p]) - double(norm->mean()[i])) / si);
    } else {
      a[i] = S(m.sign[i]);
      b[i] = S(0);
    }
  }
}

template struct NormalizedMirror<float>;
template struct NormalizedMirror<double>;

}  // namespace rl
