// A small, explicit, reproducible random number generator: PCG32 (PCG-XSH-RR 64/32).
// Source: M. E. O'Neill, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
// Algorithms for Random Number Generation", HMC-CS-2014-0905, section 6.3.1.
// Its whole state is two 64-bit words, so a curriculum checkpoint carries it exactly, and the
// draws below are defined here (not by a standard library's distributions), so a seed gives the
// same stream on every platform.
#pragma once
#include <cstdint>

namespace curriculum {

class Pcg32 {
 public:
  using result_type = std::uint32_t;

  explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) {
    seed_stream(seed, stream);
  }

  // the reference seeding: state 0, increment odd from the stream, two steps around the seed
  void seed_stream(std::uint64_t seed, std::uint64_t stream) {
    state_ = 0;
    inc_ = (stream << 1u) | 1u;
    (*this)();
    state_ += seed;
    (*this)();
  }

  // LCG step, then xorshift-high and a random rotation of the old state
  result_type operator()() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((0u - rot) & 31u));
  }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return 0xffffffffu; }

  // uniform in [0, 1) with 53 random bits
  double uniform() {
    const std::uint64_t hi = (*this)() >> 5u;  // 27 bits
    const std::uint64_t lo = (*this)() >> 6u;  // 26 bits
    return static_cast<double>((hi << 26u) | lo) * (1.0 / 9007199254740992.0);
  }
  // uniform in [a, b)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // +1 or -1 with probability 1/2 each
  double sign() { return ((*this)() & 1u) ? 1.0 : -1.0; }

  // as delta calls of operator(), in O(log delta) (O'Neill's pcg_advance_lcg_64; Brown 1994,
  // "Random number generation with arbitrary strides"): s' = A^delta s + C (A^delta - 1) / (A - 1)
  void advance(std::uint64_t delta) {
    std::uint64_t mult = 6364136223846793005ULL, plus = inc_, acc_mult = 1, acc_plus = 0;
    while (delta > 0) {
      if (delta & 1u) {
        acc_mult *= mult;
        acc_plus = acc_plus * mult + plus;
      }
      plus = (mult + 1u) * plus;
      mult *= mult;
      delta >>= 1u;
    }
    state_ = acc_mult * state_ + acc_plus;
  }

  // raw state, for checkpoints; set_raw rejects an even increment (not a PCG32 state)
  std::uint64_t raw_state() const { return state_; }
  std::uint64_t raw_increment() const { return inc_; }
  bool set_raw(std::uint64_t state, std::uint64_t inc) {
    if ((inc & 1u) == 0) return false;
    state_ = state;
    inc_ = inc;
    return true;
  }
  bool operator==(const Pcg32& o) const { return state_ == o.state_ && inc_ == o.inc_; }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 1;
};

}  // namespace curriculum
