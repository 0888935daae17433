#pragma once
// `ipack fill --move near`: a newcomer at full size in a hole too tight for
// it with every item held, and the items within reach of the hole shifting
// and turning rigidly (scale 1) to make room: the overlap relaxation
// (engine/combinatorial/overlap_relaxation.h) of the newcomer and those
// items, everything else holding still, kept only when the exact test finds
// the newcomer and every moved item free of all the others and inside the
// container; pairs it finds crossing relax again asking a wider margin (up
// to 6 rounds, engine/combinatorial/widening_rounds.h). Nothing leaves,
// nothing shrinks.

#include "engine/combinatorial/hole_detection.h"  // Hole
#include "engine/fill/placed_scene.h"
#include "engine/observer.h"
#include "engine/params.h"
#include "geometry/random.h"

#include <memory>
#include <utility>
#include <vector>

namespace ipack::engine {

class OverlapRelaxation;
struct ExactFindings;

struct NearMoveParams {
  /// Items whose box comes within the hole's radius plus `reach` times the
  /// newcomer's bounding radius of the hole's centre move.
  double reach = 1.0;
  int max_movers = 12;        ///< at most this many, those closest to the hole (by the gap of their balls)
  int max_evaluations = 400;  ///< energy evaluations per relaxation
  /// The clearance the relaxation asks, times the smallest shape's bounding
  /// radius (pack's is 0.01): demo filled with spheres of 0.06, 0.01 kept
  /// 8 of 19 settled relaxations exactly, 0.03 16 of 21, 0.05 15 of 19.
  double margin = 0.03;
};

/// An insertion that moved items.
struct NearMove {
  ObjectState newcomer;                            ///< at scale 1
  std::vector<std::pair<int, ObjectState>> moved;  ///< scene index and new state (scale 1) of each item that moved, ascending
};

class NearMover {
 public:
  /// @param scene   the placed items; outlives the mover, which reads it only
  /// @param params  relax settings (turns, margin, grids' resolution)
  NearMover(const Problem& problem, const PlacedScene& scene, const Params& params, NearMoveParams near,
            Observer& observer);
  ~NearMover();
  NearMover(const NearMover&) = delete;
  NearMover& operator=(const NearMover&) = delete;

  /// Puts `newcomer` (shape and candidate set) at the hole's centre, at the
  /// least overlapping of params.relax.turns random turns, and relaxes it with
  /// the items within reach. The relaxation's distance grids are built on
  /// the first call. Counts the relaxation's work (engine/work_units.h).
  /// @return true with *out when the exact test passes; false (the scene
  ///         unchanged either way: the caller applies *out)
  bool insert(ObjectState newcomer, const Hole& hole, geometry::Rng& rng, NearMove* out);

  int attempts() const { return attempts_; }
  int settled() const { return settled_; }  ///< attempts whose relaxation reached no overlap (before the exact test)
  int rescued() const { return rescued_; }  ///< insertions kept after widening rounds (the first exact test refused them)

 private:
  bool ready();
  std::vector<int> movers_for(const Hole& hole, double newcomer_radius) const;
  NearMove move_of(const State& local, const State& relaxed, const std::vector<char>& movable,
                   const std::vector<int>& scene_index, int me) const;
  ExactFindings exact_findings(const NearMove& move, const std::vector<int>& scene_index) const;

  const Problem& problem_;
  const PlacedScene& scene_;
  const Params& params_;
  NearMoveParams near_;
  Observer& observer_;
  std::unique_ptr<OverlapRelaxation> relaxation_;
  double largest_radius_ = 0.0;
  int attempts_ = 0;
  int settled_ = 0;
  int rescued_ = 0;
};

}  // namespace ipack::engine
