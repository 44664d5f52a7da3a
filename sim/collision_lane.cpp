#include "sim/collision_lane.h"

#include <cmath>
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
    : scalar(m, layout, p, res), pose(m.ngeom), near(m.ngeom) {
  for (int g : scalar.body_geoms) {
    const Vec3d& s = m.geom_size[g];
    const double r = m.geom_type[g] == GeomType::Box      ? std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
                     : m.geom_type[g] == GeomType::Sphere ? s[0]
                                                          : std::sqrt(s[0] * s[0] + s[1] * s[1]);
    reach = std::max(reach, r);
  }
}

void detect_contacts_lanes(const Model& m, const ContactLayout& layout, const ContactParams& p,
                           LaneCollisionWorkspace& ws, const Kinematics<Lane>& k, const Heightfield* const* fields,
                           Contact<Lane>* slots) {
  const CollisionWorkspace& cw = ws.scalar;
  for (int l = 0; l < kLaneWidth; ++l)
    if (std::fabs(fields[l]->res() - cw.res) > 1e-12 * cw.res || p.margin != cw.margin)
      throw std::invalid_argument("detect_contacts_lanes: workspace built for res " + std::to_string(cw.res) +
                                  ", margin " + std::to_string(cw.margin) + ", lane " + std::to_string(l) +
                                  " called with res " + std::to_string(fields[l]->res()) + ", margin " +
                                  std::to_string(p.margin));
  // sphere slots: the fast path in lanes; the slot always names its geom
  const int ns = int(layout.sphere_geoms.size());
  for (int s = 0; s < ns; ++s) {
    const int g = layout.sphere_geoms[s];
    const Pose<Lane> X = geom_pose(m, k, g);
    sphere_heightfield_contact_lanes(fields, cw.sphere_cells[s], X.p, Lane(m.geom_size[g][0]), Lane(p.margin),
                                     slots[s]);
    slots[s].body = LaneInt(m.geom_body[g]);
    slots[s].geom = LaneInt(g);
  }
  // body geoms: poses and the lowest point of each world AABB in lanes, and the xy box of them all
  const Lane big(1e30f);
  Lane x_lo = big, y_lo = big, x_hi = -big, y_hi = -big;
  for (int g : cw.body_geoms) {
    const Pose<Lane>& X = ws.pose[g] = geom_pose(m, k, g);
    const Vec3d& sz = m.geom_size[g];
    Lane ez;
    if (m.geom_type[g] == GeomType::Sphere) {
      ez = Lane(sz[0]);
    } else if (m.geom_type[g] == GeomType::Box) {
      ez = abs(X.R.m[6]) * Lane(sz[0]) + abs(X.R.m[7]) * Lane(sz[1]) + abs(X.R.m[8]) * Lane(sz[2]);
    } else {  // cylinder along the geom's z: |a_z| h + r sqrt(1 - a_z^2)
      const Lane az = X.R.m[8];
      ez = abs(az) * Lane(sz[1]) + Lane(sz[0]) * sqrt(max(Lane(0.0f), Lane(1.0f) - az * az));
    }
    ws.near[g] = X.p.z - ez;  // lowest point (z)
    x_lo = min(x_lo, X.p.x), x_hi = max(x_hi, X.p.x);
    y_lo = min(y_lo, X.p.y), y_hi = max(y_hi, X.p.y);
  }
  // per lane: the highest ground under the robot's body geoms (grown by their reach, the margin and
  // the slack); a geom whose lowest point is above it by more than margin + slack cannot touch
  // (the exact cull of fcl_geom_contacts would reject it too), so only the others leave the lanes
  const double grow = ws.reach + p.margin + kCullSlack;
  ws.culled = ws.fcl_calls = 0;
  FclWorkspace& f = *ws.scalar.fcl;
  for (int l = 0; l < kLaneWidth; ++l) {
    const Heightfield& hf = *fields[l];
    const double hi = cw.body_geoms.empty() ? 0.0
                                            : double(hf.height_range(x_lo[l] - grow, y_lo[l] - grow, x_hi[l] + grow,
                                                                     y_hi[l] + grow).hi);
    int nfound = 0;
    for (int g : cw.body_geoms) {
      if (double(ws.near[g][l]) - p.margin - kCullSlack > hi) {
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
    sort_deepest(f.found.data(), nfound);
    // lane l of the shared slots, as detect_contacts<float> fills them
    for (int s = 0; s < layout.body_slots; ++s) {
      Contact<Lane>& out = slots[ns + s];
      if (s < nfound) {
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
