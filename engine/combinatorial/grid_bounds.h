#pragma once
// Bounds of a distance grid's trilinear value over a box, for the overlap
// relaxation's broad phase (overlap_relaxation.cpp): a cluster of samples
// whose box the grid reads at least the margin everywhere cannot add a
// term, so none of its samples is looked up (issue 11: an attempt's wall
// time on the mixed scenes went to lookups of samples far from the other
// surface, inside its bounding ball).

#include "vdb/distance_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

// Inline: the relaxation's evaluation asks these once per sample and
// neighbour (6 % of a mixed-torus run's CPU as calls).

inline const float* GridBounds::block_of(const geometry::Vec3& p, bool inside_only,
                                         const std::vector<float> Level::*which) const {
  const int level = std::min<int>(kBlockLevel, static_cast<int>(levels_.size()) - 1);
  // The cell as DistanceGrid::value finds it.
  const geometry::Vec3 g = (p - origin_) / voxel_;
  const geometry::Vec3 top(nx_ - 1, ny_ - 1, nz_ - 1);
  if (inside_only && ((g.array() < 0.0).any() || (g.array() > top.array()).any())) return nullptr;
  const geometry::Vec3 c = g.cwiseMax(geometry::Vec3::Zero()).cwiseMin(top);
  const int i = std::min(static_cast<int>(c.x()), nx_ - 2) >> level;
  const int j = std::min(static_cast<int>(c.y()), ny_ - 2) >> level;
  const int k = std::min(static_cast<int>(c.z()), nz_ - 2) >> level;
  const Level& l = levels_[level];
  return &(l.*which)[l.at(i, j, k)];
}

inline double GridBounds::lower_at(const geometry::Vec3& p) const {
  if (levels_.empty()) return -std::numeric_limits<double>::infinity();
  const double least = *block_of(p, false, &Level::lo);
  // Beyond the grid the value grows by the distance to it.
  const geometry::Vec3 beyond = (origin_ - p).cwiseMax(p - origin_ - extent_);
  return beyond.maxCoeff() > 0.0 ? least + beyond.cwiseMax(0.0).norm() : least;
}

inline double GridBounds::upper_at(const geometry::Vec3& p) const {
  if (levels_.empty()) return std::numeric_limits<double>::infinity();
  const float* v = block_of(p, true, &Level::hi);
  return v ? *v : std::numeric_limits<double>::infinity();
}

}  // namespace ipack::engine
