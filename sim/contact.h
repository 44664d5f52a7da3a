// Contacts as detection hands them to the solver: fixed slots per env, one mask per slot.
//
// Slots: every sphere geom of the Model (ANYmal D: the four feet) owns `sphere_contacts` slots
// (default 4), filled by the sphere-vs-heightfield fast path: the closest surface point, then the
// further faces of a concave corner or edge (sim/collision.h); the other primitives (boxes, cylinders of the base, thighs,
// shanks) share `body_slots` slots, filled by FCL for the shapes that survive the height cull
// (the base's deepest first, then each body's deepest, then the deepest of the rest: keep_body_slots
// in sim/collision_fcl.h). The count is fixed per Model so that a SIMD lane type (one lane = one env) can
// hold every env's contacts in the same layout.
#pragma once
#include <vector>

#include "sim/model.h"
#include "sim/scalar.h"
#include "sim/spatial.h"

namespace sim {

// the body id type of a slot over S: int for the scalar paths; a lane type holds one id per lane
// (a block's shared body slots hold different bodies in different lanes), see sim/lane.h
template <class S>
struct BodyIdOf {
  using type = int;
};
template <class S>
using BodyId = typename BodyIdOf<S>::type;

// the int id's queries; a lane id type overloads them lane-wise (sim/lane.h). -1 is "no body".
inline bool any_body(int b) { return b >= 0; }   // some lane holds a body
inline bool all_body(int b) { return b >= 0; }   // every lane holds a body
inline bool has_body(int b) { return b >= 0; }   // the mask of the lanes holding a body
inline bool is_body(int b, int x) { return b == x; }  // the mask of the lanes holding body x
// f(body, mask) once per distinct body id >= 0 present, with the mask of the lanes holding it
template <class F>
inline void for_each_body(int b, F&& f) {
  if (b >= 0) f(b, true);
}

// detection settings (part of the simulation config)
// the most slots per sphere geom (ContactParams::sphere_contacts)
inline constexpr int kMaxSphereContacts = 4;

struct ContactParams {
  double margin = 0.01;  // m: contacts are generated while the gap is below this (speculative)
  // velocity-aware speculative margin of the sphere slots (feet): a sphere whose centre moves at
  // speed |v| gets the margin min(margin + speculative_time |v|, max_margin), so a foot that can
  // reach the ground within a step already has its (speculative) contact; max_margin sizes the fast
  // path's block of cells (sim/collision.h)
  double speculative_time = 0.01;  // s (two 5 ms steps: the speed also changes within a step)
  double max_margin = 0.05;        // m, >= margin
  int body_slots = 8;    // slots shared by the non-sphere primitives, per env
  // slots per sphere geom (1 to 4): 1 = the closest surface point only; each further slot the
  // closest point of one more non-coplanar face of a concave corner (a foot in a hollow or at a stair
  // riser's foot). 4: on level 3 rough ground a foot sphere in a hollow where several facets meet is
  // held by each of them (before PGS's sliding diagonal: the deepest foot over 4e4 / 1e5 random-action
  // env-steps 1.76 / 1.96 cm, against 2.02 / 1.96 with 3 and 2.03 / 2.53 with 2; after it 0.84 cm at
  // 1e5 with 4: tests/sim/robustness_test.cpp); on a plane the further slots stay empty and cost no
  // solver rows (the same trajectories bit for bit)
  int sphere_contacts = 4;
};

// one contact slot
template <class S>
struct Contact {
  Vec3<S> p;       // contact point on the terrain surface, world frame
  Vec3<S> n;       // unit normal, world frame, from the terrain toward the body
  S depth;         // penetration along n, m: > 0 penetrating, < 0 a gap within the margin
  BodyId<S> body = BodyId<S>(-1);  // moving body of the primitive (-1: slot empty), per lane
  BodyId<S> geom = BodyId<S>(-1);  // geom id of the primitive, per lane
  Mask<S> active;  // slot holds a contact
};

// the slot layout of a Model: sphere geoms first (fixed, sphere_contacts consecutive slots each:
// sphere s's contact j in slot sphere_slot(s, j)), then the shared body slots
struct ContactLayout {
  explicit ContactLayout(const Model& m, const ContactParams& p = {});
  std::vector<int> sphere_geoms;  // geom id of each sphere, in geom order
  int sphere_contacts = 1;        // slots per sphere
  int sphere_slots = 0;           // sphere_geoms.size() * sphere_contacts: the first body slot
  int body_slots = 0;             // shared slots after the sphere slots
  int nslot = 0;                  // sphere_slots + body_slots
  int sphere_slot(int s, int j = 0) const { return s * sphere_contacts + j; }
};

}  // namespace sim
