#include "geometry/cat_cells.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

// Every CAT facet of Fig. 2 between the labels X and Y of one tetrahedron lies
// on the plane  Σ_{k∈X} λ_k = Σ_{k∈Y} λ_k  (λ the barycentric coordinates):
// the corner points m(xy), f(xy·), g all satisfy it. So the quads are planar,
// X's vertices are at +1, Y's at −1 and third-label vertices at 0 of that
// affine function. Orientation uses this: the normal points to where the X
// vertices sit and away from the Y vertices, which stays well defined even in
// thin tetrahedra where one vertex alone would be too close to the plane.

namespace ipack::geometry {
namespace {

// A triangle whose doubled area is below this times the squared longest tet
// edge is treated as degenerate (a numerically flat piece has no usable normal).
constexpr double kFlatEps = 1e-12;

struct Groups {
  int count = 0;
  int label[4];
  int size[4];
  int idx[4][4];
};

// Vertices grouped by label; groups sorted by size, then label, so the cases
// of Fig. 2 read as A | B | C C with the singletons first.
Groups group_labels(const std::array<int, 4>& labels) {
  Groups g;
  for (int k = 0; k < 4; ++k) {
    int j = 0;
    while (j < g.count && g.label[j] != labels[k]) ++j;
    if (j == g.count) {
      g.label[j] = labels[k];
      g.size[j] = 0;
      ++g.count;
    }
    g.idx[j][g.size[j]++] = k;
  }
  for (int a = 1; a < g.count; ++a)  // insertion sort of at most 4 groups
    for (int b = a; b > 0; --b) {
      const bool less = g.size[b] < g.size[b - 1] || (g.size[b] == g.size[b - 1] && g.label[b] < g.label[b - 1]);
      if (!less) break;
      std::swap(g.label[b], g.label[b - 1]);
      std::swap(g.size[b], g.size[b - 1]);
      std::swap(g.idx[b], g.idx[b - 1]);
    }
  return g;
}

int facet_count(const Groups& g) {
  switch (g.count) {
    case 2: return 1;
    case 3: return 3;
    case 4: return 6;
    default: return 0;
  }
}

// One separating facet: a triangle or a planar quad between groups x and y.
struct Facet {
  int x = 0, y = 0;
  int n = 0;
  std::array<Vec3, 4> p;
};

int tet_facets(const std::array<Vec3, 4>& c, const Groups& g, std::array<Facet, 6>& out) {
  auto m = [&](int a, int b) -> Vec3 { return 0.5 * (c[a] + c[b]); };
  auto f = [&](int a, int b, int d) -> Vec3 { return (c[a] + c[b] + c[d]) / 3.0; };
  switch (g.count) {
    case 2: {
      Facet& fa = out[0];
      fa.x = 0;
      fa.y = 1;
      if (g.size[0] == 1) {  // 1+3
        const int a = g.idx[0][0];
        fa.n = 3;
        for (int k = 0; k < 3; ++k) fa.p[k] = m(a, g.idx[1][k]);
      } else {  // 2+2
        const int a1 = g.idx[0][0], a2 = g.idx[0][1], b1 = g.idx[1][0], b2 = g.idx[1][1];
        fa.n = 4;
        fa.p = {m(a1, b1), m(a1, b2), m(a2, b2), m(a2, b1)};
      }
      return 1;
    }
    case 3: {  // 1+1+2: A | B | C C
      const int a = g.idx[0][0], b = g.idx[1][0], c1 = g.idx[2][0], c2 = g.idx[2][1];
      const Vec3 f1 = f(a, b, c1), f2 = f(a, b, c2);
      out[0].x = 0, out[0].y = 1, out[0].n = 3, out[0].p = {m(a, b), f1, f2, Vec3::Zero()};
      out[1].x = 0, out[1].y = 2, out[1].n = 4, out[1].p = {m(a, c1), f1, f2, m(a, c2)};
      out[2].x = 1, out[2].y = 2, out[2].n = 4, out[2].p = {m(b, c1), f1, f2, m(b, c2)};
      return 3;
    }
    case 4: {  // 1+1+1+1
      const Vec3 gc = 0.25 * (c[0] + c[1] + c[2] + c[3]);
      int k = 0;
      for (int x = 0; x < 4; ++x)
        for (int y = x + 1; y < 4; ++y) {
          int z = -1, w = -1;
          for (int o = 0; o < 4; ++o)
            if (o != x && o != y) (z < 0 ? z : w) = o;
          const int vx = g.idx[x][0], vy = g.idx[y][0], vz = g.idx[z][0], vw = g.idx[w][0];
          out[k].x = x, out[k].y = y, out[k].n = 4;
          out[k].p = {m(vx, vy), f(vx, vy, vz), gc, f(vx, vy, vw)};
          ++k;
        }
      return 6;
    }
    default: return 0;
  }
}

double max_sq_edge(const std::array<Vec3, 4>& c) {
  double l2 = 0.0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) l2 = std::max(l2, (c[a] - c[b]).squaredNorm());
  return l2;
}

// Unit normal toward group x for the plane through q with (unnormalised)
// direction `dir`; false when the piece is too flat to orient.
bool orient_toward(const std::array<Vec3, 4>& c, const Groups& g, int x, int y, const Vec3& q, const Vec3& dir,
                   double l2, Vec3& normal) {
  const double len = dir.norm();
  if (!(len > kFlatEps * l2)) return false;
  const Vec3 n = dir / len;
  double s = 0.0;
  for (int k = 0; k < g.size[x]; ++k) s += (c[g.idx[x][k]] - q).dot(n);
  for (int k = 0; k < g.size[y]; ++k) s -= (c[g.idx[y][k]] - q).dot(n);
  if (!(std::abs(s) > kFlatEps * std::sqrt(l2))) return false;
  normal = s > 0 ? n : Vec3(-n);
  return true;
}

void append_triangles(const std::array<Vec3, 4>& c, const Groups& g, std::vector<CatTriangle>& out) {
  std::array<Facet, 6> facets;
  const int nf = tet_facets(c, g, facets);
  if (nf == 0) return;
  const double l2 = max_sq_edge(c);
  for (int i = 0; i < nf; ++i) {
    const Facet& fa = facets[i];
    const int ntri = fa.n == 3 ? 1 : 2;
    for (int side = 0; side < 2; ++side) {
      const int owner = side == 0 ? fa.x : fa.y, other = side == 0 ? fa.y : fa.x;
      for (int t = 0; t < ntri; ++t) {
        CatTriangle tri;
        tri.corners = t == 0 ? std::array<Vec3, 3>{fa.p[0], fa.p[1], fa.p[2]} : std::array<Vec3, 3>{fa.p[0], fa.p[2], fa.p[3]};
        const Vec3 q = (tri.corners[0] + tri.corners[1] + tri.corners[2]) / 3.0;
        const Vec3 dir = (tri.corners[1] - tri.corners[0]).cross(tri.corners[2] - tri.corners[0]);
        if (!orient_toward(c, g, owner, other, q, dir, l2, tri.normal)) continue;
        tri.owner = g.label[owner];
        tri.other = g.label[other];
        out.push_back(tri);
      }
    }
  }
}

std::array<Vec3, 4> corners_of(const LabelledTets& lt, const std::array<int, 4>& t) {
  return {lt.points[t[0]], lt.points[t[1]], lt.points[t[2]], lt.points[t[3]]};
}

std::array<int, 4> labels_of(const LabelledTets& lt, const std::array<int, 4>& t) {
  return {lt.labels[t[0]], lt.labels[t[1]], lt.labels[t[2]], lt.labels[t[3]]};
}

bool mixed(const std::array<int, 4>& l) { return l[0] != l[1] || l[0] != l[2] || l[0] != l[3]; }

}  // namespace

