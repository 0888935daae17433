#pragma once
// World geometry of solver objects: the one place that turns an ObjectState
// into points, so every check uses the same arithmetic.

#include "engine/observer.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// The object's original mesh at its pose, for exact checks: x = p + s·R·(v − c0),
/// and at scale exactly 1 the layout's arithmetic (placed_object_rigid), so
/// that what the solver checks is what the layout file defines.
geometry::PlacedMesh placed_object(const Problem& problem, const ObjectState& object);

/// The object's original mesh at scale 1 with the layout's arithmetic
/// (x = R·v + (p − R·c0)), exactly what the layout file will define.
geometry::PlacedMesh placed_object_rigid(const Problem& problem, const ObjectState& object);

/// The box of the ball that holds the object at its pose in any turn
/// (centre `position`, radius scale · bounding radius, a little wider for
/// the layout's rounding): a superset of placed_object(...).box that costs
/// no mesh transform, for broad phases that must not grow with the scene.
geometry::Box3 ball_box(const Problem& problem, const ObjectState& object);

/// The same pose bit for bit (scale, rotation, position): what incremental
/// structures (the guard's checks, the free-space field, the hole pool)
/// test to know an object did not move.
bool same_pose(const geometry::ScaledPose& a, const geometry::ScaledPose& b);

/// A world point back in the object's rest frame (its mesh's coordinates):
/// c0 + Rᵀ·(x − p)/s, the inverse of x = p + s·R·(v − c0).
Vec3 rest_point(const Problem& problem, const ObjectState& object, const Vec3& world);

/// geometry::MeshQuery::nearby_points of the object's original surface at
/// its pose (x = p + s·R·(v − c0)), asked of its shape's rest surface
/// (Shape::rest_surface, built once): `world` and `radius` go into the rest
/// frame and the points come back. A similarity keeps the order of distances
/// and the angles between directions, so the answer is the placed mesh's up
/// to rounding, without building a tree of the placed copy.
void nearby_surface_points(const Problem& problem, const ObjectState& object, const Vec3& world, double radius,
                           double same_direction_cos, std::vector<Vec3>& out);

/// Σ s³·V(shape) / V(container).
double coverage(const Problem& problem, const State& state);

/// Σ V(shape) / V(container) over the objects at full size: the coverage
/// the finish would keep.
double full_size_coverage(const Problem& problem, const State& state);

/// Number of objects at full size (scale 1).
int count_full_size(const State& state);

/// A progress report of `state`: stage, barrier (0 for a stage without
/// barriers), iteration, objects at full size, placed and requested,
/// coverage, and from the observer its clock, driver stage and round.
Progress progress_of(const Problem& problem, const State& state, const char* stage, double barrier, int iteration,
                     const Observer& observer);

}  // namespace ipack::engine
