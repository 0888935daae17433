// Mesh repair with CGAL's Polygon Mesh Processing. Two stages: the polygon
// soup (vertices and faces as indices, where duplicates and degenerate faces
// are dropped and the faces made orientable), then a Surface_mesh (stitching,
// zero-area faces, holes, self-intersections, outward orientation). Whether
// the result is usable is not decided here but by check_mesh, the test every
// input passes.

#include "geometry/mesh_repair.h"

#include "geometry/mesh_autorefine.h"
#include "geometry/mesh_check.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/repair_self_intersections.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Polygon_mesh_processing/stitch_borders.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace ipack::geometry {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Polygon = std::vector<std::size_t>;

// ---- polygon soup --------------------------------------------------------

struct Soup {
  std::vector<Point> points;
  std::vector<Polygon> polygons;
};

Soup soup_of(const Mesh& mesh) {
  Soup soup;
  soup.points.reserve(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) soup.points.emplace_back(p[0], p[1], p[2]);
  soup.polygons.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) soup.polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  return soup;
}

/// Removes faces that use a vertex twice (after merging duplicate vertices a
/// sliver between two copies of a point becomes one); returns how many.
int remove_faces_with_repeated_corner(Soup& soup) {
  const auto repeated = [](const Polygon& p) { return p[0] == p[1] || p[1] == p[2] || p[0] == p[2]; };
  const std::size_t before = soup.polygons.size();
  soup.polygons.erase(std::remove_if(soup.polygons.begin(), soup.polygons.end(), repeated), soup.polygons.end());
  return int(before - soup.polygons.size());
}

/// Soup stage: merged vertices, no repeated corners, no duplicate faces,
/// orientable (non-manifold places split), as a Surface_mesh.
SurfaceMesh surface_of_soup(Soup soup, RepairReport& r) {
  r.vertices_merged = int(PMP::merge_duplicate_points_in_polygon_soup(soup.points, soup.polygons));
  r.degenerate_faces_removed += remove_faces_with_repeated_corner(soup);
  r.duplicate_faces_removed = int(PMP::merge_duplicate_polygons_in_polygon_soup(soup.points, soup.polygons));
  const std::size_t points_before = soup.points.size();
  PMP::orient_polygon_soup(soup.points, soup.polygons);
  r.vertices_split = int(soup.points.size() - points_before);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, sm);
  return sm;
}

// ---- surface mesh --------------------------------------------------------

