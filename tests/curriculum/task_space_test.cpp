#include "curriculum/task_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

using namespace curriculum;

namespace {
// the exception's message of f(), or "" when it does not throw
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// experiment C: 5 x 6 x 5 x 4 = 600 tasks, every id <-> cell round trip, last dimension fastest
TEST(TaskSpace, ExperimentCRoundTrip) {
  TaskSpace s(experiment_c_config());
  ASSERT_EQ(s.num_tasks(), 600);
  ASSERT_EQ(s.num_dims(), 4);
  std::set<std::vector<int>> seen;
  for (int id = 0; id < s.num_tasks(); ++id) {
    const std::vector<int> c = s.cell(id);
    EXPECT_EQ(s.task_id(c), id);
    EXPECT_EQ(c[0] * 120 + c[1] * 20 + c[2] * 4 + c[3], id);  // mixed radix, documented order
    for (int d = 0; d < 4; ++d) EXPECT_EQ(s.coordinate(id, d), c[d]);
    seen.insert(c);
  }
  EXPECT_EQ(seen.size(), 600u);
  EXPECT_EQ(s.cell(1), (std::vector<int>{0, 0, 0, 1}));
  EXPECT_EQ(s.cell(599), (std::vector<int>{4, 5, 4, 3}));
}

// intervals tile each continuous range; categories give the option; names read as documented
TEST(TaskSpace, IntervalsCategoriesAndNames) {
  TaskSpace s(experiment_c_config());
  const int vx = s.dim_index("vx"), wz = s.dim_index("wz"), terrain = s.dim_index("terrain"), level = s.dim_index("level");
  const int id = s.task_id({2, 1, 1, 2});
  EXPECT_DOUBLE_EQ(s.interval(id, vx).a, 1.0);
  EXPECT_DOUBLE_EQ(s.interval(id, vx).b, 1.5);
  EXPECT_DOUBLE_EQ(s.interval(id, wz).a, 0.5);
  EXPECT_DOUBLE_EQ(s.interval(id, wz).b, 1.0);
  EXPECT_EQ(s.category(id, terrain), 1);
  EXPECT_EQ(s.category_name(id, terrain), "stairs_up");
  EXPECT_EQ(s.category_name(id, level), "L2");
  EXPECT_EQ(s.task_name(id), "vx[1.0,1.5] wz[0.5,1.0] stairs_up L2");
  // neighbouring cells share their boundary, the last ends exactly at hi
  for (int c = 0; c + 1 < 6; ++c) EXPECT_EQ(s.cell_interval(wz, c).b, s.cell_interval(wz, c + 1).a);
  EXPECT_EQ(s.cell_interval(wz, 5).b, 3.0);
  EXPECT_EQ(s.cell_interval(wz, 0).a, 0.0);
  // the wrong kind of lookup is an error, not a silent value
  EXPECT_THROW(s.interval(id, terrain), std::invalid_argument);
  EXPECT_THROW(s.category(id, vx), std::invalid_argument);
  EXPECT_THROW(s.cell(600), std::out_of_range);
  EXPECT_THROW(s.cell(-1), std::out_of_range);
  EXPECT_THROW(s.task_id({5, 0, 0, 0}), std::out_of_range);
  EXPECT_THROW(s.task_id({0, 0, 0}), std::out_of_range);
  EXPECT_THROW(s.dim_index("vy"), std::out_of_range);
}

// a non-uniform cut: [0.2, 1.1] in 3 cells of 0.3
TEST(TaskSpace, UnevenRange) {
  TaskSpaceConfig c;
  c.dims.push_back({"wz", DimKind::Continuous, {}, 0.2, 1.1, 3});
  c.dims.push_back({"t", DimKind::Categorical, {"a", "b"}, 0, 0, 0});
  TaskSpace s(c);
  EXPECT_EQ(s.num_tasks(), 6);
  EXPECT_NEAR(s.interval(s.task_id({1, 0}), 0).a, 0.5, 1e-15);
  EXPECT_NEAR(s.interval(s.task_id({1, 1}), 0).b, 0.8, 1e-15);
  EXPECT_EQ(s.task_name(s.task_id({2, 1})), "wz[0.8,1.1] b");
}

// validation errors name the dimension and the bad value
TEST(TaskSpace, ValidationNamesDimensionAndValue) {
  auto make = [](DimensionConfig d) {
    TaskSpaceConfig c;
    c.dims.push_back({"ok", DimKind::Continuous, {}, 0.0, 1.0, 2});
    c.dims.push_back(d);
    return [c] { TaskSpace s(c); };
  };
  std::string e = error_of(make({"vx", DimKind::Continuous, {}, 2.0, 1.0, 4}));
  EXPECT_NE(e.find("'vx'"), std::string::npos) << e;
  EXPECT_NE(e.find("[2, 1]"), std::string::npos) << e;
  e = error_of(make({"wz", DimKind::Continuous, {}, 0.0, 1.0, 0}));
  EXPECT_NE(e.find("'wz'"), std::string::npos) << e;
  EXPECT_NE(e.find("cells = 0"), std::string::npos) << e;
  e = error_of(make({"wz", DimKind::Continuous, {}, 0.0, NAN, 3}));
  EXPECT_NE(e.find("hi = nan"), std::string::npos) << e;
  e = error_of(make({"terrain", DimKind::Categorical, {"flat", "rough", "flat"}, 0, 0, 0}));
  EXPECT_NE(e.find("'terrain'"), std::string::npos) << e;
  EXPECT_NE(e.find("duplicate option 'flat'"), std::string::npos) << e;
  e = error_of(make({"terrain", DimKind::Categorical, {}, 0, 0, 0}));
  EXPECT_NE(e.find("without options"), std::string::npos) << e;
  e = error_of(make({"ok", DimKind::Continuous, {}, 0.0, 1.0, 2}));
  EXPECT_NE(e.find("duplicate name 'ok'"), std::string::npos) << e;
  EXPECT_NE(error_of([] { TaskSpace s(TaskSpaceConfig{}); }).find("no dimensions"), std::string::npos);
}

// commands: magnitude inside the interval, sign +/- with probability 1/2, magnitude uniform
TEST(TaskSpace, DrawSignedUniformWithRandomSign) {
  Pcg32 rng(9u);
  const Interval iv{1.0, 1.5};
  const int n = 100000;
  int negative = 0;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = draw_signed(iv, rng);
    ASSERT_GE(std::abs(v), 1.0);
    ASSERT_LT(std::abs(v), 1.5);
    negative += v < 0.0;
    sum += std::abs(v);
  }
  EXPECT_NEAR(static_cast<double>(negative) / n, 0.5, 0.01);
  EXPECT_NEAR(sum / n, 1.25, 0.005);
}

// the fingerprint changes with any part of the layout
TEST(TaskSpace, FingerprintDistinguishesLayouts) {
  TaskSpaceConfig a = experiment_c_config();
  TaskSpaceConfig b = a;
  b.dims[1].hi = 2.5;
  TaskSpaceConfig c = a;
  std::swap(c.dims[2].options[0], c.dims[2].options[1]);
  EXPECT_EQ(TaskSpace(a).fingerprint(), TaskSpace(experiment_c_config()).fingerprint());
  EXPECT_NE(TaskSpace(a).fingerprint(), TaskSpace(b).fingerprint());
  EXPECT_NE(TaskSpace(a).fingerprint(), TaskSpace(c).fingerprint());
}
