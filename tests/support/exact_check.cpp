#include "support/exact_check.h"

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ipack::test {

namespace {

using geometry::Face;
using geometry::Mesh;
using geometry::Vec3;

// ---- Exact predicates on double coordinates ------------------------------------------
//
// Each predicate is evaluated in double first and trusted only when its value
// exceeds Shewchuk's a-priori error bound ("Adaptive Precision Floating-Point
// Arithmetic and Fast Robust Geometric Predicates", 1997, errboundA); otherwise
// it is recomputed in GMP rationals, which represent every double exactly.

constexpr double kUnitRoundoff = 0x1p-53;
constexpr double kOrient3dBound = (7.0 + 56.0 * kUnitRoundoff) * kUnitRoundoff;
constexpr double kOrient2dBound = (3.0 + 16.0 * kUnitRoundoff) * kUnitRoundoff;
// Below this the products may be subnormal and the bound no longer holds.
constexpr double kSmallestTrusted = 1e-250;

int filtered_sign(double value, double permanent, double bound_factor) {
  if (!(permanent > kSmallestTrusted) || !std::isfinite(permanent)) return 2;  // undecided: go exact
  const double bound = bound_factor * permanent;
  if (value > bound) return 1;
  if (-value > bound) return -1;
  return 2;
}

// Sign of det[a−d; b−d; c−d]: on which side of the plane through a, b, c the point d lies.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double adx = a.x() - d.x(), ady = a.y() - d.y(), adz = a.z() - d.z();
  const double bdx = b.x() - d.x(), bdy = b.y() - d.y(), bdz = b.z() - d.z();
  const double cdx = c.x() - d.x(), cdy = c.y() - d.y(), cdz = c.z() - d.z();
  const double det = adx * (bdy * cdz - bdz * cdy) + bdx * (cdy * adz - cdz * ady) + cdx * (ady * bdz - adz * bdy);
  const double permanent = (std::abs(bdy * cdz) + std::abs(bdz * cdy)) * std::abs(adx) +
                           (std::abs(cdy * adz) + std::abs(cdz * ady)) * std::abs(bdx) +
                           (std::abs(ady * bdz) + std::abs(adz * bdy)) * std::abs(cdx);
  const int s = filtered_sign(det, permanent, kOrient3dBound);
  if (s != 2) return s;
  mpq_class m[3][3];
  const Vec3* rows[3] = {&a, &b, &c};
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) m[r][k] = mpq_class((*rows[r])[k]) - mpq_class(d[k]);
  const mpq_class exact = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                          m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                          m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  return sgn(exact);
}

// orient2d of a, b, c projected along coordinate axis `drop`.
int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  const double left = (a[u] - c[u]) * (b[v] - c[v]), right = (a[v] - c[v]) * (b[u] - c[u]);
  const int s = filtered_sign(left - right, std::abs(left) + std::abs(right), kOrient2dBound);
  if (s != 2) return s;
  const mpq_class exact = (mpq_class(a[u]) - mpq_class(c[u])) * (mpq_class(b[v]) - mpq_class(c[v])) -
                          (mpq_class(a[v]) - mpq_class(c[v])) * (mpq_class(b[u]) - mpq_class(c[u]));
  return sgn(exact);
}

// ---- Primitive tests (exact: only signs of the predicates and comparisons of doubles) --

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int drop = 0; drop < 3; ++drop)
    if (orient2d(a, b, c, drop) != 0) return false;
  return true;
}

// An axis along which the (non-collinear) triangle projects to a non-degenerate
// triangle, so that projecting its plane preserves incidences.
int projection_axis(const Vec3& a, const Vec3& b, const Vec3& c) {
  for (int drop = 0; drop < 3; ++drop)
    if (orient2d(a, b, c, drop) != 0) return drop;
  return 0;  // unreachable for a non-collinear triangle
}

// r lies in the box spanned by p and q; for r collinear with p and q, on the closed segment.
bool in_span(const Vec3& p, const Vec3& q, const Vec3& r) {
  for (int k = 0; k < 3; ++k)
    if (r[k] < std::min(p[k], q[k]) || r[k] > std::max(p[k], q[k])) return false;
  return true;
}

bool same_sign_or_zero(int a, int b, int c) { return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0); }

// Closed segments pq and rs in the plane seen along `drop` meet.
bool segments_meet_2d(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s, int drop) {
  const int d1 = orient2d(p, q, r, drop), d2 = orient2d(p, q, s, drop);
  const int d3 = orient2d(r, s, p, drop), d4 = orient2d(r, s, q, drop);
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && in_span(p, q, r)) || (d2 == 0 && in_span(p, q, s)) || (d3 == 0 && in_span(r, s, p)) ||
         (d4 == 0 && in_span(r, s, q));
}

