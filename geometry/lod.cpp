#include "geometry/lod.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace ipack::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
namespace SMS = CGAL::Surface_mesh_simplification;

// Fewer vertices than this make a level too coarse to say anything about the
// shape (a collapsed cube); such levels are not produced.
constexpr int kMinLodVertices = 12;

Result<SurfaceMesh> to_surface_mesh(const Mesh& mesh) {
  SurfaceMesh sm;
  if (mesh.vertices.empty() || mesh.faces.empty()) return make_error(ErrorKind::kEmpty, "simplify: the mesh is empty");
  sm.reserve(mesh.vertices.size(), 3 * mesh.faces.size() / 2, mesh.faces.size());
  for (const Vec3& v : mesh.vertices) sm.add_vertex(K::Point_3(v.x(), v.y(), v.z()));
  const int nv = int(mesh.vertices.size());
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const Face& f = mesh.faces[i];
    for (int k : f)
      if (k < 0 || k >= nv) return make_error(ErrorKind::kBadIndex, "simplify: face " + std::to_string(i) + " refers to a missing vertex");
    const auto fi = sm.add_face(SurfaceMesh::Vertex_index(f[0]), SurfaceMesh::Vertex_index(f[1]), SurfaceMesh::Vertex_index(f[2]));
    if (fi == SurfaceMesh::null_face())
      return make_error(ErrorKind::kNonManifold, "simplify: face " + std::to_string(i) + " makes the mesh non-manifold");
  }
  return sm;
}

Mesh from_surface_mesh(SurfaceMesh& sm) {
  sm.collect_garbage();
  Mesh mesh;
  mesh.vertices.reserve(sm.number_of_vertices());
  for (auto v : sm.vertices()) {
    const auto& p = sm.point(v);
    mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  mesh.faces.reserve(sm.number_of_faces());
  for (auto f : sm.faces()) {
    Face face;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) face[k++] = int(v);
    mesh.faces.push_back(face);
  }
  return mesh;
}

// Collapses edges (Lindstrom–Turk cost and placement) until at most
// `max_edges` remain or no collapse is allowed.
void collapse_to(SurfaceMesh& sm, std::size_t max_edges) {
  if (sm.number_of_edges() <= max_edges) return;
  SMS::Count_stop_predicate<SurfaceMesh> stop(max_edges + 1);  // stops once edges < threshold
  SMS::edge_collapse(sm, stop,
                     CGAL::parameters::get_cost(SMS::LindstromTurk_cost<SurfaceMesh>())
                         .get_placement(SMS::LindstromTurk_placement<SurfaceMesh>()));
}

std::size_t edges_for_vertices(const SurfaceMesh& sm, int vertices) {
  // Each collapse of a closed mesh removes one vertex and three edges.
  const long long removed = std::max<long long>(0, (long long)sm.number_of_vertices() - vertices);
  return std::size_t(std::max<long long>(0, (long long)sm.number_of_edges() - 3 * removed));
}

}  // namespace

Result<Mesh> simplify_mesh(const Mesh& mesh, int target_vertices) {
  if (target_vertices < 4)
    return make_error(ErrorKind::kInvalidArgument, "simplify: target of " + std::to_string(target_vertices) + " vertices, at least 4 needed");
  auto sm = to_surface_mesh(mesh);
  if (!sm.ok()) return sm.error();
  collapse_to(*sm, edges_for_vertices(*sm, target_vertices));
  return from_surface_mesh(*sm);
}

Result<std::vector<LodLevel>> build_lod_chain(const Mesh& mesh, const std::vector<double>& edge_ratios) {
  for (double r : edge_ratios)
    if (!(r > 0.0 && r <= 1.0))
      return make_error(ErrorKind::kInvalidArgument, "lod: edge ratio " + std::to_string(r) + " is not in (0, 1]");
  auto sm = to_surface_mesh(mesh);
  if (!sm.ok()) return sm.error();
  const double e0 = double(sm->number_of_edges());
  std::vector<double> ratios(edge_ratios);
  std::sort(ratios.begin(), ratios.end(), std::greater<double>());
  ratios.erase(std::unique(ratios.begin(), ratios.end()), ratios.end());

  // Finest to coarsest, each level simplified from the previous one: the
  // Lindstrom–Turk cost is memoryless (it looks only at the current mesh), so
  // this matches simplifying the original each time at a fraction of the cost.
  std::vector<LodLevel> coarse_first;
  std::size_t finer_vertices = sm->number_of_vertices();
  const std::size_t min_edges = edges_for_vertices(*sm, kMinLodVertices);
  for (double r : ratios) {
    if (r >= 1.0) continue;
    const std::size_t target = std::max<std::size_t>(std::size_t(std::llround(r * e0)), min_edges);
    collapse_to(*sm, target);
    const std::size_t nv = sm->number_of_vertices();
    const double achieved = double(sm->number_of_edges()) / e0;
    // A level that could not get near its ratio (the mesh is too small) or
    // that is no coarser than the previous one adds nothing.
    if (nv >= finer_vertices || achieved > 1.5 * r) continue;
    finer_vertices = nv;
    SurfaceMesh copy = *sm;
    coarse_first.push_back({from_surface_mesh(copy), achieved});
  }
  std::reverse(coarse_first.begin(), coarse_first.end());
  coarse_first.push_back({mesh, 1.0});
  return coarse_first;
}

double lod_edge_ratio(double scale, double alpha, double beta) {
  const double k = std::clamp(scale, 0.0, 1.0);
  return std::min(1.0, alpha * std::pow(1.0 + std::pow(alpha, 1.0 / beta) - k, -beta));
}

int choose_lod_level(const std::vector<LodLevel>& chain, double ratio) {
  for (int i = 0; i < int(chain.size()); ++i)
    if (chain[i].edge_ratio >= ratio) return i;
  return int(chain.size()) - 1;
}

}  // namespace ipack::geometry
