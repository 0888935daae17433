#pragma once
// Object swapping (paper §4.3): objects trade cells so that each shape sits
// where it grows largest. Cells of neighbouring objects interact, so the
// swap works on independent groups (a greedy colouring of the neighbour
// graph); within a group, every object is scored in the other cells by
// suitability (Algorithm 2) and a maximum-weight assignment decides who goes
// where. Groups are taken one after another on the renewed state.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <vector>

namespace ipack::engine {

/// What one swapping pass did.
struct SwapStats {
  int groups = 0;     ///< independent groups (colours) of the neighbour graph
  int scored = 0;     ///< suitability trials run (object shape × cell)
  int moved = 0;      ///< objects that changed cells
  int rejected = 0;   ///< groups whose assignment the exact check refused
};

/// The colour of each object in a greedy colouring (largest degree first) of
/// the graph in which two objects are neighbours when their bounding boxes
/// come within half the larger bounding radius of each other: objects of
/// one colour have cells far enough apart to be swapped independently.
std::vector<int> independent_groups(const Problem& problem, const State& state);

/// One swapping pass over every group that holds an object below full size
/// and more than one shape. An object's weight in a cell is the volume it
/// reaches there (V·s³), plus V once it reaches full size (only full-size
/// objects count at the end). Moved objects keep the pose and scale their
/// trial reached; the caller grows them on.
/// @param state an intersection-free state
/// @return an intersection-free state with the same objects (candidates), possibly in other cells
/// Scoring stops when observer.exhausted(*budget) (when given): a pass that
/// cannot finish in its share returns what its finished groups gained.
State swap_objects(const Problem& problem, const State& state, const Params& params, Observer& observer,
                   SwapStats* stats = nullptr, const StageBudget* budget = nullptr);

/// The outer loop (paper §4.3, N = params.swap.rounds): a swapping pass,
/// then continuous growth of every object, kept while it adds full-size
/// volume; stops at the first round that gains nothing, when every object is
/// at full size, or when its share of a budget (params.swap.time_share) is used.
/// @param state an intersection-free state
/// @return an intersection-free state at least as good (regrow.h better_state)
State swap_rounds(const Problem& problem, const State& state, const Params& params, Observer& observer);

}  // namespace ipack::engine
