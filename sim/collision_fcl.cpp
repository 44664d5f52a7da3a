#include "sim/collision_fcl.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sim {

namespace {

Vec3<double> to_vec(const fcl::Vector3d& a) { return {a[0], a[1], a[2]}; }

Vec3<double> unit(const Vec3<double>& a) {
  const double l = std::sqrt(dot(a, a));
  return l > 0.0 ? (1.0 / l) * a : Vec3<double>{0.0, 0.0, 1.0};
}

// bounding radius of geom g about its centre
double bounding_radius(const Model& m, int g) {
  const Vec3d& s = m.geom_size[g];
  switch (m.geom_type[g]) {
    case GeomType::Sphere: return s[0];
    case GeomType::Box: return std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    case GeomType::Cylinder: return std::sqrt(s[0] * s[0] + s[1] * s[1]);
  }
  throw std::invalid_argument("unknown type of geom " + m.geom_name[g]);
}

fcl::Transform3d to_fcl(const Pose<double>& X) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  fcl::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = X.R(r, c);
  tf.linear() = R;
  tf.translation() = fcl::Vector3d(X.p.x, X.p.y, X.p.z);
  return tf;
}

// first patch cell along one axis: the cell of lo, clamped so that the patch stays in the grid
// (clamped in double before the conversion: NaN gives 0, +-inf the border)
int patch_start(double lo, double origin, double res, int ncell, int cells) {
  return int(hf_detail::clamp_index(std::floor((lo - origin) / res), 0.0, double(ncell - cells)));
}

// keep the candidates that are not a shallower copy of a kept one (the merge rule), in place
int merge(Contact<double>* c, int n, double merge_dist, int max_keep) {
  sort_deepest(c, n);
  int kept = 0;
  for (int i = 0; i < n && kept < max_keep; ++i) {
    bool same = false;
    for (int j = 0; j < kept && !same; ++j) {
      const Vec3<double> d = c[i].p - c[j].p;
      same = dot(d, d) < merge_dist * merge_dist && dot(c[i].n, c[j].n) > kMergeNormalDot;
    }
    if (!same) c[kept++] = c[i];
  }
  return kept;
}

// feature points of a box or cylinder that can be its deepest under a plane of normal nf:
// the 8 box corners; per cylinder cap the rim point furthest along -nf (4 rim points when the
// cap is parallel to the plane). Returns the count (<= 8).
int feature_points(const Model& m, int g, const Pose<double>& X, const Vec3<double>& nf, Vec3<double>* out) {
  const Vec3d& s = m.geom_size[g];
  const Vec3<double> ex{X.R(0, 0), X.R(1, 0), X.R(2, 0)}, ey{X.R(0, 1), X.R(1, 1), X.R(2, 1)};
  const Vec3<double> ez{X.R(0, 2), X.R(1, 2), X.R(2, 2)};
  if (m.geom_type[g] == GeomType::Box) {
    int k = 0;
    for (int i = 0; i < 8; ++i)
      out[k++] = X.p + ((i & 1 ? 1.0 : -1.0) * s[0]) * ex + ((i & 2 ? 1.0 : -1.0) * s[1]) * ey +
                 ((i & 4 ? 1.0 : -1.0) * s[2]) * ez;
    return k;
  }
  // cylinder: radius s[0], half length s[1] along ez
  const Vec3<double> w = -(nf - dot(nf, ez) * ez);
  const double wl = std::sqrt(dot(w, w));
  int k = 0;
  for (double side : {-1.0, 1.0}) {
    const Vec3<double> cap = X.p + (side * s[1]) * ez;
    if (wl > 1e-9) {
      out[k++] = cap + (s[0] / wl) * w;
    } else {
      out[k++] = cap + s[0] * ex;
      out[k++] = cap - s[0] * ex;
      out[k++] = cap + s[0] * ey;
      out[k++] = cap - s[0] * ey;
    }
  }
  return k;
}

// the separation tests' slack: a prism proved further from the shape than margin + this is
// beyond FCL's error too (its GJK tolerance is 1e-6), so FCL would have found no contact
constexpr double kSeparationSlack = 1e-4;  // m

// a box or cylinder in world coordinates, for support queries
struct ShapeAxes {
  bool box = true;
  Vec3<double> c;     // centre
  Vec3<double> a[3];  // geom axes (the columns of R)
  double s[3] = {};   // box half extents; cylinder radius, half length
};

