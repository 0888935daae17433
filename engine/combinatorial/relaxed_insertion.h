#pragma once
// Insertion by relaxation (our addition, not in the paper; see
// overlap_relaxation.h for why): an unplaced object goes at full size into
// one of the largest holes and every object shifts, rigidly, until nothing
// overlaps; the exact test decides whether it stays.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// First every object below full size, largest first, is set to full size
/// where it is and every object relaxes; kept if that succeeds (below),
/// else the object leaves the container (its candidate becomes unplaced).
/// Then attempts of: the largest unplaced candidate at full size at the centre of
/// one of the largest holes (find_holes, engine/combinatorial/
/// hole_filling.h), at the least overlapping of params.relax.turns random
/// turns; every object moves to minimize the overlap energy
/// (OverlapRelaxation, params.relax.max_evaluations evaluations); kept when
/// the energy reaches zero and the exact test (conflicting_objects) finds
/// no crossing among the moved objects. Stops after params.relax.attempts
/// failures in a row, when no candidate is left, at observer.should_stop(),
/// or — with a time or work limit — once it has used params.relax.time_share
/// of the budget left when the attempts began (Observer::share_of_rest).
/// Interrupted (Observer::interrupted) mid-attempt, the attempt fails.
/// Progress per attempt under stage "relaxation".
/// @param state an intersection-free state
/// @return an intersection-free state of full-size objects only: those of `state` (moved), the restored and the kept newcomers
State insert_by_relaxation(const Problem& problem, const State& state, const Params& params, Observer& observer);

}  // namespace ipack::engine
