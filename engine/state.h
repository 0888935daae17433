#pragma once
// Solver state: where every placed object is. Stages take a state and return a new one.

#include "geometry/transform.h"

#include <vector>

namespace ipack::engine {

/// A contact seen by the exact guard.
struct Contact {
  geometry::Vec3 rest_point;  ///< on the object's surface, rest coordinates
  geometry::Vec3 normal;      ///< world direction into this object, away from what it touched (zero for the wall)
  int age = 0;                ///< growth iterations since it was seen
};

/// One object in the container. World point x = pose.apply(v, shape.centroid).
struct ObjectState {
  int candidate = -1;  ///< index into Problem::candidates
  int shape = -1;      ///< Problem::shapes index (cached from the candidate)
  geometry::ScaledPose pose;
  /// Where the exact guard found this object touching something: extra
  /// samples for the next tetrahedralizations (the sparse samples let an edge
  /// or face cross there) and, for a few iterations, a separating plane.
  std::vector<Contact> contacts;
};

struct State {
  std::vector<ObjectState> objects;   ///< placed objects (any scale)
  std::vector<int> unplaced;          ///< candidate indices not in the container
};

}  // namespace ipack::engine
