#include "base/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

namespace {

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

std::uint32_t bits(float x) {
  std::uint32_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(Format, DefaultIsPrintfShortG) {
  EXPECT_EQ(base::num(0.1), "0.1");
  EXPECT_EQ(base::num(1.0 / 3.0), "0.333333");
  EXPECT_EQ(base::num(100.0), "100");
  EXPECT_EQ(base::num(1234567.0), "1.23457e+06");
  EXPECT_EQ(base::num(1e-5), "1e-05");
  EXPECT_EQ(base::num(0.0001), "0.0001");
  EXPECT_EQ(base::num(-2.5), "-2.5");
  EXPECT_EQ(base::num(-0.0), "-0");
  EXPECT_EQ(base::num(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(base::num(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(base::num(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(Format, SignificantDigits) {
  EXPECT_EQ(base::num(1.0 / 3.0, 3), "0.333");
  EXPECT_EQ(base::num(0.1, base::kDoubleDigits), "0.10000000000000001");
  EXPECT_EQ(base::num_double(0.1), "0.10000000000000001");
  EXPECT_EQ(base::num_float(0.1f), "0.100000001");
  EXPECT_EQ(base::num_float(0.1), "0.1");  // a double at 9 digits; %g drops the trailing zeros
}

TEST(Format, LongerThanTheBuffer) {
  // 2^300 written out in full: 91 digits
  EXPECT_EQ(base::num(std::ldexp(1.0, 300), 100),
            "2037035976334486086268445688409378161051468393665936250636140449354381299763336706183397376");
}

// random bit patterns of F written by `write` read back as the same F; one digit fewer loses some
template <class F, class Bits>
void expect_round_trip(std::string (*write)(double), int digits, F (*read)(const char*, char**)) {
  std::mt19937_64 rng(7);
  int lost_with_fewer = 0;
  for (int i = 0; i < 200000; ++i) {
    const Bits b = static_cast<Bits>(rng());
    F x;
    std::memcpy(&x, &b, sizeof x);
    if (!std::isfinite(x)) continue;
    const std::string s = write(x);
    ASSERT_EQ(bits(read(s.c_str(), nullptr)), b) << s;
    if (bits(read(base::num(x, digits - 1).c_str(), nullptr)) != b) ++lost_with_fewer;
  }
  EXPECT_GT(lost_with_fewer, 0) << digits << " digits is the least that always works";
}

TEST(Format, DoublesRoundTripAt17Digits) {
  expect_round_trip<double, std::uint64_t>(base::num_double, base::kDoubleDigits, std::strtod);
}

TEST(Format, FloatsRoundTripAt9Digits) {
  expect_round_trip<float, std::uint32_t>(base::num_float, base::kFloatDigits, std::strtof);
}

}  // namespace
