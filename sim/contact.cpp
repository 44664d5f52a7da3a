#include "sim/contact.h"

#include <stdexcept>
#include <string>

namespace sim {

ContactLayout::ContactLayout(const Model& m, const ContactParams& p) {
  if (p.body_slots < 0)
    throw std::invalid_argument("contact body_slots must be >= 0, got " + std::to_string(p.body_slots));
  if (!(p.margin >= 0.0))
    throw std::invalid_argument("contact margin must be >= 0, got " + std::to_string(p.margin));
  if (p.sphere_contacts < 1 || p.sphere_contacts > kMaxSphereContacts)
    throw std::invalid_argument("contact sphere_contacts must be 1 to " + std::to_string(kMaxSphereContacts) +
                                ", got " + std::to_string(p.sphere_contacts));
  for (int g = 0; g < m.ngeom; ++g)
    if (m.geom_type[g] == GeomType::Sphere) sphere_geoms.push_back(g);
  body_slots = p.body_slots;
  sphere_contacts = p.sphere_contacts;
  sphere_slots = int(sphere_geoms.size()) * sphere_contacts;
  nslot = sphere_slots + body_slots;
}

}  // namespace sim
