// The FCL path of contact detection: the robot's primitives against a local triangle patch of the
// heightfield, with FCL 0.7 (FCL has no heightfield shape).
//
// Per geom and call: the O(1) cull (Heightfield::may_be_within on the geom's world AABB grown by the
// margin), then the patch of cells x cells grid cells under the AABB (cells fixed per geom from its
// bounding radius, so the patch keeps its topology: its vertices are replaced, nothing is rebuilt),
// then:
// - boxes, cylinders: per patch triangle whose AABB meets the shape's (grown by the margin), the
//   contacts are the shape's feature points (box corners; per cylinder cap the rim point deepest
//   along the face normal) under the triangle's plane or above it by less than the margin, with
//   their projection along the face normal inside the triangle: n = face normal, depth = the
//   point's distance under the plane (< 0: a gap), p = its projection. Exact on planar ground
//   (flat, slopes, treads, risers). A triangle with no such point but with the shape's support
//   (its deepest feature) within the margin of its plane goes to FCL, against the triangle's
//   prism (the triangle extruded kPrismDepth down, an fcl::Convexd with its vertices updated in
//   place: the solid under the surface, as MuJoCo's hfield collider builds it): an edge of the
//   shape across the triangle, e.g. a shank on a stair edge. Support under the plane:
//   fcl::collide, GJK + EPA (GST_INDEP), FCL's EPA contact; otherwise (or no hit):
//   fcl::distance, a gap d < margin gives depth -d, n = (shape point - prism point) / d. FCL
//   contacts are kept when their normal is within 60 degrees of the face normal (EPA also
//   separates sideways through prism walls) and dropped when the triangle is coplanar with one
//   that gave feature contacts (that plane is covered exactly).
//   The prefilter (FclWorkspace::prefilter) skips FCL where it cannot change the result: on
//   triangles coplanar with a feature triangle (their contacts would be dropped), and where a
//   separating axis proves the prism further from the shape than margin + 0.1 mm (the prism's
//   wall normals, the box's face normals or the cylinder's axis, their cross products with the
//   prism's edges, the cylinder's radial direction to the triangle; FCL would find no contact
//   within the margin). Same contacts (tested on ANYmal D poses over every terrain), 5-10x fewer
//   FCL calls.
//   Why not FCL's contacts alone (measured by the flat and slope tests): per triangle or prism
//   FCL returns the minimal translation separating the shape from that one piece, which near the
//   rim of the contact patch leaves sideways through the piece's edge: a box corner 10 mm into a
//   slope got 3.2 mm, a cylinder lying 8 mm deep got 6.4 mm and normals 5-45 degrees off. With the
//   default libccd solver fcl::collide runs MPR, not even minimal (a box 5 mm into flat ground got
//   5.8 mm at 30 degrees off the vertical). FCL 0.7's conventions with GST_INDEP, read in
//   gjk_solver_indep-inl.h: the normal is EPA's, left in the shape's frame and pointing from the
//   shape into the prism (n_world = -R_shape normal); penetration_depth = -depth; pos = the
//   midpoint of the witness points, world frame (terrain point = pos + depth/2 n).
//   FCL is called only through its compiled entry points (fcl::collide, fcl::distance): its
//   header templates instantiated under Herd's AVX-512 flags answer wrongly (GJKSolver_indep::
//   shapeIntersect found no hit for a box 1 cm into a prism; libfcl's own collide() finds it).
// - spheres (the oracle of the fast path, and the FCL-only baseline): FCL 0.7's mesh-sphere
//   contact is unusable here (its sphereTriangleIntersect returns depth -(r - d), and on edges the
//   last edge within the radius rather than the nearest: a sphere 1 cm into flat ground got a
//   vertex 3 cm away and depth -0), so the sphere uses FCL's exact point-triangle projection
//   fcl::detail::Project::projectTriangle over the patch's triangles: the closest surface point,
//   signed by c.z < height(c.x, c.y), as in sim/collision.h.
// Merge rule (per geom): candidates sorted deepest first (stable: ties keep triangle order); a
// candidate within kMergeDistance of an already kept contact whose normal is within
// acos(kMergeNormalDot) of it is the same contact and is dropped; at most kMaxGeomContacts kept.
#pragma once
#include <fcl/fcl.h>

#include <memory>
#include <vector>

#include "sim/collision.h"

