#pragma once
// The feasibility screen of issue 12 §2 (the design card's "enlargement
// feasibility check"): before a candidate is put into a hole and grown
// there — a start-pose search and a dozen growth steps — the pairs that
// cannot work are rejected from the free-space field alone.

#include "engine/combinatorial/hole_detection.h"
#include "engine/problem.h"
#include "geometry/random.h"

#include <vector>

namespace ipack::vdb {
class FreeSpaceField;
}

namespace ipack::engine {

/// Why a (shape, hole) pair was rejected, or kMayFit.
enum class Feasibility { kMayFit, kInscribedTooLarge, kOverlapTooLarge };

struct FeasibilityParams {
  /// The scale the newcomer must reach in the hole (hole filling's commit
  /// scale): its inscribed ball at that scale must fit the hole's.
  double needed_scale = 0.78;
  int turns = 8;               ///< K random turns at full size; the least overlapping counts
  double overlap_bound = 0.5;  ///< share of the shape's volume inside obstacles at that turn above which it cannot work
};

/// Screens (shape, hole) pairs against a state's free-space field.
class FeasibilityScreen {
 public:
  /// Samples every shape's interior once (a lattice of ~1,000 points).
  FeasibilityScreen(const Problem& problem, const FreeSpaceTracker& tracker, FeasibilityParams params = {});
  /// kInscribedTooLarge when needed_scale × the shape's inscribed radius
  /// (from its own field) exceeds the hole's radius plus the field's error;
  /// kOverlapTooLarge when, at full size centred on the hole, every one of
  /// `turns` random turns (seeded by rng) has more than overlap_bound of the
  /// shape's interior points where the field is below −error (inside an
  /// object or outside the container); else kMayFit.
  Feasibility check(const vdb::FreeSpaceField& field, int shape, const Hole& hole, geometry::Rng& rng) const;
  /// The best turn's overlap share (for calibration and tests).
  double best_overlap(const vdb::FreeSpaceField& field, int shape, const Hole& hole, geometry::Rng& rng) const;

 private:
  const Problem& problem_;
  const FreeSpaceTracker& tracker_;
  FeasibilityParams params_;
  std::vector<std::vector<Vec3>> interior_;  ///< per shape, rest frame minus centroid
};

}  // namespace ipack::engine
