#pragma once
// Hole filling (paper §4.6), after the continuous stages: objects at full
// size settle downward, then the empty balls left in the container, largest
// first and apart from one another, are scored by how large an unplaced
// object grows in them alone; the best takes it, its neighbours shrink a
// little and the neighbourhood grows again; newcomers below full size are
// dropped and the round stays if the volume at full size grew. Repeated while
// unplaced objects and time remain.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <cstdint>
#include <vector>

namespace ipack::engine {

/// An empty ball of the container: inside it, clear of every object.
struct Hole {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;  ///< 0: none found
};

/// The largest empty ball among `probe_count` interior points (seeded): for
/// each point outside every object, the distance to the nearest surface (the
/// container's or an object's, exact closest points).
/// The paper takes CDT circumspheres as approximate medial spheres; probing
/// interior points gives the same answer for a dense enough sample and needs
/// no dense tetrahedralization.
/// Probes inside a ball of `exclude` are skipped.
Hole largest_hole(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                  const std::vector<Hole>& exclude = {});

/// Up to `max_count` empty balls among `probe_count` interior points, largest
/// first, each of radius at least `min_radius`, none crossing a larger one
/// (the paper keeps the medial spheres "not covered or crossed by other
/// bigger medial spheres") and none centred in an `exclude` ball.
std::vector<Hole> find_holes(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                             double min_radius, int max_count, const std::vector<Hole>& exclude = {});

/// Rounds of: let objects at full size settle downward for
/// params.fill.compaction_steps steps (compact(), engine/combinatorial/
/// compaction.h); find the holes (find_holes, away from holes that failed
/// before); put into a hole the largest unplaced candidate whose volume's
/// ball radius is at most kMaxObjectPerHole times the hole's, at the hole's
/// centre, at the best of a few random turns and 0.9 of the largest free
/// scale there (at least half the hole), and let it grow alone in its CDT
/// cell (enlarge_group) as the hole's score. With params.fill.batch 1 (the
/// default) up to kProbeHoles holes are scored and the best goes on — unless
/// it stays below kCommitScale, which ends the round; with a larger batch
/// that many holes are filled together. Then the objects around the holes
/// shrink by params.growth.regrow_shrink and the neighbourhood grows from the
/// newcomers' start poses and scale, with regrow rounds while they help;
/// newcomers below full size are dropped; the round is kept when the volume
/// at full size grew, else undone. Stops at observer.should_stop(), when no
/// candidate fits the largest hole, or — without a time or work limit — after
/// params.fill.max_failures rounds in a row without gain.
/// @param state an intersection-free state
/// @return an intersection-free state with at least the full-size objects of `state`
State fill_holes(const Problem& problem, const State& state, const Params& params, Observer& observer);

}  // namespace ipack::engine
