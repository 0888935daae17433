#pragma once
// Object enlargement (paper §4.4): a CAT cell splits the room between
// neighbours halfway, so an object stalled below full size may have room on
// its neighbours' side. Stalled objects grow in their CDT cells instead —
// up to their neighbours' surfaces while the neighbours hold still — in
// groups of objects that are not neighbours of one another.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <vector>

namespace ipack::engine {

/// The objects below full size, largest scale first (the paper's order),
/// split greedily into groups in which no two are neighbours (their boxes
/// closer than the CDT reach of either).
std::vector<std::vector<int>> enlargement_groups(const Problem& problem, const State& state);

/// One group's enlargement: growth steps at barrier 1 with only `group`
/// solved, in CDT cells, until none of it grows, all of it is at full size,
/// or max_iterations steps. Progress per step under `stage`.
/// @param group indices into state.objects, no two of them neighbours
/// @return an intersection-free state; no object is smaller than in `state`
State enlarge_group(const Problem& problem, const State& state, const std::vector<int>& group, int max_iterations,
                    const char* stage, const Params& params, Observer& observer);

/// Each group in turn (enlarge_group): growth steps at barrier 1 with only the group solved,
/// in CDT cells (GrowthStepOptions::cdt_cells), until none of the group
/// grows or params.growth.iterations_per_barrier steps. Progress per step
/// (stage "enlargement"); returns at observer.should_stop() after a step.
/// @param state an intersection-free state
/// @return an intersection-free state; no object is smaller than in `state`
State enlarge_stalled(const Problem& problem, const State& state, const Params& params, Observer& observer);

}  // namespace ipack::engine
