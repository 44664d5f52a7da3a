// Contact detection against the terrain: fills the slots of sim/contact.h from the body poses.
//
// Two narrow phases, one stage (detect_contacts):
// - sphere slots (the feet, ContactParams::sphere_contacts per sphere): the sphere fast path over
//   S, sphere_heightfield_contacts(). The first contact
//   is the closest point of the triangulated surface (sim/heightfield.h) to the centre c, searched
//   among the triangles of a fixed block of cells x cells grid cells around c (cells sized once from
//   r, margin and the resolution: a fixed loop count, no branch on values of S);
//     d     = |c - p| signed: < 0 when c is below the surface (c.z < height(c.x, c.y))
//     depth = r - d                   (> 0 penetrating, < 0 a gap; active while depth > -margin)
//     n     = (c - p) / d             (from the terrain toward the sphere; when |c - p| ~ 0, the face
//                                      normal of the closest triangle)
//     p     = the closest surface point (on a face, an edge or a vertex: stair edges included).
//   Exact while the closest point lies within r + margin of c horizontally, i.e. for any contact
//   with depth <= 2 r + margin.
//   The further slots of a sphere hold the further faces of a concave corner (a foot in a hollow, at
//   the foot of a stair riser): slot j the closest point of the triangles not coplanar with the faces
//   of slots 0..j-1 and rising above each of them (sphere_heightfield_contacts below); they are
//   inactive on a planar or convex patch.
//   The margin is velocity-aware (ContactParams): margin_s = min(margin + speculative_time |v_c|,
//   max_margin), |v_c| the speed of the centre from the body velocities in Kinematics::v (filled by
//   forward_kinematics(m, k, q, v), as sim::step's kinematics stage does; a Kinematics whose v was
//   never set holds zeros: margin_s = margin). The block is sized for max_margin.
// - outside the grid the surface is the border's profile continued (Heightfield::height clamps):
//   both paths compute the contact of a centre clamped horizontally into the grid and shift the
//   contact point back by the same offset (exact for a shape wholly outside, so a robot that walks
//   off a field sees the continued ground, not the grid's edge).
// - body slots (boxes, cylinders): FCL 0.7 in double against a local patch of the field's triangles
//   (sim/collision_fcl.h), after the O(1) height cull Heightfield::may_be_within(world AABB,
//   margin). The shared slots receive the deepest merged contacts of all body geoms, deepest
//   first (the merge rule: sim/collision_fcl.h).
// Fields are sized so that robots stay well inside (terrain/layout.h).
#pragma once
#include <memory>
#include <vector>

#include "sim/contact.h"
#include "sim/heightfield.h"
#include "sim/kinematics.h"
#include "sim/model.h"
#include "sim/spatial.h"

namespace sim {

// cells per axis of the block a sphere of radius r can touch within margin on a grid of
// resolution res: ceil(2 (r + margin) / res) + 1 (r 0.031455, margin 0.01, res 0.1 -> 2)
int sphere_block_cells(double r, double margin, double res);

// the sphere fast path: contact of the sphere (centre c, radius r) with the triangulated field,
// from the cells x cells block of cells starting at the cell of c - (r + margin) (clamped into the
// grid; c itself clamped horizontally into the grid, the point shifted back). Writes out.p, out.n,
// out.depth, out.active (= depth > -margin); leaves body and geom. A NaN centre gives an inactive
// slot. margin is the sphere's (velocity-aware) margin; cells must fit it (sphere_block_cells).
template <class S>
void sphere_heightfield_contact(const Heightfield& hf, int cells, const Vec3<S>& c, const S& r,
                                const S& margin, Contact<S>& out);

// the sphere fast path with n = 1 to 4 contacts: out[0] as sphere_heightfield_contact (the
// closest point); out[j] (j >= 1) a further face of a concave corner or edge: the closest point among
// the block's triangles whose face normal differs from each of out[0..j)'s faces by more than 5
// degrees, whose closest point lies more than 1 mm from each of theirs and more than 1e-5 m above each
// of their face planes (depth, normal and margin as for out[0]), while the centre is above the
// surface (a centre under it: out[0] alone). On a planar or convex patch nothing qualifies:
// out[j].active is false (and a slot without a face leaves the later ones inactive). Leaves body and
// geom; throws std::invalid_argument for another n.
template <class S>
void sphere_heightfield_contacts(const Heightfield& hf, int cells, const Vec3<S>& c, const S& r,
                                 const S& margin, int n, Contact<S>* out);

// FCL objects and patch buffers of the body path (defined in sim/collision_fcl.h)
struct FclWorkspace;

// scratch of detect_contacts, sized once for (Model, layout, params, field resolution): the sphere
// block size, one preallocated FCL triangle patch per body geom, the contact buffers
struct CollisionWorkspace {
  CollisionWorkspace(const Model& m, const ContactLayout& layout, const ContactParams& p, double res);
  ~CollisionWorkspace();
  CollisionWorkspace(CollisionWorkspace&&) noexcept;
  CollisionWorkspace& operator=(CollisionWorkspace&&) noexcept;

  double res = 0.0;                  // field resolution the buffers were sized for, m
  double margin = 0.0;               // ContactParams::margin they were sized for, m
  double max_margin = 0.0;           // ContactParams::max_margin (sizes the sphere blocks), m
  std::vector<int> sphere_cells;     // block cells of each sphere slot (layout.sphere_geoms order)
  std::vector<int> body_geoms;       // geoms of the body path: every geom without a sphere slot
  std::unique_ptr<FclWorkspace> fcl;  // FCL patches, shapes, requests and results

  // counters of the last detect_contacts call (tests and benches)
  int culled = 0;      // body geoms the height cull rejected
  int fcl_calls = 0;   // body geoms handed to FCL
  int body_found = 0;  // merged body contacts found before keeping body_slots of them
};

// the detection stage: sphere slots by the fast path (in S), body slots by FCL (in double, then
// converted to S) by the priority rule (keep_body_slots: the base's contact always kept), deepest
// first, the rest of the slots cleared (active false, body/geom -1).
// k holds the body poses (forward_kinematics), slots has layout.nslot entries. The field's
// resolution and p.margin must be the ones ws was built for (std::invalid_argument otherwise).
// Herd's code allocates nothing after set-up; FCL does, inside fcl::collide, for the body geoms
// that pass the cull (its EPA allocates its simplex stores per call and Convex::findExtremeVertex a
// visited array per support query); the sphere slots never call FCL.
template <class S>
void detect_contacts(const Model& m, const ContactLayout& layout, const ContactParams& p,
                     CollisionWorkspace& ws, const Kinematics<S>& k, const Heightfield& hf,
                     Contact<S>* slots);

// velocity of geom g's centre in its body's frame, from the body velocities in k.v
// (forward_kinematics(m, k, q, v)); R_world of the body turns it into the world frame
template <class S>
Vec3<S> geom_centre_velocity(const Model& m, const Kinematics<S>& k, int g);

// the velocity-aware margin of sphere geom g (see the top of this file):
// min(margin + speculative_time |v_centre|, max_margin), the centre's velocity from k.v
template <class S>
S sphere_margin(const Model& m, const ContactParams& p, const Kinematics<S>& k, int g);

// world pose of geom g: X_world[geom_body[g]] * (geom_rot, geom_pos)
template <class S>
Pose<S> geom_pose(const Model& m, const Kinematics<S>& k, int g);

// half extents of geom g's world axis-aligned bounding box at rotation R (world <- geom)
Vec3<double> geom_aabb_half_extents(const Model& m, int g, const Mat3<double>& R);

}  // namespace sim
