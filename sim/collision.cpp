#include "sim/collision.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/collision_fcl.h"
#include "sim/collision_lane.h"

namespace sim {

namespace {

// largest sphere block handled by the fast path (stack buffers of (cells + 1)^2 heights)
constexpr int kMaxSphereCells = 8;

// below this distance of the centre to the surface the normal is the closest face's normal
template <class S> S normal_eps();
template <> double normal_eps<double>() { return 1e-9; }
template <> float normal_eps<float>() { return 1e-5f; }

template <class S>
Vec3<S> normalize_or(const Vec3<S>& a, const Vec3<S>& fallback) {
  const S len = sqrt(dot(a, a));
  const Mask<S> ok = len > tiny<S>();
  const S inv = S(1) / max(len, tiny<S>());
  return {select(ok, a.x * inv, fallback.x), select(ok, a.y * inv, fallback.y), select(ok, a.z * inv, fallback.z)};
}

template <class S>
Vec3<S> select3(const Mask<S>& m, const Vec3<S>& a, const Vec3<S>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// closest point of segment [a, b] to q: a + t (b - a), t = clamp((q - a).(b - a) / |b - a|^2, 0, 1)
template <class S>
Vec3<S> closest_on_segment(const Vec3<S>& a, const Vec3<S>& b, const Vec3<S>& q) {
  const Vec3<S> ab = b - a;
  const S t = min(max(dot(q - a, ab) / dot(ab, ab), S(0)), S(1));
  return a + t * ab;
}

// the running closest feature: squared distance, point, face normal of its triangle
template <class S>
struct Closest {
  S d2;
  Vec3<S> p;
  Vec3<S> nf;
};

// closest point of triangle (a, b, c) (counter-clockwise from above) to q.
// On the face when q's projection onto the plane is inside (tested in the x-y plane, which the
// non-vertical triangle covers one-to-one, by the signs of the edge cross products), otherwise the
// closest of the three edge points (Ericson 2005, Real-Time Collision Detection, 5.1.5, as selects).
template <class S>
Closest<S> triangle_closest(const Vec3<S>& a, const Vec3<S>& b, const Vec3<S>& c, const Vec3<S>& q) {
  const Vec3<S> nf = normalize_or(cross(b - a, c - a), Vec3<S>{S(0), S(0), S(1)});
  const S sd = dot(q - a, nf);
  const Vec3<S> proj = q - sd * nf;
  // 2-D edge functions of the projection (>= 0 inside for a counter-clockwise triangle)
  const S e0 = (b.x - a.x) * (proj.y - a.y) - (b.y - a.y) * (proj.x - a.x);
  const S e1 = (c.x - b.x) * (proj.y - b.y) - (c.y - b.y) * (proj.x - b.x);
  const S e2 = (a.x - c.x) * (proj.y - c.y) - (a.y - c.y) * (proj.x - c.x);
  const Mask<S> inside = (e0 >= S(0)) & (e1 >= S(0)) & (e2 >= S(0));
  // boundary: the closest of the three edge points
  Vec3<S> pe = closest_on_segment(a, b, q);
  Vec3<S> d = q - pe;
  S de2 = dot(d, d);
  const Vec3<S> p1 = closest_on_segment(b, c, q);
  d = q - p1;
  const S d12 = dot(d, d);
  Mask<S> closer = d12 < de2;
  pe = select3(closer, p1, pe);
  de2 = select(closer, d12, de2);
  const Vec3<S> p2 = closest_on_segment(c, a, q);
  d = q - p2;
  const S d22 = dot(d, d);
  closer = d22 < de2;
  pe = select3(closer, p2, pe);
  de2 = select(closer, d22, de2);
  return {select(inside, sd * sd, de2), select3(inside, proj, pe), nf};
}

// fold t into best where it is strictly closer (ties keep the earlier triangle) and ok holds
template <class S>
void fold_closest(const Closest<S>& t, const Mask<S>& ok, Closest<S>& best) {
  const Mask<S> better = ok & (t.d2 < best.d2);
  best.d2 = select(better, t.d2, best.d2);
  best.p = select3(better, t.p, best.p);
  best.nf = select3(better, t.nf, best.nf);
}

// every triangle of the cells x cells block (corner heights h, (cells + 1)^2 row-major, in the
// block frame at its first vertex, height z0 there): each one's closest feature to q into tri
// (2 cells^2 entries, T0 then T1 of each cell), the closest of all into best (fixed loop counts)
template <class S>
void block_closest(int cells, const S* h, const S& z0, const S& sres, const Vec3<S>& q, Closest<S>* tri,
                   Closest<S>& best) {
  const int nv = cells + 1;
  best = {S(1e30), zero3<S>(), Vec3<S>{S(0), S(0), S(1)}};
  for (int b = 0; b < cells; ++b)
    for (int a = 0; a < cells; ++a) {
      const S xa = S(a) * sres, xb = S(a + 1) * sres, ya = S(b) * sres, yb = S(b + 1) * sres;
      const Vec3<S> v00{xa, ya, h[b * nv + a] - z0}, v10{xb, ya, h[b * nv + a + 1] - z0};
      const Vec3<S> v01{xa, yb, h[(b + 1) * nv + a] - z0}, v11{xb, yb, h[(b + 1) * nv + a + 1] - z0};
      Closest<S>* t = tri + 2 * (b * cells + a);
      t[0] = triangle_closest(v00, v10, v11, q);  // T0
      fold_closest(t[0], Mask<S>(true), best);
      t[1] = triangle_closest(v00, v11, v01, q);  // T1
      fold_closest(t[1], Mask<S>(true), best);
    }
}

// a further face of a concave corner or edge (slot j >= 1): the closest of the triangles whose face
// is not coplanar with any of the faces before it (n . n_i < cos 5 deg), whose closest point lies
// farther than kSecondMerge from theirs and above each of their face planes (a concave corner: on a
// flat or convex patch nothing qualifies, d2 stays 1e30)
constexpr double kSecondCos = 0.9961946980917455;  // cos(5 deg)
constexpr double kSecondMerge = 1e-3;              // m
constexpr double kSecondAbove = 1e-5;              // m
// ok[t] &= "triangle t may follow face": not coplanar with it, its closest point farther than
// kSecondMerge from the face's and above the face's plane (each slot narrows the candidates once)
template <class S>
void narrow_candidates(int ntri, const Closest<S>* tri, const Closest<S>& face, Mask<S>* ok) {
  for (int t = 0; t < ntri; ++t) {
    const Vec3<S> dp = tri[t].p - face.p;
    ok[t] = ok[t] & (dot(tri[t].nf, face.nf) < S(kSecondCos)) & (dot(dp, dp) > S(kSecondMerge * kSecondMerge)) &
            (dot(dp, face.nf) > S(kSecondAbove));
  }
}

// the closest of the candidate triangles (d2 1e30 where there is none)
template <class S>
Closest<S> next_closest(int ntri, const Closest<S>* tri, const Mask<S>* ok, const Closest<S>& first) {
  Closest<S> next{S(1e30), first.p, first.nf};
  for (int t = 0; t < ntri; ++t) fold_closest(tri[t], ok[t], next);
  return next;
}

template <class S>
void feature_contact(const Closest<S>& f, const Vec3<S>& q, const Mask<S>& below, const S& r, const S& margin,
                     const S& x0, const S& y0, const S& z0, const S& sx, const S& sy, Contact<S>& out);

// the slots after the first: each further face's contact while the centre is above the surface
// (outside the solid every surface point p bounds |c - p| >= r: depth = r - |c - p|); a centre under
// the surface is the first slot's alone (as with one slot). Where there is no further face (or the
// centre is under the surface): inactive with depth 0, point 0, normal +z (a cleared slot); a slot
// without a face leaves no face for the slots after it either
template <class S>
void further_contacts(const Closest<S>* tri, int ntri, const Closest<S>& first, int n, const Vec3<S>& q,
                      const Mask<S>& below, const S& r, const S& margin, const S& x0, const S& y0, const S& z0,
                      const S& sx, const S& sy, Contact<S>* out) {
  Mask<S> ok[2 * kMaxSphereCells * kMaxSphereCells];
  for (int t = 0; t < ntri; ++t) ok[t] = Mask<S>(true);
  Closest<S> face = first;
  Mask<S> found = !below;
  for (int j = 1; j < n; ++j) {
    narrow_candidates(ntri, tri, face, ok);
    face = next_closest(ntri, tri, ok, first);
    found = found & (face.d2 < S(1e29));
    feature_contact(face, q, below, r, margin, x0, y0, z0, sx, sy, out[j]);
    out[j].active = out[j].active & found;
    out[j].depth = select(found, out[j].depth, S(0));
    out[j].p = select3(found, out[j].p, zero3<S>());
    out[j].n = select3(found, out[j].n, Vec3<S>{S(0), S(0), S(1)});
  }
}

// the slot of a closest feature f (block frame at (x0, y0, z0), the centre at q; below: the centre
// is under the surface; (sx, sy): the shift back of a centre clamped into the grid)
//   d = sign |q - p|, depth = r - d, n = sign (q - p) / |q - p| (the face normal when |q - p| ~ 0)
template <class S>
void feature_contact(const Closest<S>& f, const Vec3<S>& q, const Mask<S>& below, const S& r, const S& margin,
                     const S& x0, const S& y0, const S& z0, const S& sx, const S& sy, Contact<S>& out) {
  // below: the sign of d (the first contact: the centre under the surface; the second: the centre
  // under its own face's plane)
  const S dist = sqrt(f.d2);
  const S sign = select(below, S(-1), S(1));
  const Vec3<S> away = q - f.p;
  const S inv = S(1) / max(dist, tiny<S>());
  const Vec3<S> n_dir{sign * away.x * inv, sign * away.y * inv, sign * away.z * inv};
  out.n = select3(dist > normal_eps<S>(), n_dir, f.nf);
  out.depth = r - sign * dist;
  out.p = {f.p.x + x0 + sx, f.p.y + y0 + sy, f.p.z + z0};
  out.active = out.depth > -margin;
}

// the lane-specific step: first cell of the block along one axis and the corner heights of the
// block, (cells + 1)^2 floats, row-major (x fastest)
// (clamped in double before the conversion: a NaN coordinate gives block 0, +-inf the border)
int block_start(double coord_min, double origin, double inv_res, int ncell, int cells) {
  return int(hf_detail::clamp_index(std::floor((coord_min - origin) * inv_res), 0.0, double(ncell - cells)));
}

}  // namespace

int sphere_block_cells(double r, double margin, double res) {
  if (!(r > 0.0) || !(margin >= 0.0) || !(res > 0.0))
    throw std::invalid_argument("sphere_block_cells: need r > 0, margin >= 0, res > 0, got r " +
                                std::to_string(r) + ", margin " + std::to_string(margin) + ", res " +
                                std::to_string(res));
  const int cells = int(std::ceil(2.0 * (r + margin) / res - 1e-12)) + 1;
  if (cells > kMaxSphereCells)
    throw std::invalid_argument("sphere radius " + std::to_string(r) + " + margin " + std::to_string(margin) +
                                " spans " + std::to_string(cells) + " cells of " + std::to_string(res) +
                                " m, more than the fast path's " + std::to_string(kMaxSphereCells));
  return cells;
}

template <class S>
void sphere_heightfield_contacts(const Heightfield& hf, int cells, const Vec3<S>& c_in, const S& r, const S& margin,
                                 int n, Contact<S>* out) {
  if (n < 1 || n > kMaxSphereContacts || cells < 1 || cells > kMaxSphereCells)
    throw std::invalid_argument("sphere_heightfield_contacts: need 1.." + std::to_string(kMaxSphereContacts) +
                                " contacts and 1.." + std::to_string(kMaxSphereCells) + " cells, got " +
                                std::to_string(n) + " and " + std::to_string(cells));
  const double res = hf.res();
  const double inv_res = 1.0 / res;
  // beyond the grid the surface is the border continued: the contact of the centre clamped into
  // the grid, shifted back (hf_detail::clamp keeps NaN)
  const S cx = hf_detail::clamp(c_in.x, S(hf.origin_x()), S(hf.origin_x() + hf.size_x()));
  const S cy = hf_detail::clamp(c_in.y, S(hf.origin_y()), S(hf.origin_y() + hf.size_y()));
  const Vec3<S> c{cx, cy, c_in.z};
  // block of cells overlapping [c - r - margin, c + r + margin] in x and y (lane-specific: indices
  // and the gather of the corner heights)
  const int i0 = block_start(double(c.x - r - margin), hf.origin_x(), inv_res, hf.nx() - 1, cells);
  const int j0 = block_start(double(c.y - r - margin), hf.origin_y(), inv_res, hf.ny() - 1, cells);
  S h[(kMaxSphereCells + 1) * (kMaxSphereCells + 1)];
  const int nv = cells + 1;
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nv; ++a) h[b * nv + a] = S(hf.at(i0 + a, j0 + b));
  // local frame at the block's first vertex (keeps float precise far from the origin)
  const S x0 = S(hf.origin_x() + i0 * res), y0 = S(hf.origin_y() + j0 * res), z0 = h[0];
  const Vec3<S> q{c.x - x0, c.y - y0, c.z - z0};
  Closest<S> tri[2 * kMaxSphereCells * kMaxSphereCells];
  Closest<S> best;
  block_closest(cells, h, z0, S(res), q, tri, best);
  // signed distance: negative when the centre is below the surface
  const Mask<S> below = c.z < hf.height(c.x, c.y);
  const S sx = c_in.x - cx, sy = c_in.y - cy;
  feature_contact(best, q, below, r, margin, x0, y0, z0, sx, sy, out[0]);
  further_contacts(tri, 2 * cells * cells, best, n, q, below, r, margin, x0, y0, z0, sx, sy, out);
}

template <class S>
void sphere_heightfield_contact(const Heightfield& hf, int cells, const Vec3<S>& c, const S& r, const S& margin,
                                Contact<S>& out) {
  sphere_heightfield_contacts(hf, cells, c, r, margin, 1, &out);
}

template <class S>
Vec3<S> geom_centre_velocity(const Model& m, const Kinematics<S>& k, int g) {
  // v_lin + omega x r (Featherstone 2008, 2.2), the body's spatial velocity in its own frame
  const Motion<S>& v = k.v[m.geom_body[g]];
  const Vec3<S> r{S(m.geom_pos[g][0]), S(m.geom_pos[g][1]), S(m.geom_pos[g][2])};
  return v.lin + cross(v.ang, r);
}

template <class S>
S sphere_margin(const Model& m, const ContactParams& p, const Kinematics<S>& k, int g) {
  // |.| of the centre velocity is frame-free
  const Vec3<S> vc = geom_centre_velocity(m, k, g);
  return min(S(p.margin) + S(p.speculative_time) * sqrt(dot(vc, vc)), S(p.max_margin));
}

template <class S>
Pose<S> geom_pose(const Model& m, const Kinematics<S>& k, int g) {
  Pose<S> local;
  for (int i = 0; i < 9; ++i) local.R.m[i] = S(m.geom_rot[g][i]);
  local.p = {S(m.geom_pos[g][0]), S(m.geom_pos[g][1]), S(m.geom_pos[g][2])};
  return k.X_world[m.geom_body[g]] * local;
}

Vec3<double> geom_aabb_half_extents(const Model& m, int g, const Mat3<double>& R) {
  const Vec3d& s = m.geom_size[g];
  switch (m.geom_type[g]) {
    case GeomType::Sphere:
      return {s[0], s[0], s[0]};
    case GeomType::Box: {
      double e[3];
      for (int i = 0; i < 3; ++i) e[i] = std::fabs(R(i, 0)) * s[0] + std::fabs(R(i, 1)) * s[1] + std::fabs(R(i, 2)) * s[2];
      return {e[0], e[1], e[2]};
    }
    case GeomType::Cylinder: {
      // axis a = R e_z: extent |a_i| h + r sqrt(1 - a_i^2)
      double e[3];
      for (int i = 0; i < 3; ++i) {
        const double a = R(i, 2);
        e[i] = std::fabs(a) * s[1] + s[0] * std::sqrt(std::max(0.0, 1.0 - a * a));
      }
      return {e[0], e[1], e[2]};
    }
  }
  throw std::invalid_argument("geom_aabb_half_extents: unknown type of geom " + m.geom_name[g]);
}

CollisionWorkspace::CollisionWorkspace(const Model& m, const ContactLayout& layout, const ContactParams& p, double res_)
    : res(res_), margin(p.margin), max_margin(p.max_margin) {
  if (!(res_ > 0.0)) throw std::invalid_argument("CollisionWorkspace: resolution must be > 0, got " + std::to_string(res_));
  if (!(p.margin >= 0.0) || !std::isfinite(p.margin))
    throw std::invalid_argument("contact.margin must be a finite number >= 0, got " + std::to_string(p.margin));
  if (!(p.max_margin >= p.margin) || !std::isfinite(p.max_margin))
    throw std::invalid_argument("contact.max_margin must be finite and >= contact.margin (" + std::to_string(p.margin) +
                                "), got " + std::to_string(p.max_margin));
  if (!(p.speculative_time >= 0.0) || !std::isfinite(p.speculative_time))
    throw std::invalid_argument("contact.speculative_time must be a finite number >= 0, got " +
                                std::to_string(p.speculative_time));
  std::vector<bool> has_slot(m.ngeom, false);
  for (int g : layout.sphere_geoms) {
    sphere_cells.push_back(sphere_block_cells(m.geom_size[g][0], p.max_margin, res_));
    has_slot[g] = true;
  }
  for (int g = 0; g < m.ngeom; ++g)
    if (!has_slot[g]) body_geoms.push_back(g);
  fcl = std::make_unique<FclWorkspace>(m, p, res_);
}

CollisionWorkspace::~CollisionWorkspace() = default;
CollisionWorkspace::CollisionWorkspace(CollisionWorkspace&&) noexcept = default;
CollisionWorkspace& CollisionWorkspace::operator=(CollisionWorkspace&&) noexcept = default;

void check_workspace(const CollisionWorkspace& ws, const ContactParams& p, const Heightfield& hf) {
  if (std::fabs(hf.res() - ws.res) > 1e-12 * ws.res || p.margin != ws.margin || p.max_margin != ws.max_margin)
    throw std::invalid_argument("detect_contacts: workspace built for res " + std::to_string(ws.res) + ", margin " +
                                std::to_string(ws.margin) + ", max_margin " + std::to_string(ws.max_margin) +
                                ", called with res " + std::to_string(hf.res()) + ", margin " +
                                std::to_string(p.margin) + ", max_margin " + std::to_string(p.max_margin));
}

template <class S>
void detect_contacts(const Model& m, const ContactLayout& layout, const ContactParams& p, CollisionWorkspace& ws,
                     const Kinematics<S>& k, const Heightfield& hf, Contact<S>* slots) {
  check_workspace(ws, p, hf);
  // sphere slots: the fast path; the slot always names its geom, active says whether it touches
  const int ns = layout.sphere_slots;
  for (int s = 0; s < int(layout.sphere_geoms.size()); ++s) {
    const int g = layout.sphere_geoms[s];
    const Pose<S> X = geom_pose(m, k, g);
    Contact<S>* out = slots + layout.sphere_slot(s);
    sphere_heightfield_contacts(hf, ws.sphere_cells[s], X.p, S(m.geom_size[g][0]), sphere_margin(m, p, k, g),
                                layout.sphere_contacts, out);
    // the first slot always names its body; a further slot only while it touches (the solver
    // skips bodiless slots: no rows for an absent further face)
    for (int j = 0; j < layout.sphere_contacts; ++j) {
      out[j].body = j == 0 || out[j].active ? m.geom_body[g] : -1;
      out[j].geom = g;
    }
  }
  // body slots: FCL in double on the geoms that survive the cull, deepest merged contacts first
  FclWorkspace& f = *ws.fcl;
  ws.culled = ws.fcl_calls = 0;
  int nfound = 0;
  for (int g : ws.body_geoms) {
    const Pose<S> Xs = geom_pose(m, k, g);
    Pose<double> X;
    for (int i = 0; i < 9; ++i) X.R.m[i] = double(Xs.R.m[i]);
    X.p = {double(Xs.p.x), double(Xs.p.y), double(Xs.p.z)};
    const int room = int(f.found.size()) - nfound;
    const int got = fcl_geom_contacts(m, p, f, g, X, hf, true, f.found.data() + nfound, room);
    ws.culled += got < 0;
    ws.fcl_calls += got >= 0;
    nfound += std::max(got, 0);
  }
  ws.body_found = nfound;
  const int kept = keep_body_slots(f.found.data(), nfound, layout.body_slots, f.keep_flag.data());
  for (int s = 0; s < layout.body_slots; ++s) {
    Contact<S>& out = slots[ns + s];
    if (s < kept) {
      const Contact<double>& c = f.found[s];
      out.p = {S(c.p.x), S(c.p.y), S(c.p.z)};
      out.n = {S(c.n.x), S(c.n.y), S(c.n.z)};
      out.depth = S(c.depth);
      out.body = c.body;
      out.geom = c.geom;
      out.active = Mask<S>(true);
    } else {
      out.p = zero3<S>();
      out.n = {S(0), S(0), S(1)};
      out.depth = S(0);
      out.body = out.geom = -1;
      out.active = Mask<S>(false);
    }
  }
}

template void sphere_heightfield_contacts<double>(const Heightfield&, int, const Vec3<double>&, const double&,
                                                  const double&, int, Contact<double>*);
template void sphere_heightfield_contacts<float>(const Heightfield&, int, const Vec3<float>&, const float&,
                                                 const float&, int, Contact<float>*);
template void sphere_heightfield_contact<double>(const Heightfield&, int, const Vec3<double>&, const double&,
                                                 const double&, Contact<double>&);
template void sphere_heightfield_contact<float>(const Heightfield&, int, const Vec3<float>&, const float&,
                                                const float&, Contact<float>&);
template Vec3<double> geom_centre_velocity<double>(const Model&, const Kinematics<double>&, int);
template Vec3<float> geom_centre_velocity<float>(const Model&, const Kinematics<float>&, int);
template double sphere_margin<double>(const Model&, const ContactParams&, const Kinematics<double>&, int);
template float sphere_margin<float>(const Model&, const ContactParams&, const Kinematics<float>&, int);
template Pose<double> geom_pose<double>(const Model&, const Kinematics<double>&, int);
template Pose<float> geom_pose<float>(const Model&, const Kinematics<float>&, int);
template void detect_contacts<double>(const Model&, const ContactLayout&, const ContactParams&, CollisionWorkspace&,
                                      const Kinematics<double>&, const Heightfield&, Contact<double>*);
template void detect_contacts<float>(const Model&, const ContactLayout&, const ContactParams&, CollisionWorkspace&,
                                     const Kinematics<float>&, const Heightfield&, Contact<float>*);

// ---- lanes (sim/collision_lane.h): the sphere fast path for a block, lane l on its own field ----

namespace {
template <> Lane normal_eps<Lane>() { return Lane(normal_eps<float>()); }
}  // namespace

// sphere_heightfield_contact<float> per lane, with the lane-specific steps (block indices, the
// field's origin, the corner heights, the inside/below test) done per lane on that lane's field
// and the triangle folding in lanes: the same float operations in the same order as the scalar path
[[gnu::flatten]] void sphere_heightfield_contacts_lanes(const Heightfield* const* hf, int cells, const Vec3<Lane>& c_in,
                                                        const Lane& r, const Lane& margin, int n, Contact<Lane>* out) {
  using S = Lane;
  if (n < 1 || n > kMaxSphereContacts || cells < 1 || cells > kMaxSphereCells)
    throw std::invalid_argument("sphere_heightfield_contacts_lanes: need 1.." + std::to_string(kMaxSphereContacts) +
                                " contacts and 1.." + std::to_string(kMaxSphereCells) + " cells, got " +
                                std::to_string(n) + " and " + std::to_string(cells));
  const int nv = cells + 1;
  S h[(kMaxSphereCells + 1) * (kMaxSphereCells + 1)];
  S x0, y0, sres;
  Mask<S> below;
  // beyond the grid: the centre clamped into lane l's field, the point shifted back (as the scalar)
  Vec3<S> c = c_in;
  for (int l = 0; l < kLaneWidth; ++l) {
    const Heightfield& f = *hf[l];
    c.x.set(l, hf_detail::clamp(c_in.x[l], float(f.origin_x()), float(f.origin_x() + f.size_x())));
    c.y.set(l, hf_detail::clamp(c_in.y[l], float(f.origin_y()), float(f.origin_y() + f.size_y())));
  }
  const S lo_x = c.x - r - margin, lo_y = c.y - r - margin;
  for (int l = 0; l < kLaneWidth; ++l) {
    const Heightfield& f = *hf[l];
    const double res = f.res(), inv_res = 1.0 / res;
    const int i0 = block_start(double(lo_x[l]), f.origin_x(), inv_res, f.nx() - 1, cells);
    const int j0 = block_start(double(lo_y[l]), f.origin_y(), inv_res, f.ny() - 1, cells);
    for (int b = 0; b < nv; ++b)
      for (int a = 0; a < nv; ++a) h[b * nv + a].set(l, f.at(i0 + a, j0 + b));
    x0.set(l, float(f.origin_x() + i0 * res));
    y0.set(l, float(f.origin_y() + j0 * res));
    sres.set(l, float(res));
    below.set(l, c.z[l] < f.height(c.x[l], c.y[l]));
  }
  const S z0 = h[0];
  const Vec3<S> q{c.x - x0, c.y - y0, c.z - z0};
  Closest<S> tri[2 * kMaxSphereCells * kMaxSphereCells];
  Closest<S> best;
  block_closest(cells, h, z0, sres, q, tri, best);
  const S sx = c_in.x - c.x, sy = c_in.y - c.y;
  feature_contact(best, q, below, r, margin, x0, y0, z0, sx, sy, out[0]);
  further_contacts(tri, 2 * cells * cells, best, n, q, below, r, margin, x0, y0, z0, sx, sy, out);
}

void sphere_heightfield_contact_lanes(const Heightfield* const* hf, int cells, const Vec3<Lane>& c, const Lane& r,
                                      const Lane& margin, Contact<Lane>& out) {
  sphere_heightfield_contacts_lanes(hf, cells, c, r, margin, 1, &out);
}

template Lane sphere_margin<Lane>(const Model&, const ContactParams&, const Kinematics<Lane>&, int);
template Pose<Lane> geom_pose<Lane>(const Model&, const Kinematics<Lane>&, int);

}  // namespace sim
