#pragma once
// Level-set screen in front of the exact overlap tests (DESIGN.md: OpenVDB
// speeds up overlap screening; exactness stays with CGAL). Each answer is
// conservative: "apart" or "inside" only when the distance bounds of the
// OpenVDB fields prove it; otherwise the caller runs the exact test.

#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// True when a's and b's surfaces provably do not meet and neither lies
/// inside the other. Every triangle of b within a's box lies in a ball
/// (centroid, farthest corner) that a's level set shows to be clear of a's
/// surface, on a's outside; and one vertex of a is provably outside b.
/// @param object_a a's state (its pose maps world points to a's rest frame)
/// @param a a placed at object_a's pose
/// @param object_b b's state
/// @param b b placed at object_b's pose
bool screen_apart(const Problem& problem, const ObjectState& object_a, const geometry::PlacedMesh& a,
                  const ObjectState& object_b, const geometry::PlacedMesh& b);

/// True when every triangle of the placed object lies in a ball that the
/// container's level set shows to be strictly inside the container.
bool screen_inside_container(const Problem& problem, const geometry::PlacedMesh& object);

}  // namespace ipack::engine