// p in the closed triangle abc, all in one plane, seen along `drop`.
bool point_in_triangle_2d(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  return same_sign_or_zero(orient2d(a, b, p, drop), orient2d(b, c, p, drop), orient2d(c, a, p, drop));
}

// The line through p and q (not parallel to the plane of abc) meets the closed triangle.
bool line_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  return same_sign_or_zero(orient3d(p, q, a, b), orient3d(p, q, b, c), orient3d(p, q, c, a));
}

// The closed segment pq meets the closed, non-collinear triangle abc.
bool segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const int op = orient3d(a, b, c, p), oq = orient3d(a, b, c, q);
  if (op != 0 && op == oq) return false;  // both ends strictly on one side
  if (op == 0 && oq == 0) {               // in the triangle's plane
    const int drop = projection_axis(a, b, c);
    return point_in_triangle_2d(p, a, b, c, drop) || point_in_triangle_2d(q, a, b, c, drop) ||
           segments_meet_2d(p, q, a, b, drop) || segments_meet_2d(p, q, b, c, drop) ||
           segments_meet_2d(p, q, c, a, drop);
  }
  return line_meets_triangle(p, q, a, b, c);  // the segment reaches the plane at one point
}

enum class Meet { kNo, kYes, kUndecided };

// Two closed triangles share a point. If they do, a point of an edge of one lies
// in the other (the intersection's extreme points lie on edges), so six
// segment–triangle tests decide; a collinear triangle is the union of its edges.
Meet triangles_meet(const Vec3* s, const Vec3* t) {
  bool s_flat = collinear(s[0], s[1], s[2]), t_flat = collinear(t[0], t[1], t[2]);
  if (s_flat && t_flat) return Meet::kUndecided;
  if (t_flat) {
    std::swap(s, t);
    std::swap(s_flat, t_flat);
  }
  for (int k = 0; k < 3; ++k)
    if (segment_meets_triangle(s[k], s[(k + 1) % 3], t[0], t[1], t[2])) return Meet::kYes;
  if (!s_flat)
    for (int k = 0; k < 3; ++k)
      if (segment_meets_triangle(t[k], t[(k + 1) % 3], s[0], s[1], s[2])) return Meet::kYes;
  return Meet::kNo;
}

// ---- A mesh in world coordinates ------------------------------------------------------

struct Box {
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool meets(const Box& b) const { return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all(); }
  bool holds(const Vec3& p) const { return (lo.array() <= p.array()).all() && (p.array() <= hi.array()).all(); }
};

struct World {
  std::vector<Vec3> points;
  const std::vector<Face>* faces = nullptr;
  std::vector<Box> face_box;
  std::vector<char> flat;           // collinear in world coordinates
  std::vector<int> component_vertex;  // one vertex of each connected component
  Box box;

  const Vec3* corners(int f, Vec3 out[3]) const {
    for (int k = 0; k < 3; ++k) out[k] = points[(*faces)[f][k]];
    return out;
  }
};