ShapeAxes shape_axes(const Model& m, int g, const Pose<double>& X) {
  ShapeAxes S;
  S.box = m.geom_type[g] == GeomType::Box;
  S.c = X.p;
  for (int j = 0; j < 3; ++j) {
    S.a[j] = {X.R(0, j), X.R(1, j), X.R(2, j)};
    S.s[j] = m.geom_size[g][j];
  }
  return S;
}

// the shape's half extent about its centre along unit u (its support function):
// box sum_i s_i |u . a_i|; cylinder h |u . a_z| + r sqrt(1 - (u . a_z)^2)
double half_extent(const ShapeAxes& S, const Vec3<double>& u) {
  if (S.box)
    return S.s[0] * std::fabs(dot(u, S.a[0])) + S.s[1] * std::fabs(dot(u, S.a[1])) + S.s[2] * std::fabs(dot(u, S.a[2]));
  const double az = dot(u, S.a[2]);
  return S.s[1] * std::fabs(az) + S.s[0] * std::sqrt(std::max(0.0, 1.0 - az * az));
}

// do the projections of the shape and of the prism's 6 vertices pv on axis u (any length) lie
// further apart than gap? (a lower bound of their distance; a degenerate or NaN axis: no)
bool axis_separates(const ShapeAxes& S, const Vec3<double>* pv, Vec3<double> u, double gap) {
  const double l2 = dot(u, u);
  if (!(l2 > 1e-20)) return false;
  u = (1.0 / std::sqrt(l2)) * u;
  double lo = dot(u, pv[0]), hi = lo;
  for (int i = 1; i < 6; ++i) {
    const double d = dot(u, pv[i]);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double c = dot(u, S.c), h = half_extent(S, u);
  return c - h - hi > gap || lo - (c + h) > gap;
}

// a proof that the shape and the prism pv (top a, b, c, then the bottom) are further apart than
// gap, by separating axes (Ericson 2005, 5.2.1; the face normal and the coordinate axes are tested
// before): the prism's wall normals, the shape's face normals (box) or axis (cylinder), their
// cross products with the prism's edges, and for a cylinder the radial direction to the prism
bool prism_apart(const ShapeAxes& S, const Vec3<double>* pv, double gap) {
  const Vec3<double> z{0.0, 0.0, 1.0};
  const Vec3<double> e[4] = {pv[1] - pv[0], pv[2] - pv[1], pv[0] - pv[2], z};
  for (int i = 0; i < 3; ++i)
    if (axis_separates(S, pv, cross(e[i], z), gap)) return true;
  const int na = S.box ? 3 : 1;
  for (int j = 0; j < na; ++j) {
    const Vec3<double>& a = S.box ? S.a[j] : S.a[2];
    if (axis_separates(S, pv, a, gap)) return true;
    for (int i = 0; i < 4; ++i)
      if (axis_separates(S, pv, cross(a, e[i]), gap)) return true;
  }
  if (!S.box) {
    // from the axis towards the top's centroid, perpendicular to the axis
    const Vec3<double> d = (1.0 / 3.0) * (pv[0] + pv[1] + pv[2]) - S.c;
    if (axis_separates(S, pv, d - dot(d, S.a[2]) * S.a[2], gap)) return true;
  }
  return false;
}

}  // namespace

void sort_deepest(Contact<double>* c, int n) {
  // insertion sort: stable, in place
  for (int i = 1; i < n; ++i) {
    Contact<double> x = c[i];
    int j = i - 1;
    while (j >= 0 && c[j].depth < x.depth) {
      c[j + 1] = c[j];
      --j;
    }
    c[j + 1] = x;
  }
}

int keep_body_slots(Contact<double>* c, int n, int slots, char* flag) {
  sort_deepest(c, n);
  if (n <= slots) return n;
  std::fill(flag, flag + n, char(0));
  int kept = 0;
  // 1. the base's deepest
  for (int i = 0; i < n; ++i)
    if (c[i].body == 0) {
      flag[i] = 1;
      ++kept;
      break;
    }
  // 2. every other body's deepest, in depth order (c is sorted)
  for (int i = 0; i < n && kept < slots; ++i) {
    if (c[i].body == 0) continue;
    bool first = true;
    for (int j = 0; j < i && first; ++j) first = c[j].body != c[i].body;
    if (first) {
      flag[i] = 1;
      ++kept;
    }
  }
  // 3. the rest, deepest first
  for (int i = 0; i < n && kept < slots; ++i)
    if (!flag[i]) {
      flag[i] = 1;
      ++kept;
    }
  // the kept ones to the front in their (deepest first) order: a stable partition by rotation
  int out = 0;
  for (int i = 0; i < n; ++i)
    if (flag[i]) {
      const Contact<double> x = c[i];
      for (int j = i; j > out; --j) c[j] = c[j - 1];
      c[out++] = x;
    }
  return kept;
}

