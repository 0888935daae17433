#pragma once
// Regrowth rounds: objects that stalled below full size are shrunk a little
// (paper §4.5 shrinks a replaced object's neighbours to 0.9 of their scale
// before regrowing them) and the last barrier is run again, which frees them
// to turn and slide into room the jam hid. Full-size objects keep their
// size but still centre themselves in their cells.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// One round: shrink every object below full size by `params.growth.regrow_shrink`
/// (exactly guarded: a shrink about the pivot can move parts of a non-convex
/// object into a neighbour), then continuous growth at the last barrier.
/// @param state an intersection-free state
/// @param active objects that take part (empty: all); the others hold still
/// @return an intersection-free state
State regrow_round(const Problem& problem, const State& state, const Params& params, Observer& observer,
                   const std::vector<char>& active = {});

/// Rounds of regrow_round while some object is below full size, keeping the
/// best state seen (more_full_size_volume, ties to more coverage). Without a
/// time or work limit there are params.growth.regrow_rounds rounds; with one,
/// rounds go on until the limit or until that many rounds in a row bring no
/// improvement, and once params.growth.regrow_time_share of the budget left
/// at the start is used, only while each round adds volume at full size.
/// Returns at
/// observer.should_stop() after a completed round.
/// @param state an intersection-free state
/// @return the best intersection-free state seen
State regrow_stalled(const Problem& problem, const State& state, const Params& params, Observer& observer);

/// Better of two states for the finish: more volume at full size.
bool more_full_size_volume(const Problem& problem, const State& a, const State& b);

/// Better of two states to go on from: more volume at full size, or as much
/// and more grown coverage (what the later rounds start from).
bool better_state(const Problem& problem, const State& a, const State& b);

}  // namespace ipack::engine
