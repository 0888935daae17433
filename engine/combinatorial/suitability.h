#pragma once
// Suitability of an object for a cell (paper Algorithm 2): how large the
// object grows in the CDT cell that another object occupies now. Used by
// replacement (§4.5); swapping (§4.3) would use the same score.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <cstdint>

namespace ipack::engine {

/// The best of the trials: the newcomer's pose and the scale it reached.
struct Fit {
  ObjectState object;  ///< candidate, shape and pose in the cell; scale 0 when no start pose was free
  double scale = 0.0;  ///< the suitability S
};

/// Algorithm 2: object `slot` of `state` leaves; candidate `candidate` is put
/// at its centre, turned and sized as below, and grown with only itself
/// solved, in its CDT cell (up to its neighbours' surfaces;
/// GrowthStepOptions::cdt_cells), one step per barrier from its start scale
/// to 1, then up to params.growth.iterations_per_barrier − 1 more at 1 while
/// it grows. `trials` orientations (paper: 20, random), seeded: first those
/// of the shape's symmetry-aware orientations (orientation_choice.h) free at
/// the largest scales there, one per distinct scale, each started at 0.9 of
/// that scale; then random turns, shrunk until the start pose is free. The
/// largest scale reached wins. The pose is intersection-free with every
/// object of `state` except `slot`.
/// @param state an intersection-free state
Fit suitability(const Problem& problem, const State& state, int slot, int candidate, int trials, std::uint64_t seed,
                const Params& params, Observer& observer);

}  // namespace ipack::engine
