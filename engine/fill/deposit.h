#pragma once
// Deposition (the large pack, issue 12 §5): objects dropped into the
// container one at a time, each from the lowest landing of a few tries. A
// try starts at a random free point at a random turn and settles there
// (settle.h: falls, then shakes down). Taking the lowest of several
// landings fills the container from the bottom up; a newcomer put at a
// hole's centre instead lands on the objects below that centre, and the
// pile grows loose (fill with settling, measured: BENCHMARKS.md "Session
// 11, large pack").

#include "engine/fill/settle.h"
#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <functional>

namespace ipack::engine {

struct DepositParams {
  int landings = 8;      ///< tries that start free, per newcomer; the lowest landing is kept
  int max_starts = 64;   ///< random start points per newcomer at most (most lie in objects once the pile is high)
  SettleParams settling;
  std::uint64_t seed = 1;
};

/// What deposition reports as it goes.
struct DepositProgress {
  int placed = 0;          ///< objects in the container
  int added = 0;           ///< by this deposition
  int unplaced = 0;        ///< candidates left
  double volume = 0.0;     ///< of the objects in the container
};

/// Drops the unplaced candidates of `state`, the most voluminous shapes
/// first, on top of its objects (held still): each newcomer takes the lowest
/// of params.landings landings; a shape none of whose max_starts start
/// points is free is not tried again. Stops when no shape is left, or at
/// observer.should_stop() between newcomers. Counts one work unit per
/// exact check; the tries run in parallel, the result does not depend on
/// the thread count.
/// @param state objects at scale 1, free of one another
/// @return `state`'s objects unchanged, then the newcomers at scale 1, free of all
State deposit(const Problem& problem, const State& state, const DepositParams& params, Observer& observer,
              const std::function<void(const DepositProgress&)>& progress);

}  // namespace ipack::engine