Mesh mesh_of(const SurfaceMesh& sm) {
  Mesh mesh;
  std::vector<int> index(sm.number_of_vertices() + sm.number_of_removed_vertices(), -1);
  for (SurfaceMesh::Vertex_index v : sm.vertices()) {
    index[std::size_t(v)] = int(mesh.vertices.size());
    const Point& p = sm.point(v);
    mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (SurfaceMesh::Face_index f : sm.faces()) {
    Face face{};
    int k = 0;
    for (SurfaceMesh::Vertex_index v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      if (k < 3) face[std::size_t(k++)] = index[std::size_t(v)];
    mesh.faces.push_back(face);
  }
  return mesh;
}

/// A closed oriented manifold mesh (as autorefinement returns) as a Surface_mesh.
SurfaceMesh surface_of(const Mesh& mesh) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> vertex;
  for (const Vec3& p : mesh.vertices) vertex.push_back(sm.add_vertex(Point(p[0], p[1], p[2])));
  for (const Face& f : mesh.faces) sm.add_face(vertex[size_t(f[0])], vertex[size_t(f[1])], vertex[size_t(f[2])]);
  return sm;
}

int count_degenerate_faces(const SurfaceMesh& sm) {
  int n = 0;
  for (SurfaceMesh::Face_index f : sm.faces()) n += PMP::is_degenerate_triangle_face(f, sm);
  return n;
}

/// Zero-area faces (collinear corners) removed by CGAL's edge collapses and
/// flips; returns how many fewer degenerate faces there are.
int remove_zero_area_faces(SurfaceMesh& sm) {
  const int before = count_degenerate_faces(sm);
  if (before == 0) return 0;
  PMP::remove_degenerate_faces(sm);
  sm.collect_garbage();
  return before - count_degenerate_faces(sm);
}

/// Closes every hole with CGAL's minimal-area triangulation (no refinement,
/// no fairing: a planar hole is closed by a planar patch, so a cube that lost
/// a face gets its volume back exactly); counts the patches' area.
void close_holes(SurfaceMesh& sm, RepairReport& r) {
  std::vector<SurfaceMesh::Halfedge_index> borders;
  PMP::extract_boundary_cycles(sm, std::back_inserter(borders));
  if (borders.empty()) return;
  const double area_before = CGAL::to_double(PMP::area(sm));
  double patch_area = 0.0;
  for (SurfaceMesh::Halfedge_index h : borders) {
    std::vector<SurfaceMesh::Face_index> patch;
    PMP::triangulate_hole(sm, h, std::back_inserter(patch));
    if (patch.empty()) {
      ++r.holes_left;
      continue;
    }
    ++r.holes_closed;
    r.hole_faces_added += int(patch.size());
    for (SurfaceMesh::Face_index f : patch) patch_area += CGAL::to_double(PMP::face_area(f, sm));
  }
  const double closed_area = area_before + patch_area;
  r.hole_area_fraction = closed_area > 0.0 ? patch_area / closed_area : 1.0;
}

/// mesh_autorefine.cpp on a copy as an ipack mesh (that file keeps CGAL's
/// preconditions on; no CGAL type crosses between the two).
bool autorefine(SurfaceMesh& sm) {
  Mesh mesh = mesh_of(sm);
  if (!autorefine_mesh(mesh)) return false;
  sm = surface_of(mesh);
  return true;
}

/// CGAL's local repair: remove the faces involved, refill, smooth. Works in
/// place, so a throw leaves a mesh the final check judges.
void remove_self_intersections_locally(SurfaceMesh& sm) {
  try {
    PMP::experimental::remove_self_intersections(sm);
  } catch (const std::exception&) {
  }
  sm.collect_garbage();
}

/// Volume and extent of a surface, to judge what a self-intersection step
/// made of it.
struct Shape {
  double volume;
  Vec3 size;
};

Shape shape_of(const SurfaceMesh& sm) {
  const Mesh mesh = mesh_of(sm);
  return {std::abs(signed_volume(mesh)), bounding_box(mesh).size()};
}

/// Both self-intersection steps can "succeed" by throwing most of the part
/// away (autorefinement keeps the wrong side of a pinch: CGAL's cow became
/// 10 faces of volume 1e-9). A result is kept only if it keeps at least half
/// the volume and 90 % of the extent along every axis. Half, not more: the
/// union of two overlapping parts has less volume than their signed sum.
bool plausible(const SurfaceMesh& result, const Shape& before) {
  const Shape after = shape_of(result);
  return after.volume >= 0.5 * before.volume && after.volume <= 1.5 * before.volume &&
         (after.size.array() >= 0.9 * before.size.array()).all();
}

/// Removes self-intersections: for a closed mesh first by autorefinement,
/// which keeps the surface where it is and gives the solid it encloses (two
/// overlapping parts become their union), then by CGAL's local repair
/// (remove the faces involved, refill, smooth). Each on a copy, kept only
/// if plausible().
void remove_self_intersections(SurfaceMesh& sm, RepairReport& r) {
  if (!PMP::does_self_intersect(sm)) return;
  r.self_intersections_found = true;
  const Shape before = shape_of(sm);
  if (CGAL::is_closed(sm)) {
    SurfaceMesh trial = sm;
    if (autorefine(trial) && plausible(trial, before)) sm = std::move(trial);
  }
  if (PMP::does_self_intersect(sm)) {
    SurfaceMesh trial = sm;
    remove_self_intersections_locally(trial);
    if (plausible(trial, before)) sm = std::move(trial);
  }
  r.self_intersections_removed = !PMP::does_self_intersect(sm);
}

/// Outward faces: every closed component bounds a volume (nested shells
/// alternate); a self-intersecting mesh only gets each component outward.
void orient_outward(SurfaceMesh& sm, bool self_intersecting) {
  if (!CGAL::is_closed(sm)) return;
  if (self_intersecting)
    PMP::orient(sm, CGAL::parameters::outward_orientation(true));
  else
    PMP::orient_to_bound_a_volume(sm, CGAL::parameters::outward_orientation(true));
}

// ---- the exact difference of output against input --------------------------

/// A face as its three corner points in lexicographic order, and whether its
/// own corner order is an even permutation of that order (its orientation).
struct FaceKey {
  std::array<double, 9> corners;
  bool even;
};

FaceKey key_of(const Mesh& mesh, const Face& f) {
  std::array<int, 3> order{0, 1, 2};
  const auto less = [&](int a, int b) {
    const Vec3 &p = mesh.vertices[size_t(f[size_t(a)])], &q = mesh.vertices[size_t(f[size_t(b)])];
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  FaceKey key{};
  for (int i = 0; i < 3; ++i)
    for (int c = 0; c < 3; ++c) key.corners[size_t(3 * i + c)] = mesh.vertices[size_t(f[size_t(order[size_t(i)])])][c];
  // A sorted cyclic order (0 1 2, 1 2 0, 2 0 1) keeps the orientation.
  key.even = (order[0] + 1) % 3 == order[1];
  return key;
}

void compare_faces(const Mesh& before, const Mesh& after, RepairReport& r) {
  std::map<std::array<double, 9>, bool> input;  // corners -> orientation of the first such face
  for (const Face& f : before.faces) {
    const FaceKey k = key_of(before, f);
    input.emplace(k.corners, k.even);
  }
  std::map<std::array<double, 9>, bool> matched;
  for (const Face& f : after.faces) {
    const FaceKey k = key_of(after, f);
    const auto it = input.find(k.corners);
    if (it == input.end()) {
      ++r.faces_added;
      continue;
    }
    ++r.faces_kept;
    r.faces_reoriented += it->second != k.even;
    matched.emplace(k.corners, true);
  }
  r.faces_removed = int(input.size() - matched.size());
}

/// check_mesh's message without its "NAME: " prefix.
std::string defect_of(const Error& e, const std::string& name) {
  const std::string prefix = name + ": ";
  return e.message.rfind(prefix, 0) == 0 ? e.message.substr(prefix.size()) : e.message;
}

std::string percent(double fraction) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * fraction);
  return buffer;
}

