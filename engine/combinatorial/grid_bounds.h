#pragma once
// Bounds of a distance grid's trilinear value over a box, for the overlap
// relaxation's broad phase (overlap_relaxation.cpp): a cluster of samples
// whose box the grid reads at least the margin everywhere cannot add a
// term, so none of its samples is looked up (issue 11: an attempt's wall
// time on the mixed scenes went to lookups of samples far from the other
// surface, inside its bounding ball).

#include "vdb/distance_grid.h"

#include <vector>

namespace ipack::engine {

class GridBounds {
 public:
  GridBounds() = default;
  /// A pyramid of the least and greatest grid point per cell, per 2×2×2
  /// cells, ... up to one cell (the grid must outlive nothing: values are copied).
  explicit GridBounds(const vdb::DistanceGrid& grid);

  /// At most grid.value(p, ·) for every p in the box [lo, hi] (rest
  /// coordinates of the grid), beyond the grid too (the value there only
  /// grows): the least grid point of the cells the box meets, plus the
  /// box's distance to the grid.
  double lower(const geometry::Vec3& lo, const geometry::Vec3& hi) const;
  /// At least grid.value(p, ·) for every p in the box, +infinity when the
  /// box leaves the grid (the value beyond it grows without bound).
  double upper(const geometry::Vec3& lo, const geometry::Vec3& hi) const;

  /// At most grid.value(p, ·) (beyond the grid too): the least grid point
  /// of the block of 2^kBlockLevel cells per axis that holds the cell
  /// grid.value reads at p, plus p's distance to the grid. One load from an
  /// array 1/64 the grid's size.
  double lower_at(const geometry::Vec3& p) const;
  /// At least grid.value(p, ·), +infinity beyond the grid.
  double upper_at(const geometry::Vec3& p) const;

  bool empty() const { return levels_.empty(); }

  static constexpr int kBlockLevel = 2;

 private:
  struct Level {
    int nx = 0, ny = 0, nz = 0;
    double cell = 0.0;  ///< edge length
    std::vector<float> lo, hi;
    std::size_t at(int i, int j, int k) const { return (static_cast<std::size_t>(k) * ny + j) * nx + i; }
  };
  /// The level whose cells are at least as wide as the box, and the box's cell range there.
  const Level& level_for(const geometry::Vec3& lo, const geometry::Vec3& hi, int range[3][2]) const;

  /// The block of `p` at kBlockLevel (as grid.value picks its cell), or
  /// nothing beyond the grid when `inside_only`.
  const float* block_of(const geometry::Vec3& p, bool inside_only, const std::vector<float> Level::*which) const;

  std::vector<Level> levels_;
  double voxel_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;  ///< grid points per axis
  geometry::Vec3 origin_ = geometry::Vec3::Zero();
  geometry::Vec3 extent_ = geometry::Vec3::Zero();  ///< of the grid's points
};

}  // namespace ipack::engine
