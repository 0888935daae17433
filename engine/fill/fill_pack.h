#pragma once
// The large pack's pipeline (issue 12 §5). Growth from small scales moves
// every selected object in every iteration (about n log n per iteration,
// 100+ iterations): on 600 candidates it took 860 of 900 s to grow the 145
// it selected, and nothing after it got time. A scene whose growth path
// would start that many objects is packed at full size from the start:
// deposition drops the candidates in, most voluminous shapes first, each
// at the lowest of a few landings (deposit.h); fill puts more into the
// free-space field's holes, each newcomer settling (settle.h); then rounds
// in which every object settles again, gathering free space at the top,
// and fill takes the holes found there, then offers the holes that took
// nothing again with the items around each shifting and turning rigidly to
// make room (near_insertion.h); once a round adds few objects, insertion by
// relaxation (relaxed_insertion.h) takes the budget left, in turns with a
// settling round between them while they add objects. Every object is at full size and
// free at every step, so every stage's state certifies, and a stop keeps
// the most objects reached (the stages only add).

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <functional>

namespace ipack::engine {

/// Which pipeline pack() runs.
enum class Pipeline {
  kGrowth,  ///< the paper's: selection, power diagram, growth from small scales, then the insertion stages
  kFill,    ///< fill from the empty container, settling rounds (this file)
};

/// "growth" or "fill".
const char* pipeline_name(Pipeline pipeline);

struct PipelineChoice {
  Pipeline pipeline = Pipeline::kGrowth;
  int growth_selection = 0;   ///< objects the growth path's initial selection takes (select_for_growth)
  double least_solidity = 1.0;  ///< of the shapes with candidates (volume / convex hull volume)
  bool chosen_by_scene = true;  ///< false: Params::pipeline asked for it
};

/// Objects in the growth path's initial selection above which the scene
/// rule picks fill (measured: BENCHMARKS.md "Session 11, large pack").
inline constexpr int kFillPipelineSelection = 100;
/// Scenes whose every shape is at least this solid take fill whatever their
/// size (measured, BENCHMARKS.md "Session 17": fill then relaxation matched
/// or beat growth on fig12, the demo, fig10a's bunnies (0.605) and the
/// polyhedra, and lost about 2 points on the mixed scenes, whose shapes
/// are 0.225-0.607 solid).
inline constexpr double kFillPipelineSolidity = 0.55;

/// Params::pipeline 1 or 2 asks for growth or fill; 0 (the default) picks
/// fill when the growth path's initial selection (select_for_growth, with
/// the seed's draw) would take more than kFillPipelineSelection objects or
/// every shape is at least kFillPipelineSolidity solid (unless an initial
/// coverage is asked: that is growth's selection), else growth.
PipelineChoice choose_pipeline(const Problem& problem, const Params& params);

/// Runs a stage and records it (pack.cpp's driver: timing, checkpoint).
using StageRunner = std::function<void(const char* name, const std::function<State()>& run)>;

/// The fill pipeline on `state` (every candidate unplaced at the start):
/// stage "deposition" into the empty container, "fill", then "settling N" and "fill N"
/// rounds (fill_round with move_near) until a round adds fewer than 5
/// objects, the candidates run out or the observer says stop (without a
/// time or work limit, at most kMaxFillRounds rounds), then "relaxation"
/// (insert_by_relaxation) with the budget left; while a relaxation turn adds
/// objects and candidates are left, "settling after relaxation[ N]" and
/// "relaxation N+1" follow. Each stage goes through `stage`.
void fill_pipeline(const Problem& problem, const Params& params, Observer& observer, State& state,
                   const StageRunner& stage);

/// The fill pipeline's end: stage "relaxation" runs `relax`; while a turn
/// adds objects (`state`, which `stage` updates, holds more than before it),
/// candidates are left and the observer does not say stop, stage "settling
/// after relaxation[ N]" runs settle(N) and stage "relaxation N+1" `relax`
/// again. Ends by itself: every turn but the last adds an object.
void relaxation_turns(const State& state, const Observer& observer, const StageRunner& stage,
                      const std::function<State()>& relax, const std::function<State(int turn)>& settle);

/// One fill stage: the unplaced candidates into the holes of `state` (its
/// objects at full size, held still), each newcomer settling. Progress as
/// stage "fill N" (round 1: "fill"). With `move_near` the holes that took
/// nothing are then offered again, the items near each shifting and turning
/// rigidly to make room (`ipack fill --move near`, shapes up to
/// kNearSizeRatio times a hole's radius).
/// @param state objects at scale 1, free of one another
/// @return `state`'s objects (unchanged without move_near), then the newcomers at scale 1
State fill_round(const Problem& problem, const State& state, const Params& params, int round, Observer& observer,
                 bool move_near = false);

/// One settling stage: every object falls and slides (-z), lowest first.
/// @param state objects at scale 1, free of one another
/// @return the same objects, in the same order, free of one another
State settle_round(const Problem& problem, const State& state, const Params& params, int round, Observer& observer);

}  // namespace ipack::engine