/// Every edge, by its end points' coordinates (a soup of unshared vertices
/// counts), is used by exactly two faces: the signed volume means something.
bool is_closed(const Mesh& mesh) {
  std::map<std::array<double, 6>, int> uses;
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = mesh.vertices[size_t(f[size_t(k)])], &b = mesh.vertices[size_t(f[size_t((k + 1) % 3)])];
      const bool a_first = std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
      const Vec3 &p = a_first ? a : b, &q = a_first ? b : a;
      ++uses[{p[0], p[1], p[2], q[0], q[1], q[2]}];
    }
  return std::all_of(uses.begin(), uses.end(), [](const auto& u) { return u.second == 2; });
}

/// Every repair step, in order, on a mesh that fails check_mesh.
Mesh run_repair_steps(const Mesh& mesh, const RepairParams& params, RepairReport& r) {
  SurfaceMesh sm = surface_of_soup(soup_of(mesh), r);
  r.isolated_vertices_removed = int(PMP::remove_isolated_vertices(sm));
  r.edges_stitched = int(PMP::stitch_borders(sm));
  r.degenerate_faces_removed += remove_zero_area_faces(sm);
  close_holes(sm, r);
  if (params.remove_self_intersections) remove_self_intersections(sm, r);
  orient_outward(sm, r.self_intersections_found && !r.self_intersections_removed);
  sm.collect_garbage();
  return mesh_of(sm);
}

}  // namespace

