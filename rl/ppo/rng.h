// The explicit random number generator of PPO: one engine, passed in, so runs are reproducible.
#pragma once
#include <cstdint>
#include <random>
#include <span>
#include <string>

namespace rl {

// mt19937_64 with distributions written out here (not std::*_distribution, whose algorithms are
// implementation-defined), so a seed gives the same stream with every standard library
class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : engine_(seed) {}

  uint64_t next() { return engine_(); }
  // skips n draws of the engine (normal() takes 2): a rank's place in a stream that all ranks walk
  void discard(uint64_t n) { engine_.discard(n); }
  // uniform in [0, 1) with 53 random bits
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  // uniform in [lo, hi)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // standard normal, Box-Muller on two fresh uniforms (no cached second value: no hidden state)
  double normal();
  // uniform integer in [0, n), n >= 1 (Lemire's rejection, unbiased)
  uint64_t below(uint64_t n);
  // a uniform random permutation of 0 .. out.size() - 1 (Fisher-Yates)
  void permutation(std::span<int> out);

  // the engine's whole state as text, for the caller's checkpoint blob
  std::string state() const;
  // throws std::invalid_argument when text is not a state() string
  void set_state(const std::string& text);

  bool operator==(const Rng& o) const { return engine_ == o.engine_; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace rl
