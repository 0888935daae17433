#pragma once
// Compaction before hole filling (our addition to the paper): objects at
// full size settle along one direction, each as far as its CAT cell allows
// per step, so that the free space left between evenly spread objects
// gathers on the far side into holes an unplaced object can take.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// Up to `iterations` growth steps at barrier 1 with GrowthStepOptions::drift
/// = `direction` (objects below full size keep growing), stopping early when
/// no object moved by more than 1 % of its radius, or when the caller's
/// `budget` is used up (a hole-filling turn's share: a step there costs 1-2 s
/// on the mixed scenes, ten of them most of the turn). Progress per step
/// (stage "compaction").
/// @param state an intersection-free state
/// @return an intersection-free state with the same objects, none smaller
State compact(const Problem& problem, const State& state, const Vec3& direction, int iterations, const Params& params,
              Observer& observer, const StageBudget& budget = {});

}  // namespace ipack::engine