FclWorkspace::FclWorkspace(const Model& m, const ContactParams& p, double res) : geom(m.ngeom) {
  std::size_t max_tris = 0;
  for (int g = 0; g < m.ngeom; ++g) {
    FclGeomPatch& gp = geom[g];
    const Vec3d& s = m.geom_size[g];
    switch (m.geom_type[g]) {
      case GeomType::Sphere: gp.shape = std::make_shared<fcl::Sphered>(s[0]); break;
      case GeomType::Box:
        gp.box = std::make_shared<fcl::Boxd>(2 * s[0], 2 * s[1], 2 * s[2]);
        gp.shape = gp.box;
        break;
      case GeomType::Cylinder:
        gp.cylinder = std::make_shared<fcl::Cylinderd>(s[0], 2 * s[1]);
        gp.shape = gp.cylinder;
        break;
    }
    // the AABB grown by the margin spans at most 2 (radius + margin): ceil(that / res) + 1 cells
    // (a sphere's margin reaches max_margin: sim/collision.h)
    const double mg = m.geom_type[g] == GeomType::Sphere ? std::max(p.margin, p.max_margin) : p.margin;
    gp.cells = int(std::ceil(2.0 * (bounding_radius(m, g) + mg) / res - 1e-12)) + 1;
    const int k = gp.cells, nv = k + 1;
    gp.verts.resize(std::size_t(nv) * nv);
    for (int b = 0; b < nv; ++b)
      for (int a = 0; a < nv; ++a) gp.verts[b * nv + a] = fcl::Vector3d(a * res, b * res, 0.0);
    for (int b = 0; b < k; ++b)
      for (int a = 0; a < k; ++a) {
        const int v00 = b * nv + a, v10 = v00 + 1, v01 = v00 + nv, v11 = v01 + 1;
        gp.tris.emplace_back(v00, v10, v11);  // T0
        gp.tris.emplace_back(v00, v11, v01);  // T1
      }
    max_tris = std::max(max_tris, gp.tris.size());
  }
  // prisms: top (a, b, c), bottom, three walls; outward, counter-clockwise seen from outside
  auto faces = std::make_shared<std::vector<int>>(std::vector<int>{3, 0, 1, 2, 3, 3, 5, 4, 4, 0, 3, 4, 1,
                                                                   4, 1, 4, 5, 2, 4, 2, 5, 3, 0});
  for (std::size_t t = 0; t < max_tris; ++t) {
    prism_verts.push_back(std::make_shared<std::vector<fcl::Vector3d>>(std::vector<fcl::Vector3d>{
        {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, -1}, {1, 0, -1}, {1, 1, -1}}));
    prisms.push_back(std::make_unique<fcl::Convexd>(prism_verts.back(), 5, faces));
  }
  face_n.resize(max_tris);
  creq.num_max_contacts = 1;
  creq.enable_contact = true;
  creq.gjk_solver_type = fcl::GST_INDEP;
  cand.resize(9 * max_tris + 1);
  fallback.resize(max_tris);
  fallback_tri.resize(max_tris);
  pending_tri.resize(max_tris);
  pending_deepest.resize(max_tris);
  tri_features.resize(max_tris);
  found.resize(std::size_t(m.ngeom) * kMaxGeomContacts);
  keep_flag.resize(found.size());
  dreq.enable_nearest_points = true;
  dreq.enable_signed_distance = true;
}

