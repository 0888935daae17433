#pragma once
// Level-set screen in front of the exact overlap tests (DESIGN.md: OpenVDB
// speeds up overlap screening; exactness stays with CGAL). Each answer is
// conservative: "apart" or "inside" only when the distance bounds of the
// OpenVDB fields prove it; otherwise the caller runs the exact test.

#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// True when a's and b's surfaces are provably more than
/// problem.solver_clearance() apart and no part of either lies inside the
/// other. Every triangle of b within that distance of a's box lies in a ball
/// (centroid, farthest corner) that a's level set shows to be that far clear
/// of a's surface, on a's outside; and one vertex of every component of a is
/// provably outside b.
/// @param object_a a's state (its pose maps world points to a's rest frame)
/// @param a a placed at object_a's pose
/// @param object_b b's state
/// @param b b placed at object_b's pose
bool screen_apart(const Problem& problem, const ObjectState& object_a, const geometry::PlacedMesh& a,
                  const ObjectState& object_b, const geometry::PlacedMesh& b);

/// True when every triangle of the placed object lies in a ball that the
/// container's level set shows to be inside the container by more than
/// problem.solver_clearance(), and no shell of the container has its
/// representative vertex in the object's box (it could lie inside the object).
bool screen_inside_container(const Problem& problem, const geometry::PlacedMesh& object);

}  // namespace ipack::engine
