#pragma once
// Object replacement (paper §4.5): an object stalled below full size makes
// way for the unplaced object that suits its cell best (Algorithm 2). When
// even that one falls short, it grows with its neighbours (shrunk to 0.9 of
// their scale first); if it still does not reach full size, or a neighbour
// ends smaller, the neighbours go back and the stalled object is deleted —
// it would be dropped at the finish anyway, and its room goes to hole filling.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// For each object below full size, smallest first: the suitability of one
/// unplaced candidate of each shape (the params.replace.max_shapes closest in
/// volume to the stalled object, params.replace.trials orientations each),
/// then replacement or deletion as above. Returns at observer.should_stop().
/// @param state an intersection-free state
/// @return an intersection-free state whose full-size objects include those of `state`
State replace_stalled(const Problem& problem, const State& state, const Params& params, Observer& observer);

}  // namespace ipack::engine