int fcl_geom_contacts(const Model& m, const ContactParams& p, FclWorkspace& ws, int g, const Pose<double>& X_in,
                      const Heightfield& hf, bool cull, Contact<double>* out, int max_out, double sphere_margin) {
  const bool sphere = m.geom_type[g] == GeomType::Sphere;
  const double margin = sphere && sphere_margin >= 0.0 ? std::min(sphere_margin, p.max_margin) : p.margin;
  const double res = hf.res();
  // beyond the grid: the geom clamped horizontally into it (the border continued), contacts
  // shifted back at the end (hf_detail::clamp keeps NaN)
  Pose<double> X = X_in;
  X.p.x = hf_detail::clamp(X_in.p.x, hf.origin_x(), hf.origin_x() + hf.size_x());
  X.p.y = hf_detail::clamp(X_in.p.y, hf.origin_y(), hf.origin_y() + hf.size_y());
  const Vec3<double> shift{X_in.p.x - X.p.x, X_in.p.y - X.p.y, 0.0};
  // the cull: can the world AABB come within the margin of the ground?
  const Vec3<double> e = geom_aabb_half_extents(m, g, X.R);
  if (cull && !hf.may_be_within(X.p.x - e.x, X.p.y - e.y, X.p.x + e.x, X.p.y + e.y, X.p.z - e.z, margin)) return -1;
  FclGeomPatch& gp = ws.geom[g];
  const int k = gp.cells, nv = k + 1;
  if (hf.nx() - 1 < k || hf.ny() - 1 < k)
    throw std::invalid_argument("fcl_geom_contacts: field of " + std::to_string(hf.nx()) + " x " +
                                std::to_string(hf.ny()) + " vertices is smaller than the patch of geom " +
                                m.geom_name[g] + " (" + std::to_string(k) + " cells)");
  // the patch: cells under the AABB grown by the margin, world coordinates
  const int i0 = patch_start(X.p.x - e.x - margin, hf.origin_x(), res, hf.nx() - 1, k);
  const int j0 = patch_start(X.p.y - e.y - margin, hf.origin_y(), res, hf.ny() - 1, k);
  for (int b = 0; b < nv; ++b)
    for (int a = 0; a < nv; ++a)
      gp.verts[b * nv + a] = fcl::Vector3d(hf.origin_x() + (i0 + a) * res, hf.origin_y() + (j0 + b) * res,
                                           double(hf.at(i0 + a, j0 + b)));
  const int ntri = int(gp.tris.size());
  // face normals (every triangle's for the sphere; for boxes and cylinders only those of the
  // triangles near the shape, in the loop below)
  auto face_normal = [&](int t) {
    const fcl::Triangle& tr = gp.tris[t];
    const fcl::Vector3d n = (gp.verts[tr[1]] - gp.verts[tr[0]]).cross(gp.verts[tr[2]] - gp.verts[tr[0]]);
    ws.face_n[t] = unit(to_vec(n));
  };
  const int body = m.geom_body[g];
  int n = 0;

  if (m.geom_type[g] == GeomType::Sphere) {
    for (int t = 0; t < ntri; ++t) face_normal(t);
    // closest surface point by FCL's point-triangle projection, signed as in sim/collision.h
    const fcl::Vector3d c(X.p.x, X.p.y, X.p.z);
    double best = 1e300;
    fcl::Vector3d bp = c;
    int bt = 0;
    for (int t = 0; t < ntri; ++t) {
      const fcl::Triangle& tr = gp.tris[t];
      const fcl::Vector3d &a = gp.verts[tr[0]], &b = gp.verts[tr[1]], &cc = gp.verts[tr[2]];
      const auto pr = fcl::detail::Project<double>::projectTriangle(a, b, cc, c);
      if (pr.sqr_distance < best) {
        best = pr.sqr_distance;
        bp = a * pr.parameterization[0] + b * pr.parameterization[1] + cc * pr.parameterization[2];
        bt = t;
      }
    }
    const double r = m.geom_size[g][0];
    const double dist = std::sqrt(best);
    const double sign = X.p.z < hf.height(X.p.x, X.p.y) ? -1.0 : 1.0;
    Contact<double> ct;
    ct.p = to_vec(bp);
    ct.n = dist > 1e-9 ? (sign / dist) * (X.p - ct.p) : ws.face_n[bt];
    ct.depth = r - sign * dist;
    ct.body = body;
    ct.geom = g;
    ct.active = true;
    if (!(ct.depth > -margin) || max_out < 1) return 0;
    ct.p = ct.p + shift;
    out[0] = ct;
    return 1;
  }

  // boxes and cylinders, per patch triangle whose AABB meets the shape's grown by the margin: the
  // feature points within the margin of the triangle's plane and over the triangle are its
  // contacts; with none, FCL decides
  const fcl::Transform3d tf = to_fcl(X);
  const ShapeAxes shape = shape_axes(m, g, X);
  const fcl::Transform3d eye = fcl::Transform3d::Identity();
  int nfall = 0, npend = 0;
  std::fill(ws.tri_features.begin(), ws.tri_features.begin() + ntri, char(0));
  for (int t = 0; t < ntri; ++t) {
    const fcl::Triangle& tr = gp.tris[t];
    const fcl::Vector3d &a = gp.verts[tr[0]], &b = gp.verts[tr[1]], &c = gp.verts[tr[2]];
    const double top = std::max({a[2], b[2], c[2]}), bottom = std::min({a[2], b[2], c[2]}) - kPrismDepth;
    if (std::max({a[0], b[0], c[0]}) < X.p.x - e.x - margin || std::min({a[0], b[0], c[0]}) > X.p.x + e.x + margin ||
        std::max({a[1], b[1], c[1]}) < X.p.y - e.y - margin || std::min({a[1], b[1], c[1]}) > X.p.y + e.y + margin ||
        top < X.p.z - e.z - margin || bottom > X.p.z + e.z)
      continue;
    face_normal(t);
    // the contact manifold on this triangle: the shape's feature points under its plane (or above
    // it by less than the margin) whose projection along the face normal falls inside the
    // triangle (exact on planar ground)
    const Vec3<double>& nf = ws.face_n[t];
    const Vec3<double> A = to_vec(a), B = to_vec(b), C = to_vec(c);
    Vec3<double> feat[8];
    const int nfeat = feature_points(m, g, X, nf, feat);
    int on_face = 0;
    double deepest = -1e300;
    for (int i = 0; i < nfeat; ++i) {
      const double depth = dot(nf, A - feat[i]);
      deepest = std::max(deepest, depth);
      if (!(depth > -margin) || depth > kPrismDepth) continue;
      const Vec3<double> q = feat[i] + depth * nf;
      if (dot(cross(B - A, q - A), nf) < -1e-12 || dot(cross(C - B, q - B), nf) < -1e-12 ||
          dot(cross(A - C, q - C), nf) < -1e-12)
        continue;
      ws.cand[n++] = Contact<double>{q, nf, depth, body, g, true};
      ++on_face;
    }
    ws.tri_features[t] = char(on_face > 0);
    // the deepest feature is the shape's support along -nf: further above the plane than the
    // margin, the triangle cannot touch
    if (on_face > 0 || !(deepest > -margin)) continue;
    ws.pending_tri[npend] = t;
    ws.pending_deepest[npend++] = deepest;
  }
  // is triangle t coplanar with one that gave feature contacts? (its FCL contacts are dropped)
  auto covered = [&](int t) {
    const fcl::Vector3d& a = gp.verts[gp.tris[t][0]];
    for (int u = 0; u < ntri; ++u) {
      if (!ws.tri_features[u]) continue;
      const Vec3<double> d = to_vec(gp.verts[gp.tris[u][0]] - a);
      if (dot(ws.face_n[u], ws.face_n[t]) > 1.0 - 1e-12 && std::fabs(dot(ws.face_n[u], d)) < 1e-9) return true;
    }
    return false;
  };
  // the triangles with the support within the margin of their plane but no feature contact:
  // FCL against the triangle's prism, GJK + EPA when the support is under the plane, else the
  // distance (a gap within the margin). FCL is skipped (the prefilter) where its contact would
  // be dropped as covered, or where separating axes prove the prism further than the margin
  // (then FCL finds no contact within it either)
  for (int i = 0; i < npend; ++i) {
    const int t = ws.pending_tri[i];
    const double deepest = ws.pending_deepest[i];
    const fcl::Triangle& tr = gp.tris[t];
    const fcl::Vector3d &a = gp.verts[tr[0]], &b = gp.verts[tr[1]], &c = gp.verts[tr[2]];
    const double bottom = std::min({a[2], b[2], c[2]}) - kPrismDepth;
    const Vec3<double>& nf = ws.face_n[t];
    const Vec3<double> A = to_vec(a), B = to_vec(b), C = to_vec(c);
    if (ws.prefilter) {
      const Vec3<double> P[6] = {A, B, C, {A.x, A.y, bottom}, {B.x, B.y, bottom}, {C.x, C.y, bottom}};
      if (covered(t) || prism_apart(shape, P, margin + kSeparationSlack)) {
        ++ws.narrow_skipped;
        continue;
      }
    }
    std::vector<fcl::Vector3d>& pv = *ws.prism_verts[t];
    pv[0] = a;
    pv[1] = b;
    pv[2] = c;
    pv[3] = fcl::Vector3d(a[0], a[1], bottom);
    pv[4] = fcl::Vector3d(b[0], b[1], bottom);
    pv[5] = fcl::Vector3d(c[0], c[1], bottom);
    ws.cres.clear();
    ws.narrow_calls += deepest > 0.0;
    if (deepest > 0.0 && fcl::collide(gp.shape.get(), tf, ws.prisms[t].get(), eye, ws.creq, ws.cres) > 0) {
      // an edge of the shape across the triangle: FCL's EPA contact. FCL 0.7 with GST_INDEP:
      // EPA's normal in the shape's frame, from the shape into the prism; penetration_depth =
      // -depth; pos = the midpoint of the witness points, world frame
      const fcl::Contactd& fc = ws.cres.getContact(0);
      const Vec3<double> nn = -(X.R * unit(to_vec(fc.normal)));
      const double depth = -fc.penetration_depth;
      // separations through a prism's wall or bottom are not terrain contacts
      if (!(depth > 0.0) || dot(nn, nf) < kMinFaceNormalDot) continue;
      ws.fallback_tri[nfall] = t;
      ws.fallback[nfall++] = Contact<double>{to_vec(fc.pos) + (0.5 * depth) * nn, nn, depth, body, g, true};
      continue;
    }
    ws.dres.clear();
    ++ws.narrow_calls;
    const double d = fcl::distance(gp.shape.get(), tf, ws.prisms[t].get(), eye, ws.dreq, ws.dres);
    if (!(d >= 0.0 && d < margin)) continue;
    // the terrain point is the one on the prism (not above the plane; FCL 0.7's point order
    // depends on the pair)
    const Vec3<double> q0 = to_vec(ws.dres.nearest_points[0]), q1 = to_vec(ws.dres.nearest_points[1]);
    const bool first = dot(nf, q0 - A) <= dot(nf, q1 - A);
    const Vec3<double> pt = first ? q0 : q1, ps = first ? q1 : q0;
    const Vec3<double> dv = ps - pt;
    const double len = std::sqrt(dot(dv, dv));
    const Vec3<double> nn = len > 1e-9 ? (1.0 / len) * dv : nf;
    if (dot(nn, nf) < kMinFaceNormalDot) continue;
    ws.fallback_tri[nfall] = t;
    ws.fallback[nfall++] = Contact<double>{pt, nn, -d, body, g, true};
  }
  // FCL contacts of triangles coplanar with one that gave feature contacts are the same plane,
  // already covered exactly: dropped
  for (int f = 0; f < nfall; ++f)
    if (!covered(ws.fallback_tri[f])) ws.cand[n++] = ws.fallback[f];
  const int kept = merge(ws.cand.data(), n, kMergeDistance, std::min(kMaxGeomContacts, max_out));
  for (int i = 0; i < kept; ++i) {
    out[i] = ws.cand[i];
    out[i].p = out[i].p + shift;
  }
  return kept;
}

