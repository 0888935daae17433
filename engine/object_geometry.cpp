#include "engine/object_geometry.h"

namespace ipack::engine {

geometry::PlacedMesh placed_object(const Problem& problem, const ObjectState& object) {
  if (object.pose.scale == 1.0) return placed_object_rigid(problem, object);
  const Shape& shape = problem.shapes[object.shape];
  std::vector<Vec3> points;
  points.reserve(shape.mesh.vertices.size());
  for (const Vec3& v : shape.mesh.vertices) points.push_back(object.pose.apply(v, shape.centroid));
  return geometry::make_placed_mesh(shape.mesh, std::move(points), shape.components);
}

geometry::PlacedMesh placed_object_rigid(const Problem& problem, const ObjectState& object) {
  const Shape& shape = problem.shapes[object.shape];
  return geometry::make_placed_mesh(shape.mesh,
                                    geometry::transformed_vertices(shape.mesh, object.pose.rigid(shape.centroid)),
                                    shape.components);
}

geometry::Box3 ball_box(const Problem& problem, const ObjectState& object) {
  // Relative 1e-6 covers the layout's R·v + (p − R·c0) rounding at any size.
  const double r = object.pose.scale * problem.shapes[object.shape].radius * (1.0 + 1e-6) +
                   1e-9 * object.pose.position.cwiseAbs().maxCoeff();
  geometry::Box3 box;
  box.lo = object.pose.position - Vec3::Constant(r);
  box.hi = object.pose.position + Vec3::Constant(r);
  return box;
}

bool same_pose(const geometry::ScaledPose& a, const geometry::ScaledPose& b) {
  return a.scale == b.scale && a.rotation == b.rotation && a.position == b.position;
}

Vec3 rest_point(const Problem& problem, const ObjectState& object, const Vec3& world) {
  return problem.shapes[object.shape].centroid +
         object.pose.rotation.transpose() * (world - object.pose.position) / object.pose.scale;
}

void nearby_surface_points(const Problem& problem, const ObjectState& object, const Vec3& world, double radius,
                           double same_direction_cos, std::vector<Vec3>& out) {
  const Shape& shape = problem.shapes[object.shape];
  shape.rest_surface->query.nearby_points(rest_point(problem, object, world), radius / object.pose.scale,
                                          same_direction_cos, out);
  for (Vec3& c : out) c = object.pose.position + object.pose.scale * (object.pose.rotation * (c - shape.centroid));
}

double coverage(const Problem& problem, const State& state) {
  double packed = 0.0;
  for (const ObjectState& o : state.objects) packed += std::pow(o.pose.scale, 3) * problem.shapes[o.shape].volume;
  return packed / problem.container_volume;
}

double full_size_coverage(const Problem& problem, const State& state) {
  double packed = 0.0;
  for (const ObjectState& o : state.objects)
    if (o.pose.scale >= 1.0) packed += problem.shapes[o.shape].volume;
  return packed / problem.container_volume;
}

int count_full_size(const State& state) {
  int n = 0;
  for (const ObjectState& o : state.objects) n += o.pose.scale >= 1.0;
  return n;
}

Progress progress_of(const Problem& problem, const State& state, const char* stage, double barrier, int iteration,
                     const Observer& observer) {
  Progress pg;
  pg.stage = stage;
  pg.within = observer.stage();
  pg.round = observer.round();
  pg.barrier = barrier;
  pg.iteration = iteration;
  pg.full_size = count_full_size(state);
  pg.objects = static_cast<int>(state.objects.size());
  pg.requested = problem.requested();
  pg.coverage = coverage(problem, state);
  pg.seconds = observer.seconds();
  return pg;
}

}  // namespace ipack::engine