namespace sim {

inline constexpr double kMergeDistance = 0.01;   // m: contacts this close are one contact
inline constexpr double kMergeNormalDot = 0.9;   // ... when their normals agree this well
inline constexpr double kMinFaceNormalDot = 0.5; // EPA normals further than 60 deg from the face: dropped
inline constexpr int kMaxGeomContacts = 8;       // merged contacts kept per geom
inline constexpr double kPrismDepth = 1.0;       // m: triangle prisms reach this far below the surface

// one geom's FCL objects: the shape in the geom frame and its triangle patch (world coordinates)
struct FclGeomPatch {
  int cells = 0;                                       // patch cells per axis
  std::shared_ptr<fcl::CollisionGeometryd> shape;      // Boxd, Cylinderd or Sphered
  std::shared_ptr<fcl::Boxd> box;                      // the shape when a box
  std::shared_ptr<fcl::Cylinderd> cylinder;            // the shape when a cylinder
  std::vector<fcl::Vector3d> verts;                    // (cells + 1)^2 vertices, x fastest
  std::vector<fcl::Triangle> tris;                     // T0, T1 of each cell (sim/heightfield.h)
};

struct FclWorkspace {
  FclWorkspace(const Model& m, const ContactParams& p, double res);
  std::vector<FclGeomPatch> geom;             // by geom id
  std::vector<Vec3<double>> face_n;           // face normals of the current patch (max triangles)
  std::vector<Contact<double>> cand;          // candidates of one geom (9 max triangles + 1)
  std::vector<Contact<double>> fallback;      // EPA contacts of one geom (max triangles)
  std::vector<int> fallback_tri;              // their triangles
  std::vector<int> pending_tri;               // triangles for FCL of one geom (max triangles)
  std::vector<double> pending_deepest;        // their shape support's depth under the plane
  std::vector<char> tri_features;             // triangle gave feature-point contacts
  std::vector<Contact<double>> found;         // merged contacts of one detection call
  std::vector<char> keep_flag;                // scratch of keep_body_slots (found.size())
  std::vector<std::shared_ptr<std::vector<fcl::Vector3d>>> prism_verts;  // 6 per prism (max triangles)
  std::vector<std::unique_ptr<fcl::Convexd>> prisms;                     // the prisms over them
  fcl::CollisionRequestd creq;  // one contact, GST_INDEP (FCL's GJK + EPA)
  fcl::CollisionResultd cres;
  fcl::DistanceRequestd dreq;
  fcl::DistanceResultd dres;
  // the separation tests before each FCL call (false: every candidate prism goes to FCL, the
  // tests' reference; the contacts are the same)
  bool prefilter = true;
  long narrow_calls = 0;  // fcl::collide + fcl::distance calls so far (counted, never reset here)
  long narrow_skipped = 0;  // prisms the separation tests proved apart (FCL not called)
};

// FCL contacts of geom g at pose X (world <- geom) against hf, merged (rule above), deepest first;
// writes at most max_out to out. Returns the count, or -1 when the cull rejected the geom
// (cull = false skips the cull: the tests' reference). A sphere yields at most one contact, with
// the margin sphere_margin (its velocity-aware margin, <= p.max_margin; < 0: p.margin). Outside
// the grid the geom is clamped horizontally into it and its contacts shifted back (sim/collision.h).
int fcl_geom_contacts(const Model& m, const ContactParams& p, FclWorkspace& ws, int g, const Pose<double>& X,
                      const Heightfield& hf, bool cull, Contact<double>* out, int max_out,
                      double sphere_margin = -1.0);

// sorts contacts deepest first, stable, without allocating (n is small)
void sort_deepest(Contact<double>* c, int n);

// the shared body slots' priority rule: of the n merged contacts of all body geoms, keeps
// min(n, slots) in c[0, kept), deepest first, chosen in this order:
//   1. the deepest contact of the base (body 0: the task's termination reads it),
//   2. the deepest contact of every other touching body, deeper bodies first (rewards read
//      thigh and shank contacts per body),
//   3. the remaining contacts, deepest first.
// flag is scratch of n entries. Returns the kept count.
int keep_body_slots(Contact<double>* c, int n, int slots, char* flag);

// the FCL-only detection (oracle and benchmark baseline): as detect_contacts, but the sphere slots
// too come from fcl_geom_contacts (with the same velocity-aware margin, from k.v; a sphere's closest
// contact in its first slot, its other slots inactive); cull = false
// hands every geom to the narrow phase
void detect_contacts_fcl(const Model& m, const ContactLayout& layout, const ContactParams& p, CollisionWorkspace& ws,
                         const Kinematics<double>& k, const Heightfield& hf, Contact<double>* slots,
                         bool cull = true);

}  // namespace sim