void detect_contacts_fcl(const Model& m, const ContactLayout& layout, const ContactParams& p, CollisionWorkspace& ws,
                         const Kinematics<double>& k, const Heightfield& hf, Contact<double>* slots, bool cull) {
  FclWorkspace& f = *ws.fcl;
  const int ns = layout.sphere_slots;
  // sphere slots by FCL's projection: its closest contact in the sphere's first slot (the others
  // left inactive: FCL's merged contacts are not the fast path's concave-corner rule)
  for (int s = 0; s < int(layout.sphere_geoms.size()); ++s) {
    const int g = layout.sphere_geoms[s];
    for (int j = 0; j < layout.sphere_contacts; ++j) {
      Contact<double>& out = slots[layout.sphere_slot(s, j)];
      const int got = j > 0 ? 0 : fcl_geom_contacts(m, p, f, g, geom_pose(m, k, g), hf, cull, &out, 1, sphere_margin(m, p, k, g));
      if (got < 1) {
        out = Contact<double>{};
        out.n = {0.0, 0.0, 1.0};
        out.depth = 0.0;
        out.p = zero3<double>();
        out.active = false;
      }
      out.body = m.geom_body[g];
      out.geom = g;
    }
  }
  // body slots as in detect_contacts
  int nfound = 0;
  for (int g : ws.body_geoms) {
    const int got = fcl_geom_contacts(m, p, f, g, geom_pose(m, k, g), hf, cull, f.found.data() + nfound,
                                      int(f.found.size()) - nfound);
    nfound += std::max(got, 0);
  }
  const int kept = keep_body_slots(f.found.data(), nfound, layout.body_slots, f.keep_flag.data());
  for (int s = 0; s < layout.body_slots; ++s) {
    Contact<double>& out = slots[ns + s];
    if (s < kept) {
      out = f.found[s];
    } else {
      out = Contact<double>{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 0.0, -1, -1, false};
    }
  }
}

}  // namespace sim
