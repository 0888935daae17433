#pragma once
// A global orientation choice before the local steps. Growth turns an object
// by at most params.growth.max_rotation per step, so it keeps the first local
// optimum of wherever the object starts: a 4 × 0.1 × 0.1 rod in a box of side
// 2 stops at 0.5 along an axis though it fits at 0.8 along the diagonal, and
// an L-piece fits its slot in one orientation only. Growth (at its start and
// when an object stalls) and every insertion first pick, among a few
// symmetry-aware orientations and random turns, the one at which the object
// is free at the largest scale where it stands.

#include "engine/problem.h"
#include "engine/state.h"
#include "geometry/random.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ipack::engine {

/// Orientations worth trying for objects of `shape`, in this order: the 24
/// turns that put the mesh's own axes onto the container box's axes, the 24
/// that put the shape's principal axes of inertia onto them (when they are
/// not the mesh's axes), its longest principal axis along each of the box's 4
/// body and 6 face diagonals (two rolls each), then `random_turns` random
/// turns (random_turn, uniform). Restricted to the shape's rotation mode:
/// only the identity for kNone; for kZ the 24 turns about z by multiples of
/// π/12, then the random z turns. Duplicates are left out.
std::vector<Mat3> orientation_candidates(const Problem& problem, const Shape& shape, int random_turns,
                                         geometry::Rng& rng);

/// The first of `candidates` at which `shape`, its centroid at `site`, fits
/// the point set `cell` at the largest scale, measured by extents: the scale
/// at which the shape's extent from its centroid (coarsest LOD's vertices)
/// reaches the cell's extent from the site, in the worst of the 26 directions
/// of the axes and the face and body diagonals. Cheap (no exact test): the
/// start orientation of growth, when every neighbour is still small.
/// @param candidates at least one rotation
Mat3 best_cell_orientation(const Shape& shape, const std::vector<Vec3>& cell, const Vec3& site,
                           const std::vector<Mat3>& candidates);

/// What a newcomer must clear: the container and `others` (placed once, so
/// that many poses can be tested against them).
class FreeSpace {
 public:
  /// @param others the objects the tested poses must clear (copied)
  FreeSpace(const Problem& problem, std::vector<ObjectState> others);
  /// Whether `object` at its pose is inside the container and apart from
  /// every other by the solver's clearances (pose_is_free's test).
  bool is_free(const ObjectState& object) const;
  /// The largest scale in [lo, hi] at which `object` (at its position and
  /// rotation) is free, by bisection to a relative width of `tolerance`;
  /// 0 when it is not free at `lo`. Freedom need not be monotone in the
  /// scale for a non-convex object: the answer is a free scale, not
  /// necessarily the largest one.
  double largest_free_scale(ObjectState object, double lo, double hi, double tolerance = 1e-3) const;

 private:
  const Problem* problem_;
  std::vector<ObjectState> others_;
  std::vector<geometry::PlacedMesh> placed_;
};

/// One orientation and the scale at which the object is free in it.
struct OrientationScore {
  Mat3 rotation = Mat3::Identity();
  double scale = 0.0;  ///< largest free scale found; 0: not free at the lowest scale asked
};

/// The `keep` orientations among `candidates` at which `object` (at its
/// position) is free at the largest scale in [lo, hi], best first (ties keep
/// the candidates' order). A candidate is first tested at the scale it must
/// beat (the keep-th best so far), so that most cost one exact test.
/// @param object its position and shape are used; its rotation and scale are not
/// @return at most `keep` scores, each > 0
std::vector<OrientationScore> rank_orientations(const FreeSpace& space, const ObjectState& object,
                                                const std::vector<Mat3>& candidates, double lo, double hi,
                                                std::size_t keep);

/// The best of `candidates` for `object` where it stands (rank_orientations
/// with keep 1), or its own rotation and scale when none is free at a larger
/// scale than it has now: the choice never makes an object smaller.
/// @param object a pose free in `space`
OrientationScore choose_orientation(const FreeSpace& space, const ObjectState& object,
                                    const std::vector<Mat3>& candidates, double hi);

/// Growth when objects stall: each object below full size (and active, when
/// `active` is not empty) in turn, against the container and every other
/// object as it is by then, takes the orientation of orientation_candidates
/// (`random_turns` random ones, seeded by `seed` and the object) at which it
/// is free at the largest scale where it stands, with that scale (at most 1),
/// when that is more than `min_gain` (relative) above its own. Turned
/// objects lose their contacts (they described the old pose).
/// @param state an intersection-free state
/// @param turned optional: how many objects were turned
/// @return an intersection-free state; no object is smaller than in `state`
State reorient_stalled(const Problem& problem, const State& state, const std::vector<char>& active, int random_turns,
                       std::uint64_t seed, double min_gain, int* turned = nullptr);

}  // namespace ipack::engine
