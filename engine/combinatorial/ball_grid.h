#pragma once
// A uniform grid of objects' bounding balls, visited nearest first: a query
// point meets the balls of its own neighbourhood, not the scene's. The hole
// search's exact free-space distance (hole_detection.h) went over every
// object per probe, and with it one insertion by relaxation grew with the
// scene (issue 12 §3: ×4.9 in CPU at 3,000 objects against 100, nearly all
// of it the hole search).

#include "geometry/mesh.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ipack::engine {

class BallGrid {
 public:
  BallGrid() = default;  ///< no balls: visit_near visits nothing
  /// @param centres the balls' centres
  /// @param radii   their radii (same count)
  BallGrid(const std::vector<geometry::Vec3>& centres, const std::vector<double>& radii);

  /// Calls visit(j) for every ball j that can lie nearer to x than
  /// `reach()` (reach read again after each ring of cells: it may shrink as
  /// the visits go), in rings of cells of growing distance around x; a ball
  /// beyond the reach may be visited too. Each ball at most once.
  template <class Visit, class Reach>
  void visit_near(const geometry::Vec3& x, Visit&& visit, Reach&& reach) const;

 private:
  void visit_cell(int i, int j, int k, const auto& visit) const;

  geometry::Vec3 origin_ = geometry::Vec3::Zero();
  double cell_ = 1.0;
  double largest_radius_ = 0.0;
  int dims_[3] = {0, 0, 0};
  std::vector<int> first_;  ///< per cell (x fastest), the start of its balls in members_; one more at the end
  std::vector<int> members_;
};

inline void BallGrid::visit_cell(int i, int j, int k, const auto& visit) const {
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return;
  const int c = (k * dims_[1] + j) * dims_[0] + i;
  for (int m = first_[c]; m < first_[c + 1]; ++m) visit(members_[m]);
}

template <class Visit, class Reach>
void BallGrid::visit_near(const geometry::Vec3& x, Visit&& visit, Reach&& reach) const {
  if (members_.empty()) return;
  int at[3];
  int rings = 0;  // past this ring every cell has been visited
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((x[a] - origin_[a]) / cell_);
    at[a] = static_cast<int>(std::clamp(u, -1.0, static_cast<double>(dims_[a])));
    rings = std::max({rings, at[a], dims_[a] - 1 - at[a]});
  }
  for (int ring = 0; ring <= rings; ++ring) {
    // A ball centred in ring `ring` is at least (ring − 1) cells from x
    // along some axis, its box at least that less its radius.
    if (ring >= 1 && (ring - 1) * cell_ - largest_radius_ >= reach()) return;
    // The cells at Chebyshev distance `ring` from x's: both z faces whole,
    // both y faces between them, both x faces between those.
    for (int dz = -ring; dz <= ring; ++dz) {
      const bool z_face = dz == -ring || dz == ring;
      for (int dy = -ring; dy <= ring; ++dy) {
        if (z_face || dy == -ring || dy == ring) {
          for (int dx = -ring; dx <= ring; ++dx) visit_cell(at[0] + dx, at[1] + dy, at[2] + dz, visit);
        } else {
          visit_cell(at[0] - ring, at[1] + dy, at[2] + dz, visit);
          if (ring > 0) visit_cell(at[0] + ring, at[1] + dy, at[2] + dz, visit);
        }
      }
    }
  }
}

}  // namespace ipack::engine
