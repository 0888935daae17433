#include "engine/combinatorial/grid_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ipack::engine {

using geometry::Vec3;

GridBounds::GridBounds(const vdb::DistanceGrid& grid) {
  if (grid.empty()) return;
  const auto [gx, gy, gz] = grid.dims();
  if (gx < 2 || gy < 2 || gz < 2) return;
  origin_ = grid.origin();
  voxel_ = grid.voxel_size();
  nx_ = gx, ny_ = gy, nz_ = gz;
  extent_ = Vec3(gx - 1, gy - 1, gz - 1) * grid.voxel_size();
  // Level 0: the grid's cells, each bounded by its 8 points (a trilinear
  // value is a convex combination of them).
  Level base;
  base.nx = gx - 1, base.ny = gy - 1, base.nz = gz - 1;
  base.cell = grid.voxel_size();
  base.lo.resize(static_cast<std::size_t>(base.nx) * base.ny * base.nz);
  base.hi.resize(base.lo.size());
  for (int k = 0; k < base.nz; ++k)
    for (int j = 0; j < base.ny; ++j)
      for (int i = 0; i < base.nx; ++i) {
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int d = 0; d < 8; ++d) {
          const float v = grid.sample(i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1));
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
        base.lo[base.at(i, j, k)] = lo, base.hi[base.at(i, j, k)] = hi;
      }
  levels_.push_back(std::move(base));
  while (levels_.back().nx > 1 || levels_.back().ny > 1 || levels_.back().nz > 1) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.nx = (fine.nx + 1) / 2, coarse.ny = (fine.ny + 1) / 2, coarse.nz = (fine.nz + 1) / 2;
    coarse.cell = 2.0 * fine.cell;
    const std::size_t cells = static_cast<std::size_t>(coarse.nx) * coarse.ny * coarse.nz;
    coarse.lo.assign(cells, std::numeric_limits<float>::infinity());
    coarse.hi.assign(coarse.lo.size(), -std::numeric_limits<float>::infinity());
    for (int k = 0; k < fine.nz; ++k)
      for (int j = 0; j < fine.ny; ++j)
        for (int i = 0; i < fine.nx; ++i) {
          const std::size_t c = coarse.at(i / 2, j / 2, k / 2), f = fine.at(i, j, k);
          coarse.lo[c] = std::min(coarse.lo[c], fine.lo[f]);
          coarse.hi[c] = std::max(coarse.hi[c], fine.hi[f]);
        }
    levels_.push_back(std::move(coarse));
  }
}

const GridBounds::Level& GridBounds::level_for(const Vec3& lo, const Vec3& hi, int range[3][2]) const {
  // A little wider than asked: a point on a cell's face may be read in
  // either cell.
  const double width = (hi - lo).maxCoeff();
  std::size_t l = 0;
  while (l + 1 < levels_.size() && levels_[l].cell < width) ++l;
  const Level& level = levels_[l];
  const int n[3] = {level.nx, level.ny, level.nz};
  const double pad = 1e-6 * levels_.front().cell;
  for (int d = 0; d < 3; ++d) {
    const double a = std::floor((lo[d] - origin_[d] - pad) / level.cell);
    const double b = std::floor((hi[d] - origin_[d] + pad) / level.cell);
    range[d][0] = static_cast<int>(std::clamp(a, 0.0, n[d] - 1.0));
    range[d][1] = static_cast<int>(std::clamp(b, 0.0, n[d] - 1.0));
  }
  return level;
}

double GridBounds::lower(const Vec3& lo, const Vec3& hi) const {
  if (levels_.empty()) return -std::numeric_limits<double>::infinity();
  int r[3][2];
  const Level& level = level_for(lo, hi, r);
  float least = std::numeric_limits<float>::infinity();
  for (int k = r[2][0]; k <= r[2][1]; ++k)
    for (int j = r[1][0]; j <= r[1][1]; ++j)
      for (int i = r[0][0]; i <= r[0][1]; ++i) least = std::min(least, level.lo[level.at(i, j, k)]);
  // Beyond the grid the value grows by the distance to it.
  const Vec3 below = origin_ - hi, above = lo - origin_ - extent_;
  return least + below.cwiseMax(above).cwiseMax(0.0).norm();
}

double GridBounds::upper(const Vec3& lo, const Vec3& hi) const {
  if (levels_.empty() || (lo - origin_).minCoeff() < 0.0 || (hi - origin_ - extent_).maxCoeff() > 0.0)
    return std::numeric_limits<double>::infinity();
  int r[3][2];
  const Level& level = level_for(lo, hi, r);
  float most = -std::numeric_limits<float>::infinity();
  for (int k = r[2][0]; k <= r[2][1]; ++k)
    for (int j = r[1][0]; j <= r[1][1]; ++j)
      for (int i = r[0][0]; i <= r[0][1]; ++i) most = std::max(most, level.hi[level.at(i, j, k)]);
  return most;
}

}  // namespace ipack::engine
