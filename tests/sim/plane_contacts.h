// Test-side contact detection against one plane n . x = d: exact for spheres (one slot each) and box
// corners, cylinder caps sampled at 8 rim points; deepest candidates fill the shared body slots.
// The solver tests use it so that they do not depend on terrain detection (sim/collision.h).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/contact.h"
#include "sim/kinematics.h"
#include "sim/model.h"

namespace sim::test {

struct Plane {
  Vec3d n{0.0, 0.0, 1.0};  // unit normal, pointing out of the ground
  double d = 0.0;          // n . x = d on the surface
};

// the plane through the origin rising along +x at angle theta (rad): z = x tan(theta)
inline Plane incline(double theta) { return {{-std::sin(theta), 0.0, std::cos(theta)}, 0.0}; }

template <class S>
void plane_contacts(const Model& m, const ContactLayout& lay, double margin, const Kinematics<S>& k,
                    const Plane& pl, Contact<S>* slots) {
  const Vec3<S> n{S(pl.n[0]), S(pl.n[1]), S(pl.n[2])};
  auto world = [&](int g, const Vec3<S>& local) {
    const Pose<S>& X = k.X_world[m.geom_body[g]];
    const Mat3d& r = m.geom_rot[g];
    Vec3<S> gp{S(m.geom_pos[g][0]), S(m.geom_pos[g][1]), S(m.geom_pos[g][2])};
    Vec3<S> l{S(r[0]) * local.x + S(r[1]) * local.y + S(r[2]) * local.z,
              S(r[3]) * local.x + S(r[4]) * local.y + S(r[5]) * local.z,
              S(r[6]) * local.x + S(r[7]) * local.y + S(r[8]) * local.z};
    return transform_point(X, gp + l);
  };
  auto fill = [&](Contact<S>& c, int g, const Vec3<S>& x, S dist) {
    c.n = n;
    c.p = x - (dot(n, x) - S(pl.d)) * n;
    c.depth = -dist;
    c.body = m.geom_body[g];
    c.geom = g;
    c.active = dist < S(margin);
  };
  // sphere slots: the sphere's lowest point (a plane has no second face: the other slots inactive)
  for (size_t i = 0; i < lay.sphere_geoms.size(); ++i) {
    const int g = lay.sphere_geoms[i];
    const Vec3<S> c = world(g, zero3<S>());
    const S r = S(m.geom_size[g][0]);
    fill(slots[lay.sphere_slot(int(i))], g, c - r * n, dot(n, c) - S(pl.d) - r);
    for (int j = 1; j < lay.sphere_contacts; ++j) {
      Contact<S>& e = slots[lay.sphere_slot(int(i), j)];
      fill(e, g, c - r * n, dot(n, c) - S(pl.d) - r);
      e.active = false;
    }
  }
  // body slots: box corners and cylinder rim points within the margin, deepest first
  struct Cand {
    S dist;
    int g;
    Vec3<S> x;
  };
  std::vector<Cand> cand;
  for (int g = 0; g < m.ngeom; ++g) {
    const Vec3d& s = m.geom_size[g];
    std::vector<Vec3<S>> pts;
    if (m.geom_type[g] == GeomType::Box) {
      for (int c = 0; c < 8; ++c)
        pts.push_back({S((c & 1 ? 1 : -1) * s[0]), S((c & 2 ? 1 : -1) * s[1]), S((c & 4 ? 1 : -1) * s[2])});
    } else if (m.geom_type[g] == GeomType::Cylinder) {
      for (int cap = -1; cap <= 1; cap += 2)
        for (int a = 0; a < 8; ++a)
          pts.push_back({S(s[0] * std::cos(a * M_PI / 4)), S(s[0] * std::sin(a * M_PI / 4)), S(cap * s[1])});
    }
    for (const Vec3<S>& l : pts) {
      Vec3<S> x = world(g, l);
      S dist = dot(n, x) - S(pl.d);
      if (dist < S(margin)) cand.push_back({dist, g, x});
    }
  }
  std::sort(cand.begin(), cand.end(), [](const Cand& a, const Cand& b) { return a.dist < b.dist; });
  const int first = lay.sphere_slots;
  for (int i = 0; i < lay.body_slots; ++i) {
    Contact<S>& c = slots[first + i];
    if (i < int(cand.size())) {
      fill(c, cand[i].g, cand[i].x, cand[i].dist);
    } else {
      c = Contact<S>{zero3<S>(), n, S(0), -1, -1, false};
    }
  }
}

}  // namespace sim::test