std::vector<int> one_vertex_per_component(const Mesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Face& f : mesh.faces)
    for (int k = 1; k < 3; ++k) {
      const int a = root(f[0]), b = root(f[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const Face& f : mesh.faces)
    for (int v : f) used[v] = 1;
  std::vector<int> out;
  for (int v = 0; v < int(mesh.vertices.size()); ++v)
    if (used[v] && root(v) == v) out.push_back(v);
  return out;
}

World world_of(const Mesh& mesh, std::vector<Vec3> points) {
  World w;
  w.points = std::move(points);
  w.faces = &mesh.faces;
  for (const Face& f : mesh.faces) {
    Box b;
    for (int v : f) b.add(w.points[v]);
    w.face_box.push_back(b);
    w.flat.push_back(collinear(w.points[f[0]], w.points[f[1]], w.points[f[2]]));
    w.box.add(b.lo);
    w.box.add(b.hi);
  }
  w.component_vertex = one_vertex_per_component(mesh);
  return w;
}

// First pair of triangles of a and b that share a point: "" when none, else a description.
std::string surfaces_meet(const World& a, const World& b) {
  Vec3 s[3], t[3];
  for (std::size_t fa = 0; fa < a.face_box.size(); ++fa) {
    if (!a.face_box[fa].meets(b.box)) continue;
    for (std::size_t fb = 0; fb < b.face_box.size(); ++fb) {
      if (!a.face_box[fa].meets(b.face_box[fb])) continue;
      const Meet m = triangles_meet(a.corners(int(fa), s), b.corners(int(fb), t));
      if (m == Meet::kNo) continue;
      return std::string(m == Meet::kYes ? "surfaces meet" : "undecided (two collinear triangles)") + " at triangles " +
             std::to_string(fa) + " and " + std::to_string(fb);
    }
  }
  return "";
}

enum class Where { kInside, kOutside, kBoundary, kUndecided };

// Where p lies relative to the closed surface w: parity of the crossings of a
// segment from p to beyond w's box. A ray through an edge or a vertex, or in a
// triangle's plane, is not generic: another direction is tried.
Where locate(const Vec3& p, const World& w) {
  if (!w.box.holds(p)) return Where::kOutside;
  static const Vec3 kDirections[] = {Vec3(0.8713, 0.3977, 0.2877), Vec3(-0.3119, 0.9127, 0.2642),
                                     Vec3(0.1361, -0.4783, 0.8677), Vec3(-0.6947, -0.5113, -0.5061),
                                     Vec3(0.5521, -0.8012, 0.2309), Vec3(-0.2203, 0.1873, -0.9573)};
  const double reach = 2.0 * ((w.box.hi - w.box.lo).norm() + (p - 0.5 * (w.box.lo + w.box.hi)).norm()) + 1.0;
  Vec3 c[3];
  for (const Vec3& d : kDirections) {
    const Vec3 q = p + reach * d.normalized();
    Box ray;
    ray.add(p);
    ray.add(q);
    int crossings = 0;
    bool generic = true;
    for (std::size_t f = 0; f < w.face_box.size() && generic; ++f) {
      if (w.flat[f] || !ray.meets(w.face_box[f])) continue;  // a flat triangle has no area to cross
      w.corners(int(f), c);
      const int op = orient3d(c[0], c[1], c[2], p), oq = orient3d(c[0], c[1], c[2], q);
      if (op != 0 && op == oq) continue;
      if (op == 0 && oq == 0) {
        if (point_in_triangle_2d(p, c[0], c[1], c[2], projection_axis(c[0], c[1], c[2]))) return Where::kBoundary;
        generic = false;
        continue;
      }
      const int s1 = orient3d(p, q, c[0], c[1]), s2 = orient3d(p, q, c[1], c[2]), s3 = orient3d(p, q, c[2], c[0]);
      if (!same_sign_or_zero(s1, s2, s3)) continue;
      if (op == 0) return Where::kBoundary;  // p itself lies in the triangle
      if (oq == 0 || s1 == 0 || s2 == 0 || s3 == 0) generic = false;
      else ++crossings;
    }
    if (generic) return crossings % 2 == 1 ? Where::kInside : Where::kOutside;
  }
  return Where::kUndecided;
}

const char* where_name(Where w) {
  switch (w) {
    case Where::kInside: return "inside";
    case Where::kOutside: return "outside";
    case Where::kBoundary: return "on the surface of";
    case Where::kUndecided: return "undecided for";
  }
  return "?";
}

}  // namespace

ExactVerdict exact_check(const geometry::Mesh& container, const std::vector<ExactItem>& items) {
  ExactVerdict verdict;
  const World wall = world_of(container, container.vertices);
  std::vector<World> world;
  for (const ExactItem& it : items) world.push_back(world_of(*it.mesh, geometry::transformed_vertices(*it.mesh, it.pose)));
  auto item = [](std::size_t i) { return "item " + std::to_string(i); };

  for (std::size_t i = 0; i < world.size(); ++i) {
    const World& a = world[i];
    if (a.box.meets(wall.box)) {
      const std::string meet = surfaces_meet(a, wall);
      if (!meet.empty()) verdict.defects.push_back(item(i) + " and the container: " + meet);
    }
    for (int v : a.component_vertex) {
      const Where w = locate(a.points[v], wall);
      if (w != Where::kInside)
        verdict.defects.push_back(item(i) + ": vertex " + std::to_string(v) + " " + where_name(w) + " the container");
    }
    for (int v : wall.component_vertex) {
      const Where w = locate(wall.points[v], a);
      if (w != Where::kOutside)
        verdict.defects.push_back("container vertex " + std::to_string(v) + " " + where_name(w) + " " + item(i));
    }
    for (std::size_t j = 0; j < world.size(); ++j) {
      const World& b = world[j];
      if (j == i || !a.box.meets(b.box)) continue;
      if (j > i) {
        const std::string meet = surfaces_meet(a, b);
        if (!meet.empty()) verdict.defects.push_back("items " + std::to_string(i) + " and " + std::to_string(j) + ": " + meet);
      }
      for (int v : a.component_vertex) {
        const Where w = locate(a.points[v], b);
        if (w != Where::kOutside)
          verdict.defects.push_back(item(i) + ": vertex " + std::to_string(v) + " " + where_name(w) + " " + item(j));
      }
    }
  }
  return verdict;
}

}  // namespace ipack::test
