#include "sim/collision_lane.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sim/collision_fcl.h"

namespace sim {

namespace {

// float AABB of a lane pose vs the scalar path's double AABB of the same float pose: the pre-cull
// keeps this much more room than the exact cull (m)
constexpr double kCullSlack = 1e-3;

}  // namespace

LaneCollisionWorkspace::LaneCollisionWorkspace(const Model& m, const ContactLayout& layout, const ContactParams& p,
                                               double res)
    : scalar(m, layout, p, res), pose(m.ngeom), near_lanes(m.ngeom, 0) {
  // the reach of a body geom from its body's origin: |geom_pos| + its bounding radius
  for (int g : scalar.body_geoms) {
    const Vec3d& s = m.geom_size[g];
    const Vec3d& c = m.geom_pos[g];
    const double r = m.geom_type[g] == GeomType::Box      ? std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
                     : m.geom_type[g] == GeomType::Sphere ? s[0]
                                                          : std::sqrt(s[0] * s[0] + s[1] * s[1]);
    reach = std::max(reach, std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) + r);
  }
}

[[gnu::flatten]] void detect_contacts_lanes(const Model& m, const ContactLayout& layout, const ContactParams& p,
                           LaneCollisionWorkspace& ws, const Kinematics<Lane>& k, const Heightfield* const* fields,
                           Contact<Lane>* slots) {
  const CollisionWorkspace& cw = ws.scalar;
  for (int l = 0; l < kLaneWidth; ++l)
    if (std::fabs(fields[l]->res() - cw.res) > 1e-12 * cw.res || p.margin != cw.margin || p.max_margin != cw.max_margin)
      throw std::invalid_argument("detect_contacts_lanes: workspace built for res " + std::to_string(cw.res) +
                                  ", margin " + std::to_string(cw.margin) + ", lane " + std::to_string(l) +
                                  " called with res " + std::to_string(fields[l]->res()) + ", margin " +
                                  std::to_string(p.margin));
  // sphere slots: the fast path in lanes; the slot always names its geom
  const int ns = layout.sphere_slots;
  for (int s = 0; s < int(layout.sphere_geoms.size()); ++s) {
    const int g = layout.sphere_geoms[s];
    const Pose<Lane> X = geom_pose(m, k, g);
    Contact<Lane>* out = slots + layout.sphere_slot(s);
    sphere_heightfield_contacts_lanes(fields, cw.sphere_cells[s], X.p, Lane(m.geom_size[g][0]),
                                      sphere_margin(m, p, k, g), layout.sphere_contacts, out);
    // as the scalar path: a further slot names its body only in the lanes where it touches
    for (int j = 0; j < layout.sphere_contacts; ++j) {
      out[j].body = LaneInt(m.geom_body[g]);
      if (j > 0) where(!LaneInt::V::mask_type(out[j].active.m), out[j].body.v) = -1;
      out[j].geom = LaneInt(g);
    }
  }
  // per lane: the highest ground under the robot (the xy box of the body origins grown by the
  // geoms' reach, the margin and the slack), one O(1) pyramid query per lane
  const Lane big(1e30f);
  Lane x_lo = big, y_lo = big, x_hi = -big, y_hi = -big;
  for (int b = 0; b < m.nbody; ++b) {
    const Vec3<Lane>& o = k.X_world[b].p;
    x_lo = min(x_lo, o.x), x_hi = max(x_hi, o.x);
    y_lo = min(y_lo, o.y), y_hi = max(y_hi, o.y);
  }
  const double grow = ws.reach + p.margin + kCullSlack;
  Lane hi;
  for (int l = 0; l < kLaneWidth; ++l)
    hi.set(l, fields[l]->height_range(x_lo[l] - grow, y_lo[l] - grow, x_hi[l] + grow, y_hi[l] + grow).hi);
  // the pre-cull in lanes: a body geom whose world AABB's lowest point is above that ground by more
  // than margin + slack cannot touch (the exact cull of fcl_geom_contacts would reject it too); the
  // lanes where it may touch leave the lanes for FCL
  const Lane clearance(p.margin + kCullSlack);
  for (int g : cw.body_geoms) {
    const Pose<Lane>& Xb = k.X_world[m.geom_body[g]];
    const Mat3d& G = m.geom_rot[g];
    const Vec3d& gp = m.geom_pos[g];
    // the world z row of the geom's rotation and its centre's z
    Lane r2[3];
    for (int c = 0; c < 3; ++c)
      r2[c] = Xb.R.m[6] * Lane(G[c]) + Xb.R.m[7] * Lane(G[3 + c]) + Xb.R.m[8] * Lane(G[6 + c]);
    const Lane pz = Xb.p.z + Xb.R.m[6] * Lane(gp[0]) + Xb.R.m[7] * Lane(gp[1]) + Xb.R.m[8] * Lane(gp[2]);
    const Vec3d& sz = m.geom_size[g];
    Lane ez;
    if (m.geom_type[g] == GeomType::Sphere) {
      ez = Lane(sz[0]);
    } else if (m.geom_type[g] == GeomType::Box) {
      ez = abs(r2[0]) * Lane(sz[0]) + abs(r2[1]) * Lane(sz[1]) + abs(r2[2]) * Lane(sz[2]);
    } else {  // cylinder along the geom's z: |a_z| h + r sqrt(1 - a_z^2)
      ez = abs(r2[2]) * Lane(sz[1]) + Lane(sz[0]) * sqrt(max(Lane(0.0f), Lane(1.0f) - r2[2] * r2[2]));
    }
    const LaneMask may = pz - ez - clearance <= hi;
    std::uint32_t bits = 0;
    if (any_of(may)) {
      for (int l = 0; l < kLaneWidth; ++l) bits |= std::uint32_t(may[l]) << l;
      ws.pose[g] = geom_pose(m, k, g);  // the scalar path's float pose, exactly
    }
    ws.near_lanes[g] = bits;
  }
  ws.culled = ws.fcl_calls = 0;
  FclWorkspace& f = *ws.scalar.fcl;
  for (int l = 0; l < kLaneWidth; ++l) {
    const Heightfield& hf = *fields[l];
    int nfound = 0;
    for (int g : cw.body_geoms) {
      if (!((ws.near_lanes[g] >> l) & 1u)) {
        ++ws.culled;
        continue;
      }
      // the scalar path's body geom: its float pose in double, FCL with the exact cull
      const Pose<Lane>& Xs = ws.pose[g];
      Pose<double> X;
      for (int i = 0; i < 9; ++i) X.R.m[i] = double(Xs.R.m[i][l]);
      X.p = {double(Xs.p.x[l]), double(Xs.p.y[l]), double(Xs.p.z[l])};
      const int room = int(f.found.size()) - nfound;
      const int got = fcl_geom_contacts(m, p, f, g, X, hf, true, f.found.data() + nfound, room);
      ws.culled += got < 0;
      ws.fcl_calls += got >= 0;
      nfound += std::max(got, 0);
    }
    const int kept = keep_body_slots(f.found.data(), nfound, layout.body_slots, f.keep_flag.data());
    // lane l of the shared slots, as detect_contacts<float> fills them
    for (int s = 0; s < layout.body_slots; ++s) {
      Contact<Lane>& out = slots[ns + s];
      if (s < kept) {
        const Contact<double>& c = f.found[s];
        out.p.x.set(l, float(c.p.x)), out.p.y.set(l, float(c.p.y)), out.p.z.set(l, float(c.p.z));
        out.n.x.set(l, float(c.n.x)), out.n.y.set(l, float(c.n.y)), out.n.z.set(l, float(c.n.z));
        out.depth.set(l, float(c.depth));
        out.body.set(l, c.body);
        out.geom.set(l, c.geom);
        out.active.set(l, true);
      } else {
        out.p.x.set(l, 0.0f), out.p.y.set(l, 0.0f), out.p.z.set(l, 0.0f);
        out.n.x.set(l, 0.0f), out.n.y.set(l, 0.0f), out.n.z.set(l, 1.0f);
        out.depth.set(l, 0.0f);
        out.body.set(l, -1);
        out.geom.set(l, -1);
        out.active.set(l, false);
      }
    }
  }
}

}  // namespace sim
