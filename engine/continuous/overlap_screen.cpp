#include "engine/continuous/overlap_screen.h"

#include "engine/object_geometry.h"
#include "vdb/level_set.h"

#include <algorithm>
#include <cmath>

namespace ipack::engine {
namespace {

struct Ball {
  Vec3 centre;
  double radius;
};

Ball triangle_ball(const geometry::PlacedMesh& m, const geometry::Face& f) {
  const Vec3& p = m.points[f[0]];
  const Vec3& q = m.points[f[1]];
  const Vec3& r = m.points[f[2]];
  const Vec3 c = (p + q + r) / 3.0;
  const double radius = std::sqrt(std::max({(p - c).squaredNorm(), (q - c).squaredNorm(), (r - c).squaredNorm()}));
  return {c, radius};
}

bool box_meets(const Vec3& lo, const Vec3& hi, const geometry::Box3& box) {
  return (lo.array() <= box.hi.array()).all() && (box.lo.array() <= hi.array()).all();
}

// Lower bound of the signed world distance from x to the object's surface (0: unknown).
double object_distance_bound(const Problem& problem, const ObjectState& object, const Vec3& x) {
  const vdb::LevelSet* ls = problem.shapes[object.shape].level_set.get();
  if (!ls) return 0.0;
  return object.pose.scale * ls->distance_bound(rest_point(problem, object, x));
}

}  // namespace

bool screen_apart(const Problem& problem, const ObjectState& object_a, const geometry::PlacedMesh& a,
                  const ObjectState& object_b, const geometry::PlacedMesh& b) {
  if (!problem.shapes[object_a.shape].level_set || !problem.shapes[object_b.shape].level_set) return false;
  if (a.points.empty() || b.points.empty()) return false;
  const double gap = problem.solver_clearance();
  geometry::Box3 near_a = a.box;
  near_a.lo.array() -= gap;
  near_a.hi.array() += gap;
  for (const geometry::Face& f : *b.faces) {
    const Vec3& p = b.points[f[0]];
    const Vec3& q = b.points[f[1]];
    const Vec3& r = b.points[f[2]];
    if (!box_meets(p.cwiseMin(q).cwiseMin(r), p.cwiseMax(q).cwiseMax(r), near_a)) continue;
    const Ball ball = triangle_ball(b, f);
    if (!(object_distance_bound(problem, object_a, ball.centre) > ball.radius + gap)) return false;
  }
  // Surfaces apart and b's surface in a's box all outside a; b is not in a
  // when some point of b is outside a: a triangle outside a's box is, and
  // otherwise the triangles just checked are.
  // a is not in b when one vertex of each of a's components is outside b.
  for (int v : *a.components)
    if (!(object_distance_bound(problem, object_b, a.points[v]) > 0.0)) return false;
  return true;
}

bool screen_inside_container(const Problem& problem, const geometry::PlacedMesh& object) {
  const vdb::LevelSet* ls = problem.container_level_set.get();
  if (!ls || object.points.empty()) return false;
  // The field says the object's surface is in free space; it cannot say that
  // no shell of the container (an obstacle) lies inside the object. A shell
  // inside has its representative vertex in the object's box.
  const geometry::PlacedMesh& container = *problem.container_placed;
  for (int v : *container.components)
    if (box_meets(container.points[v], container.points[v], object.box)) return false;
  for (const geometry::Face& f : *object.faces) {
    const Ball ball = triangle_ball(object, f);
    if (!(ls->distance_bound(ball.centre) < -(ball.radius + problem.solver_wall_clearance()))) return false;
  }
  return true;
}

}  // namespace ipack::engine
