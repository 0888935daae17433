#pragma once
// The driver (DESIGN.md "Data flows one way"): the only code that knows the
// order of the stages. Each stage is timed and reported.

#include "engine/combinatorial/hole_filling.h"
#include "engine/continuous/initial_placement.h"
#include "engine/fill/fill_pack.h"
#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "engine/validate.h"

#include <string>
#include <vector>

namespace ipack::engine {

/// What one stage cost and what it added. "Full size" counts objects at
/// scale 1 (what the finish keeps); coverage is Σ s³·V / V(container) of
/// every selected object at its current scale.
struct StageRecord {
  std::string name;
  double seconds = 0.0;
  long long work = 0;             ///< work units the stage counted
  int full_size_before = 0, full_size_after = 0;
  double full_size_coverage_before = 0.0, full_size_coverage_after = 0.0;  ///< of the objects at full size
  double coverage_before = 0.0, coverage_after = 0.0;
};

/// One run of the stages (the first, or a restart: Params::restarts).
struct RunRecord {
  std::uint64_t seed = 0;
  int placed = 0;                ///< objects in its certified result
  double coverage = 0.0;         ///< full-size coverage of that result
  double seconds = 0.0;
  bool kept = false;             ///< its result is the one returned
};

struct PackResult {
  State state;                      ///< certified: full-size objects only, the rest unplaced
  State grown;                      ///< every selected object at the scale growth reached (diagnostics)
  ValidationReport certificate;     ///< the exact check of `state` as the layout will define it
  std::vector<StageRecord> stages;
  PlacementStats placement;
  PipelineChoice pipeline;          ///< the path taken and why (engine/fill/fill_pack.h)
  int below_full_size = 0;          ///< objects dropped because they did not reach scale 1
  int dropped_by_certificate = 0;   ///< objects dropped because the exact check rejected them
  bool stopped_early = false;       ///< a limit or a cancel ended the stages (stop_reason says which)
  StopReason stop_reason = StopReason::kNone;  ///< observer.stop_reason() when the stages ended
  int checkpoints = 0;              ///< certified states handed to observer.on_checkpoint (every run's)
  double checkpoint_seconds = 0.0;  ///< time spent certifying them (also a "checkpoints" entry of stages)
  long long work = 0;               ///< observer.work() when the stages ended
  ScreenCounts screen;              ///< hole filling's feasibility screen, summed over its stages
  std::vector<RunRecord> runs;      ///< every run of the stages, the first one first (restarts)
};

/// Runs: 1 initial placement (§4.1), 2 continuous growth (§4.2), 2b regrow
/// rounds for objects stalled below full size, enlargement, replacement,
/// insertion by relaxation, 2c hole filling (§4.6) with unplaced objects,
/// 3 finish: keep objects at full size, certify exactly, drop any object the
/// certificate rejects until it passes. The result is always certified.
/// That is the growth path; when choose_pipeline (engine/fill/fill_pack.h)
/// picks fill, stages 1-2c are deposition, fill and settling rounds instead.
/// At observer.should_stop() every stage returns at its next safe point and
/// the finish certifies what there is. When observer.wants_checkpoints(),
/// the full-size objects are certified after every stage that changed them
/// (the fill pipeline: that raised their count above the last checkpoint's)
/// and passed to observer.on_checkpoint. A checkpoint tests only the objects
/// not in the last one at the same pose, against everything (the others'
/// pairs were certified then); the finish certifies every pair, reusing the
/// last checkpoint only when it did and nothing changed since.
/// With a budget (time or work limit), when the stages end by themselves
/// with candidates left out and the budget left holds the time the last run
/// took to reach its result (its last new high at full size), they run again from the start with another seed (at most
/// params.restarts times); the result with the most full-size volume is
/// returned (PackResult::runs lists them all), and a restart's checkpoints
/// are handed on only when they beat it.
/// Work counted (Observer::add_work, for a reproducible budget): see
/// engine/work_units.h. With params.threads > 0 every parallel loop of the
/// run is bounded by a task arena of that many threads.
PackResult pack(const Problem& problem, const Params& params, Observer& observer);

/// The items of `state` as the certifier and the layout see them.
std::vector<ValidateItem> validate_items_of(const Problem& problem, const State& state);

}  // namespace ipack::engine
