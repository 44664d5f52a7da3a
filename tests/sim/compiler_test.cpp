// Guards against a GCC 12.2 miscompilation seen on this machine: with -mavx512f at -O2/-O3 and a
// preferred vector width of 512, the SLP vectorizer turns a constant array with a zero tail into a
// broadcast of its first value. The top-level CMakeLists sets -mprefer-vector-width=256 to avoid it.
#include <gtest/gtest.h>

#include <vector>

namespace {

// noinline so that the vector's contents are read back from memory, as the bug needs
__attribute__((noinline)) double sum(const std::vector<double>& w) {
  double s = 0.0;
  for (double x : w) s += x;
  return s;
}

__attribute__((noinline)) float sumf(const std::vector<float>& w) {
  float s = 0.0f;
  for (float x : w) s += x;
  return s;
}

}  // namespace

TEST(Compiler, ConstantArrayWithZeroTailKeepsItsZeros) {
  const double a[8] = {3, 3, 3, 3, 3, 3, 0, 0};
  const std::vector<double> v(a, a + 8);
  EXPECT_EQ(v[6], 0.0);
  EXPECT_EQ(v[7], 0.0);
  EXPECT_EQ(sum(v), 18.0);

  const float b[16] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0};
  const std::vector<float> u(b, b + 16);
  EXPECT_EQ(u[15], 0.0f);
  EXPECT_EQ(sumf(u), 12.0f);
}
