#pragma once
// Exact overlap guard of a growth step (ALGORITHM.md "The growth program",
// last paragraph): vertex constraints do not stop an edge from crossing a
// facet, so every moved object is checked exactly, with its original mesh,
// against the container and its neighbours, and conflicting steps are halved
// and finally undone.

#include "engine/observer.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <utility>
#include <vector>

namespace ipack::engine {

/// What the guard did.
struct GuardStats {
  int rounds = 0;      ///< check rounds (1 when the step was clean)
  int checks = 0;      ///< object/object and object/container checks
  int screened = 0;    ///< checks the level-set screen settled without an exact test
  int backed_off = 0;  ///< objects whose step was halved at least once
  int reverted = 0;    ///< objects put back to their old pose
  int contacts = 0;    ///< contact points recorded as new samples
};

/// Pose a fraction `lambda` of the way from `from` to `to`: scale and
/// position linear, rotation by quaternion slerp.
geometry::ScaledPose interpolate_pose(const geometry::ScaledPose& from, const geometry::ScaledPose& to, double lambda);

/// True when the placed object's surface does not meet the container's, every
/// component of the object lies inside the container, no shell of the
/// container (an obstacle) lies inside the object (exact), and the object
/// keeps problem.solver_wall_clearance() from the wall (double precision).
bool inside_container(const Problem& problem, const geometry::PlacedMesh& object);

/// True when two placed objects neither touch nor nest, component by
/// component (exact), and are at least `clearance` apart (double precision).
bool objects_disjoint(const geometry::PlacedMesh& a, const geometry::PlacedMesh& b, double clearance = 0.0);

/// True when `object` lies inside the container and is disjoint from the
/// first `count` objects of `others`, keeping problem.solver_clearance(): a
/// start pose that needs no guard.
bool pose_is_free(const Problem& problem, const ObjectState& object, const std::vector<ObjectState>& others,
                  std::size_t count);

/// The objects that cross the container or another object, among the tests
/// that objects with changed[j] != 0 need (against the container and every
/// object whose box overlaps theirs; level-set screen, then exact). Both
/// sides of a crossing pair are listed, in index order.
std::vector<int> conflicting_objects(const Problem& problem, const State& state, const std::vector<char>& changed);

/// The crossing pairs behind conflicting_objects: (a, b) for object a
/// crossing object b, (a, -1) for object a crossing the container or
/// leaving it; a is a changed object; in check order (deterministic).
std::vector<std::pair<int, int>> crossing_pairs(const Problem& problem, const State& state,
                                                const std::vector<char>& changed);

/// Makes a step intersection-free. Objects whose pose differs between `old`
/// and `proposed` are checked exactly against the container and against
/// every object whose box overlaps theirs; each object in a conflict halves
/// its step (interpolate_pose from old), up to `backoff_halvings` times, then
/// returns to its old pose; repeated until no conflict remains. Because `old`
/// is intersection-free this terminates with an intersection-free state.
/// Every surface contact found is recorded in both objects' contacts (rest
/// point and separating direction): the growth stage adds the point as a
/// sample, so the next tetrahedralization puts a CAT facet where the vertex
/// constraints were blind, and for params.growth.contact_life iterations a
/// plane that stops the point advancing toward what it touched.
/// Deterministic (checks run in parallel, decisions in index order).
/// @param old intersection-free state before the step
/// @param proposed the same objects after the step
/// @param backoff_halvings halvings before a step is undone
/// @param stats optional: what the guard did
/// @param observer optional: at observer->interrupted() between check rounds the guard gives up and returns `old`
/// @return the guarded state (same objects, same order)
State guard_step(const Problem& problem, const State& old, const State& proposed, int backoff_halvings,
                 GuardStats* stats = nullptr, const Observer* observer = nullptr);

}  // namespace ipack::engine
