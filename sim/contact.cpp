#include "sim/contact.h"

#include <stdexcept>
#include <string>

namespace sim {

ContactLayout::ContactLayout(const Model& m, const ContactParams& p) {
  if (p.body_slots < 0)
    throw std::invalid_argument("contact body_slots must be >= 0, got " + std::to_string(p.body_slots));
  if (!(p.margin >= 0.0))
    throw std::invalid_argument("contact margin must be >= 0, got " + std::to_string(p.margin));
  for (int g = 0; g < m.ngeom; ++g)
    if (m.geom_type[g] == GeomType::Sphere) sphere_geoms.push_back(g);
  body_slots = p.body_slots;
  nslot = int(sphere_geoms.size()) + body_slots;
}

}  // namespace sim
