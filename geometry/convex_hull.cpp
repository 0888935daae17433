#include "geometry/convex_hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/convex_hull_3.h>

#include <vector>

namespace ipack::geometry {

double convex_hull_volume(const Mesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (mesh.vertices.size() < 4) return 0.0;
  std::vector<K::Point_3> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  CGAL::Surface_mesh<K::Point_3> hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  // Coplanar input gives a polygon (or less), which bounds no volume.
  if (hull.number_of_faces() < 4 || !CGAL::is_closed(hull) || !CGAL::is_triangle_mesh(hull)) return 0.0;
  return CGAL::Polygon_mesh_processing::volume(hull);
}

}  // namespace ipack::geometry
