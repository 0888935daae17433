#pragma once
// Solver state: where every placed object is. Stages take a state and return a new one.

#include "geometry/transform.h"

#include <vector>

namespace ipack::engine {

/// One object in the container. World point x = pose.apply(v, shape.centroid).
struct ObjectState {
  int candidate = -1;  ///< index into Problem::candidates
  int shape = -1;      ///< Problem::shapes index (cached from the candidate)
  geometry::ScaledPose pose;
};

struct State {
  std::vector<ObjectState> objects;   ///< placed objects (any scale)
  std::vector<int> unplaced;          ///< candidate indices not in the container
};

}  // namespace ipack::engine
