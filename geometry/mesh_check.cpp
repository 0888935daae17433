// Input checks. Everything before the self-intersection test is combinatorial
// or uses exact predicates, so a verdict never depends on a tolerance; only
// "zero volume" is relative to the mesh's size (see kZeroVolumeRelative).

#include "geometry/mesh_check.h"

#include "geometry/mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <unordered_map>

namespace ipack::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;

/// |V| below this times the bounding-box diagonal cubed counts as zero: far
/// below any printable part, far above the rounding of the volume sum.
constexpr double kZeroVolumeRelative = 1e-12;

Error fail(ErrorKind kind, const std::string& name, const std::string& what) {
  return make_error(kind, name + ": " + what);
}

std::string plural(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

uint64_t edge_key(int a, int b) {
  const auto lo = uint32_t(std::min(a, b)), hi = uint32_t(std::max(a, b));
  return (uint64_t(lo) << 32) | hi;
}

struct EdgeUse {
  int count = 0;     ///< faces using the undirected edge
  int forward = 0;   ///< of those, how many traverse it lo→hi
};

/// Union-find over small integer ids, used for the fans around a vertex.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    return x;
  }
  void unite(int a, int b) { parent[size_t(find(a))] = find(b); }
};

/// Number of vertices whose incident faces form more than one edge-connected
/// fan (a pinch); `first` receives the first such vertex. Assumes every edge
/// has at most two faces (checked before).
size_t count_pinched_vertices(const Mesh& mesh, int* first) {
  const size_t nv = mesh.vertices.size();
  std::vector<int> start(nv + 1, 0);
  for (const Face& f : mesh.faces)
    for (int v : f) ++start[size_t(v) + 1];
  for (size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<int> incident(static_cast<size_t>(start[nv]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t fi = 0; fi < mesh.faces.size(); ++fi)
    for (int v : mesh.faces[fi]) incident[size_t(fill[size_t(v)]++)] = int(fi);

  size_t pinched = 0;
  std::unordered_map<int, int> slot;
  for (size_t v = 0; v < nv; ++v) {
    const int b = start[v], e = start[v + 1];
    if (e - b < 2) continue;
    // Faces around v are joined when they share an edge (v, w): union the
    // faces through the link vertex w they have in common.
    slot.clear();
    DisjointSets ds(size_t(e - b));
    for (int k = b; k < e; ++k) {
      const Face& f = mesh.faces[size_t(incident[size_t(k)])];
      for (int w : f) {
        if (w == int(v)) continue;
        auto [it, inserted] = slot.try_emplace(w, k - b);
        if (!inserted) ds.unite(it->second, k - b);
      }
    }
    int roots = 0;
    for (int k = 0; k < e - b; ++k) roots += ds.find(k) == k;
    if (roots > 1) {
      if (pinched == 0 && first) *first = int(v);
      ++pinched;
    }
  }
  return pinched;
}

bool self_intersects(const Mesh& mesh) {
  SurfaceMesh sm;
  sm.reserve(SurfaceMesh::size_type(mesh.vertices.size()), SurfaceMesh::size_type(3 * mesh.faces.size() / 2),
             SurfaceMesh::size_type(mesh.faces.size()));
  std::vector<SurfaceMesh::Vertex_index> vh;
  vh.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) vh.push_back(sm.add_vertex(Point(p[0], p[1], p[2])));
  for (const Face& f : mesh.faces) {
    // The mesh is a closed oriented manifold here, so add_face cannot fail;
    // if it does anyway, let CGAL see a soup-equivalent verdict of "unsure".
    if (sm.add_face(vh[size_t(f[0])], vh[size_t(f[1])], vh[size_t(f[2])]) == SurfaceMesh::null_face()) return true;
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect<CGAL::Parallel_if_available_tag>(sm);
}

}  // namespace

Status check_mesh(Mesh& mesh, const std::string& name, std::vector<std::string>* warnings, MeshReport* report) {
  MeshReport local;
  MeshReport& r = report ? *report : local;
  r = MeshReport{};
  r.vertices = int(mesh.vertices.size());
  r.faces = int(mesh.faces.size());

  // 1. empty
  if (mesh.vertices.empty() || mesh.faces.empty())
    return fail(ErrorKind::kEmpty, name,
                "empty mesh (" + plural(mesh.vertices.size(), "vertex", "vertices") + ", " +
                    plural(mesh.faces.size(), "face", "faces") + ")");
  // 2. non-finite
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      return fail(ErrorKind::kNonFinite, name, "vertex " + std::to_string(i) + " has a non-finite coordinate");
  r.box = bounding_box(mesh);
  // 3. bad index
  const int nv = int(mesh.vertices.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i)
    for (int v : mesh.faces[i])
      if (v < 0 || v >= nv)
        return fail(ErrorKind::kBadIndex, name,
                    "face " + std::to_string(i) + " refers to vertex " + std::to_string(v) + " of " + std::to_string(nv));
  // 4. degenerate faces: repeated vertex, or three exactly collinear corners.
  {
    size_t count = 0, first = 0;
    for (size_t i = 0; i < mesh.faces.size(); ++i) {
      const Face& f = mesh.faces[i];
      bool bad = f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
      if (!bad) {
        const Vec3 &a = mesh.vertices[size_t(f[0])], &b = mesh.vertices[size_t(f[1])], &c = mesh.vertices[size_t(f[2])];
        bad = CGAL::collinear(Point(a[0], a[1], a[2]), Point(b[0], b[1], b[2]), Point(c[0], c[1], c[2]));
      }
      if (bad && count++ == 0) first = i;
    }
    if (count) {
      const Face& f = mesh.faces[first];
      return fail(ErrorKind::kDegenerateFace, name,
                  plural(count, "degenerate (zero-area) face", "degenerate (zero-area) faces") + " (first: face " +
                      std::to_string(first) + ", vertices " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " +
                      std::to_string(f[2]) + ")");
    }
  }
  // 5-7. edges: non-manifold, boundary, orientation.
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(mesh.faces.size() * 2);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[size_t(k)], b = f[size_t((k + 1) % 3)];
      EdgeUse& u = edges[edge_key(a, b)];
      ++u.count;
      u.forward += a < b;
    }
  auto describe = [](uint64_t key) {
    return std::to_string(key >> 32) + "-" + std::to_string(key & 0xffffffffu);
  };
  size_t nonmanifold = 0, boundary = 0, misoriented = 0;
  uint64_t first_nm = ~0ull, first_b = ~0ull, first_o = ~0ull;
  for (const auto& [key, u] : edges) {
    // Take the smallest key as "first" so messages do not depend on hashing.
    if (u.count > 2) { ++nonmanifold; first_nm = std::min(first_nm, key); }
    else if (u.count == 1) { ++boundary; first_b = std::min(first_b, key); }
    else if (u.forward != 1) { ++misoriented; first_o = std::min(first_o, key); }
  }
  r.closed = boundary == 0;
  if (nonmanifold)
    return fail(ErrorKind::kNonManifold, name,
                plural(nonmanifold, "non-manifold edge", "non-manifold edges") +
                    " shared by more than two faces (first at vertices " + describe(first_nm) + ")");
  int first_pinch = -1;
  if (const size_t pinched = count_pinched_vertices(mesh, &first_pinch))
    return fail(ErrorKind::kNonManifold, name,
                plural(pinched, "non-manifold vertex", "non-manifold vertices") +
                    " where separate fans of faces meet (first: vertex " + std::to_string(first_pinch) + ")");
  r.manifold = true;
  if (boundary)
    return fail(ErrorKind::kOpenBoundary, name,
                plural(boundary, "open boundary edge", "open boundary edges") + " (first at vertices " + describe(first_b) + ")");
  if (misoriented)
    return fail(ErrorKind::kInconsistentOrientation, name,
                plural(misoriented, "edge", "edges") +
                    " traversed twice in the same direction: faces are not consistently oriented (first at vertices " +
                    describe(first_o) + ")");
  r.oriented = true;

  // 8. volume sign and size. Checked before self-intersection (a cheap O(n)
  // test that names the more specific defect): a flat closed mesh has
  // overlapping coplanar faces, and "zero volume" says more than
  // "self-intersection".
  double volume = signed_volume(mesh);
  const double diag = r.box.size().norm();
  if (!(std::abs(volume) > kZeroVolumeRelative * diag * diag * diag))
    return fail(ErrorKind::kZeroVolume, name, "encloses zero volume (" + std::to_string(volume) + ", flat or collapsed mesh)");
  if (volume < 0) {
    flip_orientation(mesh);
    volume = -volume;
    r.flipped = true;
    if (warnings) warnings->push_back(name + ": faces were oriented inward (negative volume); flipped to outward");
  }
  r.volume = volume;

  // 9. self-intersection (exact predicates).
  if (self_intersects(mesh)) {
    r.self_intersecting = true;
    return fail(ErrorKind::kSelfIntersection, name, "surface intersects itself");
  }
  return Ok{};
}

Result<Mesh> load_checked_mesh(const std::string& path, std::vector<std::string>* warnings, MeshReport* report) {
  Result<Mesh> mesh = read_mesh(path);
  if (!mesh) return mesh;
  if (Status s = check_mesh(*mesh, path, warnings, report); !s) return s.error();
  return mesh;
}

}  // namespace ipack::geometry
