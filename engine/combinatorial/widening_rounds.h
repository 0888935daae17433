#pragma once
// A relaxation followed by the exact test, with widening rounds: a
// relaxation can settle with two parts crossing where the distance grids
// read them apart (their trilinear error at sharp edges and thin parts
// reaches about one margin: BENCHMARKS.md "Session 12, why relaxed pairs
// still cross"), which the exact test refuses; then the pairs it found
// crossing relax again, from there, asking a wider margin than that error. Shared by insertion by relaxation (relaxed_insertion.h) and
// `ipack fill --move near` (engine/fill/near_insertion.h), which differ only
// in their exact test.

#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/observer.h"
#include "engine/state.h"

#include <functional>
#include <utility>
#include <vector>

namespace ipack::engine {

/// What an exact test found in a settled relaxation's state.
struct ExactFindings {
  /// Pairs found crossing, indices into the relaxed state: (a, b) for
  /// objects a and b, (a, -1) for object a and the container.
  std::vector<std::pair<int, int>> crossing;
  /// A crossing no widening can reach (with an object the relaxation does
  /// not see): the relaxation is refused without more rounds.
  bool beyond_reach = false;

  bool clear() const { return crossing.empty() && !beyond_reach; }
};

/// The relaxations of one attempt and what the exact test said of the last.
struct WideningOutcome {
  RelaxationResult relaxed;  ///< the last relaxation (its state is the attempt's result when kept)
  bool kept = false;         ///< settled, not interrupted, and the exact test found nothing
  int evaluations = 0;       ///< over every round
  int rounds = 0;            ///< widening rounds after the first relaxation
  std::size_t widened_pairs = 0;
  /// Pairs the exact test found crossing, per settled relaxation it judged
  /// (what `pack -v` shows of an attempt's rounds).
  std::vector<int> crossing_per_round;
};

/// Relaxes `start` (objects with movable[j] != 0 moving, at `margin`, each
/// run up to `max_evaluations` evaluations, OverlapRelaxation::relax). When
/// it settles and is not interrupted, `exact` judges the relaxed state; the
/// pairs it finds crossing relax again from there, each asking 2.5 times its
/// margin more (compounding per round), up to 6 rounds. Interrupted
/// (observer.interrupted()) the exact test is skipped and nothing is kept.
WideningOutcome relax_with_widening(const OverlapRelaxation& relaxation, const State& start,
                                    const std::vector<char>& movable, int max_evaluations, Observer& observer,
                                    double margin, const std::function<ExactFindings(const State&)>& exact);

}  // namespace ipack::engine
