#pragma once
// Hole filling (paper §4.6), after the continuous stages: objects at full
// size settle downward, then the empty balls left in the container, largest
// first and apart from one another, are scored by how large an unplaced
// object grows in them alone; the best takes it, its neighbours shrink a
// little and the neighbourhood grows again; newcomers below full size are
// dropped and the round stays if the volume at full size grew. Repeated while
// unplaced objects and time remain.

#include "engine/combinatorial/hole_detection.h"
#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <optional>

namespace ipack::engine {

/// What the feasibility screen (feasibility.h) did in hole filling: the
/// (shape, hole) pairs it checked and rejected, and the holes' trials (a
/// start-pose search and a dozen growth steps) it saved or let through.
struct ScreenCounts {
  int pairs_checked = 0;    ///< (shape, hole) pairs the screen judged
  int pairs_rejected = 0;   ///< ... that it found cannot work
  int trials_saved = 0;     ///< holes not tried because every candidate left for them was rejected
  int trials_made = 0;      ///< holes tried (a newcomer put in and grown alone), screen on or off

  ScreenCounts& operator+=(const ScreenCounts& o) {
    pairs_checked += o.pairs_checked;
    pairs_rejected += o.pairs_rejected;
    trials_saved += o.trials_saved;
    trials_made += o.trials_made;
    return *this;
  }
};

/// Rounds of: let objects at full size settle downward for
/// params.fill.compaction_steps steps (compact(), engine/combinatorial/
/// compaction.h); find the holes (params.fill.hole_detector, hole_detection.h,
/// away from holes that failed before); put into a hole the largest unplaced candidate whose volume's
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
/// candidate fits the largest hole, or — without a time or work limit, or
/// as a turn — after params.fill.max_failures rounds in a row without gain.
/// @param turn_share given: the call is one of the driver's insertion turns
///        and also ends when it has used this share of the budget left at its start,
///        checked before each compaction step and each probe (not only between rounds)
/// @param state an intersection-free state
/// @param screen optional: the call's feasibility screen counts are added to it
/// @param finder optional: the hole finder (and its free-space field) kept
///        from an earlier call, built with the same problem and params; the
///        field follows the state incrementally, so the driver's turns build
///        it once (its values are mins of the same terms: the result is the
///        same as with a finder of its own)
/// @return an intersection-free state with at least the full-size objects of `state`
State fill_holes(const Problem& problem, const State& state, const Params& params, Observer& observer,
                 std::optional<double> turn_share = std::nullopt, ScreenCounts* screen = nullptr,
                 HoleFinder* finder = nullptr);

}  // namespace ipack::engine