Result<Mesh> repair_mesh(const Mesh& mesh, const std::string& name, const RepairParams& params, RepairReport* report) {
  RepairReport local;
  RepairReport& r = report ? *report : local;
  r = RepairReport{};
  r.vertices_before = int(mesh.vertices.size());
  r.faces_before = int(mesh.faces.size());
  r.volume_before = signed_volume(mesh);
  r.input_closed = is_closed(mesh);

  const auto finish = [&](const Mesh& out) {
    r.vertices_after = int(out.vertices.size());
    r.faces_after = int(out.faces.size());
    r.volume_after = signed_volume(out);
    compare_faces(mesh, out, r);
  };

  Mesh as_is = mesh;
  MeshReport checked;
  if (check_mesh(as_is, name, nullptr, &checked)) {
    r.changed = checked.flipped;
    finish(as_is);
    return as_is;
  }
  if (mesh.vertices.empty() || mesh.faces.empty())
    return make_error(ErrorKind::kEmpty, name + ": cannot be repaired: empty mesh");

  r.changed = true;
  Mesh repaired;
  try {
    repaired = run_repair_steps(mesh, params, r);
  } catch (const std::exception& e) {  // CGAL throws on configurations it does not handle
    const Error input_defect = check_mesh(as_is, name).error();
    return make_error(input_defect.kind, name + ": cannot be repaired: " + defect_of(input_defect, name) +
                                             " (CGAL failed: " + e.what() + ")");
  }
  finish(repaired);
  if (r.holes_closed > 0 && r.hole_area_fraction > params.max_hole_area_fraction)
    return make_error(ErrorKind::kOpenBoundary,
                      name + ": cannot be repaired: closing its " + std::to_string(r.holes_closed) +
                          (r.holes_closed == 1 ? " hole" : " holes") + " needs patches covering " +
                          percent(r.hole_area_fraction) + " of the surface, more than the " +
                          percent(params.max_hole_area_fraction) +
                          " repair invents (too much of the part is missing)");
  if (Status s = check_mesh(repaired, name, nullptr, nullptr); !s) {
    const std::string why = s.error().kind == ErrorKind::kOpenBoundary && r.holes_left > 0
                                ? " (CGAL's hole filling found no patch for " + std::to_string(r.holes_left) +
                                      (r.holes_left == 1 ? " hole)" : " holes)")
                                : "";
    return make_error(s.error().kind, name + ": cannot be repaired: " + defect_of(s.error(), name) + why);
  }
  r.volume_after = signed_volume(repaired);
  return repaired;
}

std::vector<std::string> describe_repair(const RepairReport& r) {
  std::vector<std::string> lines;
  const auto add = [&](int n, const std::string& what) {
    if (n > 0) lines.push_back(what.substr(0, what.find('#')) + std::to_string(n) + what.substr(what.find('#') + 1));
  };
  if (!r.changed) {
    lines.push_back("already clean (closed, manifold, outward, no self-intersections): unchanged");
  } else {
    add(r.vertices_merged, "merged # duplicate vertices");
    add(r.duplicate_faces_removed, "removed # duplicate faces");
    add(r.degenerate_faces_removed, "removed # degenerate (zero-area) faces");
    add(r.isolated_vertices_removed, "removed # vertices used by no face");
    add(r.vertices_split, "split # non-manifold vertices to make the faces orientable");
    add(r.edges_stitched, "stitched # pairs of coincident border edges");
    if (r.holes_closed > 0)
      lines.push_back("closed " + std::to_string(r.holes_closed) + (r.holes_closed == 1 ? " hole" : " holes") + " with " +
                      std::to_string(r.hole_faces_added) + " faces (" + percent(r.hole_area_fraction) +
                      " of the surface)");
    if (r.holes_left > 0)
      lines.push_back("found no patch for " + std::to_string(r.holes_left) + (r.holes_left == 1 ? " hole" : " holes"));
    if (r.self_intersections_found)
      lines.push_back(r.self_intersections_removed ? "removed self-intersections" : "self-intersections remain");
    add(r.faces_reoriented, "reversed # faces to orient the surface outward");
  }
  lines.push_back("vertices " + std::to_string(r.vertices_before) + " -> " + std::to_string(r.vertices_after) +
                  ", faces " + std::to_string(r.faces_before) + " -> " + std::to_string(r.faces_after) + " (" +
                  std::to_string(r.faces_kept) + " kept, " + std::to_string(r.faces_removed) + " removed, " +
                  std::to_string(r.faces_added) + " added)");
  char volume[160];
  if (r.input_closed)
    std::snprintf(volume, sizeof volume, "volume %.9g -> %.9g", r.volume_before, r.volume_after);
  else
    std::snprintf(volume, sizeof volume, "volume: input open (none) -> %.9g", r.volume_after);
  lines.push_back(volume);
  return lines;
}

}  // namespace ipack::geometry
