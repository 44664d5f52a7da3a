#include "sim/model.h"

#include <gtest/gtest.h>

// lookups by name find the right ids and report absence
TEST(Model, LookupsByName) {
  sim::Model m;
  m.nbody = 2;
  m.njnt = 1;
  m.body_name = {"base", "leg"};
  m.jnt_name = {"hip"};
  m.body_mass = {2.0, 0.5};
  EXPECT_EQ(m.body_id("leg"), 1);
  EXPECT_EQ(m.body_id("arm"), -1);
  EXPECT_EQ(m.joint_id("hip"), 0);
  EXPECT_EQ(m.joint_id("knee"), -1);
  EXPECT_DOUBLE_EQ(m.total_mass(), 2.5);
}
