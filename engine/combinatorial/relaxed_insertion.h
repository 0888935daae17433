#pragma once
// Insertion by relaxation (our addition, not in the paper; see
// overlap_relaxation.h for why): an unplaced object goes at full size into
// one of the largest holes and every object shifts, rigidly, until nothing
// overlaps; the exact test decides whether it stays.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

#include <memory>
#include <vector>

namespace ipack::engine {

class HolePool;
class OverlapRelaxation;

/// The overlap relaxation's grids kept from one insertion turn to the next
/// (pack's insertion turns): the problem and the relaxation's parameters do
/// not change between turns, and one build on the mixed torus (seven real
/// shapes, the container's grid) took 14 s of one thread, 6 s of two —
/// three turns of a 300 s run rebuilt them twice for nothing.
class RelaxationGrids {
 public:
  RelaxationGrids();
  ~RelaxationGrids();
  RelaxationGrids(const RelaxationGrids&) = delete;
  RelaxationGrids& operator=(const RelaxationGrids&) = delete;

  /// The relaxation of `problem` for params.relax's voxels, sample spacing
  /// and margin: built at the first call, or again when an earlier build
  /// was interrupted or those parameters differ; null when this build is
  /// interrupted (Observer::interrupted).
  const OverlapRelaxation* get(const Problem& problem, const Params& params, const Observer& observer);

 private:
  std::unique_ptr<OverlapRelaxation> relaxation_;
  const Problem* problem_ = nullptr;
  double voxels_per_radius_ = 0.0, sample_spacing_ = 0.0, margin_ = 0.0;
};

/// The clearance a relaxation that changes object j asks (issue 11 §3): the
/// relaxation's `margin` where the room around j is ample, down to a quarter
/// of it where it is tight: a quarter of the gap j would keep from its
/// neighbours if the free share of the ball of two bounding radii around it
/// were spread evenly over the surfaces of such objects.
double relaxation_margin(const Problem& problem, const State& state, int j, double margin);

/// The objects of `relaxed` whose pose differs from `trial`'s (a rotation
/// by more than rounding), and j (the object the attempt changed): what an
/// attempt's exact test checks against every object. The state an attempt
/// starts from is intersection-free, and of the kMovers neighbours L-BFGS
/// moves only those the overlap reaches (the others' gradient is exactly
/// zero): on the mixed torus the exact test of all of them cost as much as
/// the relaxation (issue 11).
/// @param trial the state relaxed (the same objects as `relaxed`)
std::vector<char> objects_moved(const State& trial, const State& relaxed, int j);

/// First every object below full size, largest first, is set to full size
/// where it is and it and its 64 nearest objects relax; kept if that succeeds (below),
/// else the object leaves the container (its candidate becomes unplaced).
/// Then attempts of: an unplaced candidate at full size at the centre of
/// one of the largest holes (find_holes, engine/combinatorial/
/// hole_detection.h; where params.fill.probes fresh probes would be fewer
/// than kFreshProbesPerObject per object, a HolePool of kProbesPerObject
/// per object kept in step for the call, its count fixed at its first
/// search, hole_pool.h) it
/// has not failed in since they were found (with the pool: or in the same
/// hole found again unchanged), at the
/// least overlapping hole and turn of params.relax.turns random turns spread
/// over those holes; its shape the one with the most volume an attempt is
/// expected to place from the shapes' recent attempts (ShapeChoice,
/// shape_choice.h: untried, the largest first); the newcomer and the 64 objects nearest to it move to minimize
/// the overlap energy, the rest
/// hold still (OverlapRelaxation, params.relax.max_evaluations evaluations,
/// margin relaxation_margin); kept when it settles and the exact test
/// (crossing_pairs) finds no crossing of the moved objects; pairs it finds
/// crossing relax again asking a wider margin (up to 6 rounds). Stops after params.relax.attempts
/// failures in a row, when no candidate is left, at observer.should_stop(),
/// or — with a time or work limit — once it has used params.relax.time_share
/// of the budget left when the attempts began (Observer::share_of_rest).
/// Interrupted (Observer::interrupted) mid-attempt, the attempt fails.
/// Progress per attempt under stage "relaxation".
/// @param state an intersection-free state
/// @return an intersection-free state of full-size objects only: those of `state` (moved), the restored and the kept newcomers
/// @param grids optional: the relaxation's grids kept between calls (built here when null)
/// @param pool  optional: the hole pool to search, whatever the scene's size, synced to each
///              state searched (the scaling bench times insertions with one kept between them)
State insert_by_relaxation(const Problem& problem, const State& state, const Params& params, Observer& observer,
                           RelaxationGrids* grids = nullptr, HolePool* pool = nullptr);

}  // namespace ipack::engine
