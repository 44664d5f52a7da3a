#include "curriculum/rng.h"

#include <gtest/gtest.h>

#include <cmath>

using curriculum::Pcg32;

// the reference implementation's demo stream (pcg32-demo, seed 42, sequence 54)
TEST(Pcg32, MatchesReferenceStream) {
  Pcg32 rng(42u, 54u);
  const std::uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (std::uint32_t e : expected) EXPECT_EQ(rng(), e);
}

// uniform() stays in [0, 1) with mean 1/2 and variance 1/12; sign() is fair
TEST(Pcg32, UniformAndSignMoments) {
  Pcg32 rng(3u);
  const int n = 200000;
  double s = 0.0, s2 = 0.0, signs = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    s2 += u * u;
    signs += rng.sign();
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(var, 1.0 / 12.0, 2e-3);
  EXPECT_LT(std::abs(signs), 4.0 * std::sqrt(static_cast<double>(n)));
}

// the raw state restores the stream exactly, and an even increment is refused
TEST(Pcg32, RawStateRoundTrip) {
  Pcg32 a(11u, 5u);
  for (int i = 0; i < 17; ++i) a();
  Pcg32 b;
  ASSERT_TRUE(b.set_raw(a.raw_state(), a.raw_increment()));
  EXPECT_TRUE(a == b);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
  EXPECT_FALSE(b.set_raw(1u, 2u));
}

// advance(k) lands where k calls of operator() do, for small and large k (a rank skipping the
// task draws of the ranks before it)
TEST(Pcg32, AdvanceEqualsStepping) {
  for (const std::uint64_t k : {0ull, 1ull, 2ull, 3ull, 64ull, 1000ull, 123457ull}) {
    Pcg32 stepped(29u, 7u), jumped(29u, 7u);
    for (std::uint64_t i = 0; i < k; ++i) stepped();
    jumped.advance(k);
    EXPECT_TRUE(stepped == jumped) << "k = " << k;
    EXPECT_EQ(stepped(), jumped());
  }
}
