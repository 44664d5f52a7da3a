#include "sim/contact.h"

#include <gtest/gtest.h>

#include "robot/anymal_d.h"

// ANYmal D: the four foot spheres get fixed slots, in geom order, then the shared body slots
TEST(ContactLayout, AnymalFeetFirst) {
  const sim::Model m = robot::load_anymal_d();
  sim::ContactParams p;
  p.body_slots = 6;
  const sim::ContactLayout lay(m, p);
  ASSERT_EQ(lay.sphere_geoms.size(), 4u);
  for (int g : lay.sphere_geoms) {
    EXPECT_EQ(m.geom_type[g], sim::GeomType::Sphere);
    EXPECT_NE(m.body_name[m.geom_body[g]].find("SHANK"), std::string::npos) << m.geom_name[g];
  }
  EXPECT_LT(lay.sphere_geoms[0], lay.sphere_geoms[3]);
  // four slots per sphere by default (the closest point, a concave corner's further faces)
  EXPECT_EQ(lay.sphere_contacts, 4);
  EXPECT_EQ(lay.sphere_slots, 16);
  EXPECT_EQ(lay.sphere_slot(1, 1), 5);
  EXPECT_EQ(lay.nslot, 22);
  p.sphere_contacts = 1;
  const sim::ContactLayout one(m, p);
  EXPECT_EQ(one.sphere_slots, 4);
  EXPECT_EQ(one.sphere_slot(3), 3);
  EXPECT_EQ(one.nslot, 10);
}

TEST(ContactLayout, RejectsBadParams) {
  const sim::Model m = robot::load_anymal_d();
  sim::ContactParams p;
  p.body_slots = -1;
  EXPECT_THROW(sim::ContactLayout(m, p), std::invalid_argument);
  p.body_slots = 4;
  p.margin = -0.1;
  EXPECT_THROW(sim::ContactLayout(m, p), std::invalid_argument);
  p.margin = 0.01;
  for (int n : {0, 5}) {
    p.sphere_contacts = n;
    EXPECT_THROW(sim::ContactLayout(m, p), std::invalid_argument) << n;
  }
}
