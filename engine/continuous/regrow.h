#pragma once
// Regrowth rounds: objects that stalled below full size are shrunk a little
// (paper §4.5 shrinks a replaced object's neighbours to 0.9 of their scale
// before regrowing them) and the last barrier is run again, which frees them
// to turn and slide into room the jam hid. Full-size objects keep still.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// One round: shrink every object below full size by `params.growth.regrow_shrink`
/// (exactly guarded: a shrink about the pivot can move parts of a non-convex
/// object into a neighbour), then continuous growth at the last barrier.
/// @param state an intersection-free state
/// @return an intersection-free state
State regrow_round(const Problem& problem, const State& state, const Params& params, Observer& observer);

/// Better of two states for the finish: more volume at full size.
bool more_full_size_volume(const Problem& problem, const State& a, const State& b);

}  // namespace ipack::engine