std::vector<CatTriangle> cat_triangles_of_tet(const std::array<Vec3, 4>& corners, const std::array<int, 4>& labels) {
  std::vector<CatTriangle> out;
  append_triangles(corners, group_labels(labels), out);
  return out;
}

std::vector<CatTriangle> all_cat_triangles(const LabelledTets& tets) {
  std::vector<CatTriangle> out;
  for (const auto& t : tets.tets) {
    const auto labels = labels_of(tets, t);
    if (mixed(labels)) append_triangles(corners_of(tets, t), group_labels(labels), out);
  }
  return out;
}

PointConstraints cat_point_constraints(const LabelledTets& lt) {
  // Constraints come from the planes of whole facets: a quad's two triangles
  // lie on one plane (see the top of this file), so one half-space per facet
  // and owner is the same constraint set as one per triangle, at half the size.
  const int np = int(lt.points.size());
  PointConstraints pc;
  pc.offsets.assign(np + 1, 0);

  std::vector<int> mixed_tets;
  for (int t = 0; t < int(lt.tets.size()); ++t)
    if (mixed(labels_of(lt, lt.tets[t]))) mixed_tets.push_back(t);
  const int nm = int(mixed_tets.size());
  if (nm == 0) return pc;

  // Planes of every mixed tet in compressed rows; a degenerate one keeps its
  // slot with owner -1 so the offsets can be computed from the labels alone.
  std::vector<int> tet_off(nm + 1, 0);
  for (int i = 0; i < nm; ++i) tet_off[i + 1] = tet_off[i] + 2 * facet_count(group_labels(labels_of(lt, lt.tets[mixed_tets[i]])));
  std::vector<HalfSpace> tet_planes(tet_off[nm]);
  std::vector<int> tet_owner(tet_off[nm], -1);
  tbb::parallel_for(tbb::blocked_range<int>(0, nm, 256), [&](const tbb::blocked_range<int>& r) {
    std::array<Facet, 6> facets;
    for (int i = r.begin(); i != r.end(); ++i) {
      const auto& t = lt.tets[mixed_tets[i]];
      const auto c = corners_of(lt, t);
      const Groups g = group_labels(labels_of(lt, t));
      const int nf = tet_facets(c, g, facets);
      const double l2 = max_sq_edge(c);
      int slot = tet_off[i];
      for (int k = 0; k < nf; ++k, slot += 2) {
        const Facet& fa = facets[k];
        Vec3 q = Vec3::Zero();
        for (int j = 0; j < fa.n; ++j) q += fa.p[j];
        q /= double(fa.n);
        const Vec3 dir = fa.n == 3 ? Vec3((fa.p[1] - fa.p[0]).cross(fa.p[2] - fa.p[0]))
                                   : Vec3((fa.p[2] - fa.p[0]).cross(fa.p[3] - fa.p[1]));
        Vec3 n;
        if (!orient_toward(c, g, fa.x, fa.y, q, dir, l2, n)) continue;
        tet_planes[slot] = {q, n, g.label[fa.y]};
        tet_owner[slot] = g.label[fa.x];
        tet_planes[slot + 1] = {q, -n, g.label[fa.x]};
        tet_owner[slot + 1] = g.label[fa.y];
      }
    }
  });

  // Incident mixed tets per object point, in ascending tet order (deterministic).
  std::vector<int> inc_off(np + 1, 0);
  for (int i = 0; i < nm; ++i)
    for (int v : lt.tets[mixed_tets[i]])
      if (lt.labels[v] >= 1) ++inc_off[v + 1];
  std::partial_sum(inc_off.begin(), inc_off.end(), inc_off.begin());
  std::vector<int> inc(inc_off[np]);
  {
    std::vector<int> cursor(inc_off.begin(), inc_off.end() - 1);
    for (int i = 0; i < nm; ++i)
      for (int v : lt.tets[mixed_tets[i]])
        if (lt.labels[v] >= 1) inc[cursor[v]++] = i;
  }

  auto for_each_plane = [&](int v, auto&& fn) {
    const int label = lt.labels[v];
    for (int e = inc_off[v]; e < inc_off[v + 1]; ++e) {
      const int i = inc[e];
      for (int s = tet_off[i]; s < tet_off[i + 1]; ++s)
        if (tet_owner[s] == label) fn(tet_planes[s]);
    }
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 1024), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v != r.end(); ++v) {
      int count = 0;
      for_each_plane(v, [&](const HalfSpace&) { ++count; });
      pc.offsets[v + 1] = count;
    }
  });
  std::partial_sum(pc.offsets.begin(), pc.offsets.end(), pc.offsets.begin());
  pc.planes.resize(pc.offsets[np]);
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 1024), [&](const tbb::blocked_range<int>& r) {
    for (int v = r.begin(); v != r.end(); ++v) {
      int at = pc.offsets[v];
      for_each_plane(v, [&](const HalfSpace& h) { pc.planes[at++] = h; });
    }
  });
  return pc;
}

std::vector<std::vector<int>> cdt_cells(const LabelledTets& lt) {
  int max_label = -1;
  for (int l : lt.labels) max_label = std::max(max_label, l);
  std::vector<std::vector<int>> cells(max_label + 1);
  for (int t = 0; t < int(lt.tets.size()); ++t) {
    const auto l = labels_of(lt, lt.tets[t]);
    for (int k = 0; k < 4; ++k) {
      bool first = true;
      for (int j = 0; j < k; ++j) first = first && l[j] != l[k];
      if (first && l[k] >= 0) cells[l[k]].push_back(t);
    }
  }
  return cells;
}

}  // namespace ipack::geometry
