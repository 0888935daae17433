#pragma once
// A second certifier, for tests only: brute force over every pair of triangles
// with exact predicates of its own (GMP rationals behind a floating-point
// filter), sharing no code with engine/validate or geometry/exact_intersect,
// so that a test can compare the engine's certificate against it.

#include "geometry/mesh.h"
#include "geometry/transform.h"

#include <string>
#include <vector>

namespace ipack::test {

/// One item of a scene: its mesh (outlives the call) and its pose.
struct ExactItem {
  const geometry::Mesh* mesh = nullptr;
  geometry::RigidTransform pose;  ///< world points as geometry::transformed_vertices computes them
};

/// What the brute-force check found.
struct ExactVerdict {
  /// One line per defect, naming the items ("items 2 and 5: surfaces meet"); empty when clean.
  std::vector<std::string> defects;
  bool clean() const { return defects.empty(); }
};

/// Checks a scene exactly, the slow and simple way:
/// - surfaces: every pair of triangles whose boxes overlap, of every two items and of each item
///   and the container, is tested for a common point (touching counts) with exact orientation
///   predicates; degenerate (collinear) triangles are tested as the segments they are;
/// - containment: one vertex of every connected component of every item must be strictly
///   inside the container, outside every other item, and one vertex of every component of
///   the container outside every item (an item may not wrap an obstacle shell), decided by
///   the parity of exact ray crossings.
/// A case it cannot decide (two degenerate triangles, no generic ray found) is reported as a
/// defect, so that it can never pass silently. Cost: quadratic in the triangles of close
/// pairs; meant for scenes of a few dozen small meshes.
/// @param container closed container mesh (world coordinates)
/// @param items the items at their poses
/// @return the defects found, empty when the scene is clean
ExactVerdict exact_check(const geometry::Mesh& container, const std::vector<ExactItem>& items);

}  // namespace ipack::test
