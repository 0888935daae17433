#pragma once
// Narrow-band signed distance fields (OpenVDB level sets) of closed meshes,
// and the conservative screens built on them: "certainly apart" and
// "certainly inside" answers that let the exact overlap guard skip its
// triangle tests. OpenVDB stays in the .cpp (PLATFORM.md: 22 s per TU).

#include "geometry/mesh.h"

#include <memory>

namespace ipack::vdb {

using geometry::Vec3;

/// Band half-width in voxels. Wider than OpenVDB's default 3: the screens
/// clear a triangle when the bound at its centre exceeds its size, so the
/// bound must reach a few triangle sizes (≈ (half-width − √3) voxels).
inline constexpr int kHalfWidth = 10;

/// Signed distance to a closed mesh (negative inside), sampled on a voxel
/// grid in a narrow band around the surface. Build once, query from many
/// threads.
class LevelSet {
 public:
  /// @param mesh closed, outward-oriented mesh, in the frame queries use
  /// @param voxel_size grid spacing h
  /// @param half_width band half-width in voxels (beyond it the field holds ±half_width·h)
  LevelSet(const geometry::Mesh& mesh, double voxel_size, int half_width = kHalfWidth);
  ~LevelSet();
  LevelSet(LevelSet&&) noexcept;
  LevelSet& operator=(LevelSet&&) noexcept;

  /// A lower bound of |distance| from p to the surface, with its side:
  /// positive outside, negative inside. The true signed distance d satisfies
  /// d >= bound when bound > 0 and d <= bound when bound < 0 (trilinear
  /// interpolation of a 1-Lipschitz field is off by at most √3·h, plus the
  /// float storage; beyond the band the stored ±band value is itself a bound).
  /// 0 means "no answer": too close to tell.
  double distance_bound(const Vec3& p) const;

  double voxel_size() const;
  /// Active voxels (for reports and tests).
  long active_voxels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Voxel size for an object level set: radius / this.
inline constexpr double kVoxelsPerRadius = 48.0;

}  // namespace ipack::vdb
