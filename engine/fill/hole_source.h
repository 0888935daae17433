#pragma once
// Where `ipack fill` looks for room: a small interface in front of the hole
// detector, so that the exact probes of today (probe_holes.h) and a
// free-space distance field can take turns without the driver changing.

#include "engine/combinatorial/hole_filling.h"  // Hole

#include <vector>

namespace ipack::engine {

class HoleSource {
 public:
  virtual ~HoleSource() = default;
  /// Object `index` of the scene was added: the holes it covers or narrows change.
  virtual void on_added(int index) = 0;
  /// The largest hole of radius at least `min_radius` that was neither
  /// rejected nor is centred in a rejected one; radius 0 when none is left.
  /// Its radius is the distance from its centre to the nearest surface
  /// (exact where it exceeds what the shapes' level sets can tell).
  virtual Hole next(double min_radius) = 0;
  /// `hole` (a hole next() returned) took nothing: neither it nor a hole
  /// centred inside it is offered again.
  virtual void reject(const Hole& hole) = 0;
  /// The holes of radius at least `min_radius` left, pairwise apart (none
  /// crossing a larger one), largest first, at most `max_count` (for reports
  /// and the progress line's "holes left").
  virtual std::vector<Hole> holes(double min_radius, int max_count) const = 0;
};

}  // namespace ipack::engine
