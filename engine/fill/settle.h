#pragma once
// Settling (the large pack, issue 12 §5): an object at full size falls
// rigidly along one direction until it touches something, then slides down
// the slopes it rests on. Objects placed at hole centres (fill) keep the
// free space spread between them in gaps none can take; settled, they lie
// on one another and the free space gathers on the far side, where a new
// field finds it as holes. Every pose kept is checked exactly against the
// scene (PlacedScene::is_free).

#include "engine/fill/placed_scene.h"
#include "engine/observer.h"
#include "engine/state.h"
#include "geometry/random.h"

#include <vector>

namespace ipack::engine {

struct SettleParams {
  geometry::Vec3 direction{0.0, 0.0, -1.0};  ///< the fall (unit)
  double first_step = 0.5;  ///< first step, times the object's bounding radius
  double last_step = 0.01;  ///< steps are halved down to this, times the bounding radius
  int slides = 24;          ///< shakes tried after the straight fall: a shift 45° below the horizontal, half of them with a turn
  double shake = 0.2;       ///< a shake's shift is up to this times the bounding radius
  double max_turn = 0.3;    ///< a shake's turn is up to this many radians
  int max_checks = 120;     ///< exact checks per object at most
};

/// `object` (scale 1, not in the scene) falls and slides as far as it stays
/// free of every object of the scene except those in `ignored` (ascending).
/// Counts one work unit (kWorkPerFreeCheck) per exact check.
/// @param object free at its pose
/// @return the pose it came to rest at (its own when it could not move); free
ObjectState settle(const Problem& problem, const PlacedScene& scene, ObjectState object, const std::vector<int>& ignored,
                   const SettleParams& params, geometry::Rng& rng, Observer& observer);

/// Every object of the scene settles once, lowest first (along
/// params.direction), each against the others where they are by then;
/// the scene follows. Stops at observer.should_stop() between objects.
/// @return how many moved
int settle_all(const Problem& problem, PlacedScene& scene, const SettleParams& params, geometry::Rng& rng,
               Observer& observer);

}  // namespace ipack::engine
