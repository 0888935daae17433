#pragma once
// Strip packing (issue 13 §2): every object at full size in a W × D
// footprint, as low as possible. The search lowers a ceiling over a
// feasible layout and lets the overlap relaxation (OverlapRelaxation, the
// collision-driven moves of irregular strip packing) push the objects back
// apart under it; a lowering that does not come apart exactly is retried
// with the most overlapping object moved elsewhere, then given up for a
// smaller one.

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"
#include "engine/strip/shelf_start.h"
#include "engine/validate.h"

#include <vector>

namespace ipack::engine {

/// The best height at a moment of the search.
struct HeightPoint {
  double seconds = 0.0;
  double height = 0.0;
};

struct StripResult {
  State state;                     ///< every candidate at full size (none unplaced when certified)
  Mesh container;                  ///< the box footprint × [0, top] the certificate holds the objects in
  double top = 0.0;                ///< its top: height plus the certified wall gap and half a written margin
  ValidationReport certificate;    ///< exact check of `state` in `container`
  double height = 0.0;             ///< max z of the objects' vertices as the layout writes them (the floor is z = 0)
  double density = 0.0;            ///< Σ V(object) / (W · D · height)
  std::vector<HeightPoint> curve;  ///< the start, then every lower height found
  int lowerings = 0;               ///< ceilings tried
  int relaxations = 0;             ///< relaxations run
  int accepted = 0;                ///< lowerings that came apart exactly
  StopReason stop_reason = StopReason::kNone;  ///< kNone: the step fell below its floor (no time or work limit)
  long long work = 0;
};

/// The relaxation settings of strip packing, put in place of the container
/// packer's defaults (params.relax left at Params{}'s values): a margin of
/// 0.06 smallest radii instead of 0.01 — at 0.01 the tetrahedra and
/// octahedra of strip21 crossed exactly between samples in 37 of 53
/// relaxations that had settled, at 0.06 in 1 of 12, and the height reached
/// in 30 s fell from 3.05 to 2.87 — and 500 evaluations per relaxation
/// instead of 1500, so that a lowering that does not come apart gives way
/// to the next sooner (2.70 against 2.87 in 40 s). The meshes get no coarser
/// levels of detail (params.lod.edge_ratios emptied): only growth reads them,
/// and building them took about 0.5 s of strip21's start. The overlap
/// screen's level sets get 16 voxels per radius instead of 48: at 48 they
/// took 4.2 s of strip21's 4.6-s start (OpenVDB meshToLevelSet), at 16 the
/// search starts after 1.0-1.6 s (strip21's 5-s median: 3.06 against the
/// shelf start's 4.98, BENCHMARKS.md).
void apply_strip_defaults(Params& params);

/// Height of `state`'s highest vertex, each object placed as the layout
/// file defines it (validate_items_of), above the floor z = 0.
double layout_height(const Problem& problem, const State& state);

/// Lowers the ceiling from `start` (intersection-free, every candidate at
/// full size, in `problem`'s container: the footprint box, at least as tall
/// as the start) until observer.should_stop() or, without a time or work
/// limit, until the lowering step has halved below 0.1 % of the height.
/// Each round: ceiling = best height · (1 − step); objects whose centroid is
/// above a random cut move down by the height removed, any still above the
/// ceiling to it; every object relaxes under the ceiling
/// (params.relax.max_evaluations); kept when it settles, the exact test
/// finds no crossing (conflicting_objects) and the measured height is lower.
/// Up to a few retries from the relaxed state with its most overlapping
/// object put at the least overlapping of params.relax.turns random poses,
/// then the step halves. The result is certified exactly in the box of its
/// own height (falling back to an earlier height if the check refused one).
/// Progress per relaxation (stage "strip"). With params.threads > 0 the
/// parallel loops run in a task arena of that many threads.
StripResult minimize_height(const Problem& problem, const State& start, const Footprint& footprint,
                            const Params& params, Observer& observer);

}  // namespace ipack::engine
