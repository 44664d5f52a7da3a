// Contact detection for a block of envs (sim::Lane, one lane = one env), each lane on its own
// Heightfield (every field of the block has the resolution the workspace was built for).
//
// The lane rule holds here as everywhere: lane i of the slots equals detect_contacts<float> (the
// scalar float path, sim/collision.h) on env i's poses and field, bit for bit, because each lane
// runs the same float operations in the same order:
//   sphere slots  the fast path of sphere_heightfield_contact over Lane: the block indices, the
//                 field origin and the corner heights are gathered per lane (they differ per
//                 lane), the triangle folding runs in lanes
//   body slots    a pre-cull in lanes (each body geom's lowest AABB point against the highest ground
//                 under the robot, one pyramid query per lane; conservative, so it only skips what
//                 the exact cull would reject); the exact cull and FCL (in double, as the scalar
//                 path) only for the lanes and geoms that survive it, into that lane's shared
//                 slots by keep_body_slots (sim/collision_fcl.h). FCL is by far the dearest step (~20 us a call)
#pragma once
#include <cstdint>
#include <vector>

#include "sim/collision.h"
#include "sim/contact.h"
#include "sim/heightfield.h"
#include "sim/kinematics.h"
#include "sim/lane.h"
#include "sim/model.h"

namespace sim {

// scratch of detect_contacts_lanes, sized once (as CollisionWorkspace, for one field resolution)
struct LaneCollisionWorkspace {
  LaneCollisionWorkspace(const Model& m, const ContactLayout& layout, const ContactParams& p, double res);
  CollisionWorkspace scalar;       // the scalar detection's scratch (sizes; FCL for one lane at a time)
  std::vector<Pose<Lane>> pose;             // ngeom: world poses of the body geoms that may touch
  std::vector<std::uint32_t> near_lanes;    // ngeom: bit l set when the geom may touch in lane l
  double reach = 0.0;  // largest |geom_pos| + bounding radius of a body geom (from its body's origin), m
  // counters of the last call, summed over the lanes
  int culled = 0;     // body geoms the height cull rejected
  int fcl_calls = 0;  // body geoms handed to FCL
};

// the sphere fast path for a block: lane l of out equals sphere_heightfield_contact<float> on
// (*hf[l], lane l of c, r, margin) bit for bit (defined in sim/collision.cpp next to the scalar one)
void sphere_heightfield_contact_lanes(const Heightfield* const* hf, int cells, const Vec3<Lane>& c, const Lane& r,
                                      const Lane& margin, Contact<Lane>& out);
// the same for n = 1 to 4 contacts: lane l of out[0..n) equals sphere_heightfield_contacts<float>
void sphere_heightfield_contacts_lanes(const Heightfield* const* hf, int cells, const Vec3<Lane>& c, const Lane& r,
                                       const Lane& margin, int n, Contact<Lane>* out);

// slots (layout.nslot) of a block: lane l against *fields[l] (kLaneWidth fields, none null) with
// the poses in k. Throws std::invalid_argument for a field of another resolution.
void detect_contacts_lanes(const Model& m, const ContactLayout& layout, const ContactParams& p,
                           LaneCollisionWorkspace& ws, const Kinematics<Lane>& k,
                           const Heightfield* const* fields, Contact<Lane>* slots);

}  // namespace sim
