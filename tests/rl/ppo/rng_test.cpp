// Tests of rl/ppo/rng: reproducible streams, distribution moments, permutations, state round trip.
#include "rl/ppo/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

TEST(Rng, SameSeedSameStream) {
  rl::Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next(), b.next());
  EXPECT_NE(a.next(), c.next());
  // mt19937_64's 10000th output for the default seed is fixed by the standard
  rl::Rng d(5489);
  for (int i = 0; i < 9999; ++i) d.next();
  EXPECT_EQ(d.next(), 9981545732273789042ull);
}

TEST(Rng, Moments) {
  rl::Rng r(1);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0, umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    const double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

TEST(Rng, BelowAndPermutation) {
  rl::Rng r(2);
  std::vector<int> counts(3);
  for (int i = 0; i < 30000; ++i) ++counts[size_t(r.below(3))];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  std::vector<int> p(50);
  r.permutation(p);
  std::vector<int> s = p;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < 50; ++i) EXPECT_EQ(s[size_t(i)], i);
  EXPECT_FALSE(std::is_sorted(p.begin(), p.end()));
}

TEST(Rng, StateRoundTrip) {
  rl::Rng a(7);
  a.normal();
  const std::string st = a.state();
  rl::Rng b(0);
  b.set_state(st);
  EXPECT_TRUE(a == b);
  EXPECT_EQ(a.normal(), b.normal());
  EXPECT_THROW(b.set_state("not a state"), std::invalid_argument);
}

}  // namespace

// discard(n) skips n engine draws; a normal takes two (a rank's place in the action-noise stream)
TEST(Rng, DiscardSkipsDraws) {
  rl::Rng a(17), b(17);
  for (int i = 0; i < 5; ++i) a.normal();
  b.discard(10);
  EXPECT_EQ(a.normal(), b.normal());
  EXPECT_TRUE(a == b);
}
