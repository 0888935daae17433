#pragma once
// A dense signed distance grid of a closed mesh with trilinear values and
// their gradient, for the overlap relaxation (engine/combinatorial/
// overlap_relaxation.h), which needs a smooth penetration depth everywhere
// inside an object, not only in a narrow band. OpenVDB computes the field;
// the grid copies it into a flat array so that a lookup is eight loads.

#include "geometry/mesh.h"

#include <array>
#include <functional>
#include <vector>

namespace ipack::vdb {

using geometry::Vec3;

class DistanceGrid {
 public:
  DistanceGrid() = default;
  /// @param mesh closed, outward-oriented mesh, in the frame queries use
  /// @param voxel_size grid spacing h
  /// @param exterior how far outside the surface the field is exact (length);
  ///        the grid spans the mesh's box grown by this much
  /// @param interior how far inside it is exact (length); deeper points read
  ///        −interior (use the mesh's radius to cover the whole inside)
  /// @param interrupted optional, polled (from several threads) while the
  ///        field is computed: once it returns true the construction stops
  ///        and the grid is left empty()
  DistanceGrid(const geometry::Mesh& mesh, double voxel_size, double exterior, double interior,
               const std::function<bool()>& interrupted = {});

  /// Signed distance at p (negative inside), trilinear; `gradient` (may be
  /// null) receives its gradient. Beyond the grid: the value at the nearest
  /// grid point plus the distance to it, growing away from the grid.
  double value(const Vec3& p, Vec3* gradient) const;

  bool empty() const { return values_.empty(); }
  double voxel_size() const { return voxel_; }
  /// Grid points per axis, and the stored value at a grid point (the raw
  /// samples, for a caller that resamples the field on the same lattice).
  std::array<int, 3> dims() const { return {nx_, ny_, nz_}; }
  float sample(int i, int j, int k) const { return values_[(static_cast<std::size_t>(k) * ny_ + j) * nx_ + i]; }
  /// World position of grid point (0, 0, 0).
  const Vec3& origin() const { return origin_; }
  /// Smallest stored value: minus the radius of the largest inscribed ball
  /// (to the grid's accuracy), when the interior reach covers it.
  double min_value() const;

 private:
  double at(int i, int j, int k) const { return values_[(static_cast<std::size_t>(k) * ny_ + j) * nx_ + i]; }
  std::vector<float> values_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  Vec3 origin_ = Vec3::Zero();  ///< world position of grid point (0, 0, 0)
  double voxel_ = 1.0;
};

}  // namespace ipack::vdb
