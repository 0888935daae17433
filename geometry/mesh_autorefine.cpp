// CGAL_DEBUG before any CGAL header: preconditions and assertions throw
// CGAL::Failure_exception instead of being compiled out by NDEBUG (see the
// header). Only this file's own instantiations (exact-constructions meshes)
// carry the checks.
#define CGAL_DEBUG 1

#include "geometry/mesh_autorefine.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <exception>
#include <vector>

namespace ipack::geometry {
namespace {

using ExactK = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<ExactK::Point_3>;

}  // namespace

bool autorefine_mesh(Mesh& mesh) {
  try {
    ExactMesh exact;
    std::vector<ExactMesh::Vertex_index> vertex;
    for (const Vec3& p : mesh.vertices) vertex.push_back(exact.add_vertex(ExactK::Point_3(p[0], p[1], p[2])));
    for (const Face& f : mesh.faces)
      if (exact.add_face(vertex[size_t(f[0])], vertex[size_t(f[1])], vertex[size_t(f[2])]) == ExactMesh::null_face())
        return false;
    if (!CGAL::Polygon_mesh_processing::experimental::autorefine_and_remove_self_intersections(exact)) return false;
    Mesh rounded;
    std::vector<int> index(exact.number_of_vertices() + exact.number_of_removed_vertices(), -1);
    for (ExactMesh::Vertex_index v : exact.vertices()) {
      index[std::size_t(v)] = int(rounded.vertices.size());
      const ExactK::Point_3& p = exact.point(v);
      rounded.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    }
    for (ExactMesh::Face_index f : exact.faces()) {
      Face face{};
      int k = 0;
      for (ExactMesh::Vertex_index v : CGAL::vertices_around_face(exact.halfedge(f), exact))
        if (k < 3) face[std::size_t(k++)] = index[std::size_t(v)];
      rounded.faces.push_back(face);
    }
    mesh = std::move(rounded);
    return true;
  } catch (const std::exception&) {  // CGAL::Failure_exception, or a triple intersection it does not handle
    return false;
  }
}

}  // namespace ipack::geometry
