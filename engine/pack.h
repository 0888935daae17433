#pragma once
// The driver (DESIGN.md "Data flows one way"): the only code that knows the
// order of the stages. Each stage is timed and reported.

#include "engine/continuous/initial_placement.h"
#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "engine/validate.h"

#include <string>
#include <vector>

namespace ipack::engine {

struct StageTime {
  std::string name;
  double seconds = 0.0;
};

struct PackResult {
  State state;                      ///< certified: full-size objects only, the rest unplaced
  State grown;                      ///< every selected object at the scale growth reached (diagnostics)
  ValidationReport certificate;     ///< the exact check of `state` as the layout will define it
  std::vector<StageTime> stages;
  PlacementStats placement;
  int below_full_size = 0;          ///< objects dropped because they did not reach scale 1
  int dropped_by_certificate = 0;   ///< objects dropped because the exact check rejected them
  bool stopped_early = false;       ///< time limit or cancel
};

/// Runs: 1 initial placement (§4.1), 2 continuous growth (§4.2), 2b regrow
/// rounds for objects stalled below full size, 2c hole filling (§4.6) with
/// unplaced objects, 3 finish:
/// keep objects at full size, certify exactly, drop any object the
/// certificate rejects until it passes. The result is always certified.
/// With params.threads > 0 every parallel loop of the run is bounded by a
/// task arena of that many threads.
PackResult pack(const Problem& problem, const Params& params, Observer& observer);

/// The items of `state` as the certifier and the layout see them.
std::vector<ValidateItem> validate_items_of(const Problem& problem, const State& state);

}  // namespace ipack::engine
