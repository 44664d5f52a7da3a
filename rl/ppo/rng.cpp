// Distributions over mt19937_64, written out so that the streams do not depend on the library.
#include "rl/ppo/rng.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace rl {

double Rng::normal() {
  // Box & Muller 1958: z = sqrt(-2 ln u1) cos(2 pi u2), u1 in (0, 1]
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

uint64_t Rng::below(uint64_t n) {
  // Lemire 2019, "Fast random integer generation in an interval"
  unsigned __int128 m = (unsigned __int128)engine_() * n;
  uint64_t low = uint64_t(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = (unsigned __int128)engine_() * n;
      low = uint64_t(m);
    }
  }
  return uint64_t(m >> 64);
}

void Rng::permutation(std::span<int> out) {
  for (size_t i = 0; i < out.size(); ++i) out[i] = int(i);
  // Fisher-Yates from the back
  for (size_t i = out.size(); i > 1; --i) {
    const size_t j = size_t(below(i));
    std::swap(out[i - 1], out[j]);
  }
}

std::string Rng::state() const {
  std::ostringstream s;
  s << engine_;
  return s.str();
}

void Rng::set_state(const std::string& text) {
  std::istringstream s(text);
  std::mt19937_64 e;
  s >> e;
  if (s.fail()) throw std::invalid_argument("rl::Rng::set_state: not an mt19937_64 state: '" + text.substr(0, 40) + "...'");
  engine_ = e;
}

}  // namespace rl
