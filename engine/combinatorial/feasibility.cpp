#include "engine/combinatorial/feasibility.h"

#include "engine/rotation_mode.h"
#include "geometry/exact_intersect.h"
#include "vdb/free_space.h"

#include <algorithm>
#include <cmath>

namespace ipack::engine {
namespace {

// Lattice points per box axis of a shape's interior sample.
constexpr int kLattice = 12;

std::vector<Vec3> interior_points(const Shape& shape) {
  const geometry::PlacedMesh placed = geometry::make_placed_mesh(shape.mesh, shape.mesh.vertices, shape.components);
  const geometry::MeshQuery query(placed);
  const geometry::Box3 box = placed.box;
  const Vec3 step = box.size() / kLattice;
  std::vector<Vec3> out;
  for (int k = 0; k < kLattice; ++k)
    for (int j = 0; j < kLattice; ++j)
      for (int i = 0; i < kLattice; ++i) {
        const Vec3 p = box.lo + step.cwiseProduct(Vec3(i + 0.5, j + 0.5, k + 0.5));
        if (query.side(p) == geometry::Side::kInside) out.push_back(p - shape.centroid);
      }
  return out;
}

}  // namespace

FeasibilityScreen::FeasibilityScreen(const Problem& problem, const FreeSpaceTracker& tracker, FeasibilityParams params)
    : problem_(problem), tracker_(tracker), params_(params) {
  for (const Shape& s : problem.shapes) interior_.push_back(interior_points(s));
}

double FeasibilityScreen::best_overlap(const vdb::FreeSpaceField& field, int shape, const Hole& hole,
                                       geometry::Rng& rng) const {
  const std::vector<Vec3>& points = interior_[shape];
  if (points.empty()) return 0.0;
  const double deep = -field.error_bound();
  double best = 1.0;
  for (int turn = 0; turn < params_.turns && best > 0.0; ++turn) {
    const Mat3 r = random_turn(problem_.shapes[shape].rotation, rng, M_PI);
    int inside = 0;
    for (const Vec3& p : points) inside += field.distance(hole.centre + r * p) < deep;
    best = std::min(best, static_cast<double>(inside) / static_cast<double>(points.size()));
  }
  return best;
}

Feasibility FeasibilityScreen::check(const vdb::FreeSpaceField& field, int shape, const Hole& hole,
                                     geometry::Rng& rng) const {
  const double inscribed = field.inscribed_radius(tracker_.field_shape(shape));
  if (params_.needed_scale * inscribed > hole.radius + field.error_bound()) return Feasibility::kInscribedTooLarge;
  if (best_overlap(field, shape, hole, rng) > params_.overlap_bound) return Feasibility::kOverlapTooLarge;
  return Feasibility::kMayFit;
}

}  // namespace ipack::engine
