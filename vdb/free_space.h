#pragma once
// The free space W = container interior minus the placed objects, as a
// signed distance field on a dense world grid (issue 12 §1): positive inside
// W, the distance to its boundary. The container's field fills its whole
// interior, so an empty ball of any size is measurable; each shape has one
// field in its rest frame (vdb::DistanceGrid) and an instance reads it
// through its pose. The distance to a union is the min of the distances, so
// an insert is exact and local, and a removal recomputes only the voxels the
// instance was nearest to. Medial balls (holes) are the field's local maxima.

#include "geometry/transform.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace ipack::vdb {

using geometry::Vec3;

/// A ball in W: centre and radius.
struct Ball {
  Vec3 centre = Vec3::Zero();
  double radius = 0.0;
};

/// What the last insert or remove cost, for tests and reports.
struct FieldUpdateStats {
  long visited = 0;  ///< voxels whose value was computed
  long changed = 0;  ///< voxels whose value or owner changed
};

class FreeSpaceField {
 public:
  /// @param container closed, outward-oriented mesh; inner shells (oriented
  ///        inward) are obstacles, outside W: each is kept as a fixed instance
  ///        of its own shape (so shape and instance ids are opaque numbers)
  /// @param voxel_size grid spacing h of the world grid and of every shape's
  ///        rest-frame grid (at scale 1)
  /// The world grid spans the container's box plus two voxels; memory is
  /// 16 bytes per voxel (value, wall distance, owner, visit stamp) plus the
  /// owned-voxel lists of the instances.
  FreeSpaceField(const geometry::Mesh& container, double voxel_size);
  ~FreeSpaceField();
  FreeSpaceField(FreeSpaceField&&) noexcept;
  FreeSpaceField& operator=(FreeSpaceField&&) noexcept;

  /// Registers a shape by its rest-frame mesh (its field is built once: the
  /// mesh's box grown by kShapeReach radii, the whole interior); returns its id.
  int add_shape(const geometry::Mesh& rest_mesh);

  /// An instance of `shape` at x = pose.position + pose.scale·R·(v − pivot)
  /// (engine's ObjectState convention, pivot the shape's centroid), scale in
  /// (0, 1]; returns its id. Only the voxels where the instance is nearer than what was there are
  /// visited (a flood from its box): the cost grows with its size and the
  /// empty space around it, not with the scene.
  int insert(int shape, const geometry::ScaledPose& pose, const Vec3& pivot);
  /// Takes an instance out: the voxels it owned are recomputed from the
  /// container and the instances near them (a spatial hash of instance boxes).
  /// The field is then what it was before the instance's insert (the values
  /// are mins of the same terms).
  void remove(int instance);
  /// remove + insert with the same id (obstacles stay).
  void move(int instance, const geometry::ScaledPose& pose, const Vec3& pivot);
  /// Instances currently in the field (obstacles not counted).
  int instances() const;

  /// Signed distance to the boundary of W at p, positive inside W, trilinear
  /// in the world grid. Error bound: |distance − exact| ≤ error_bound() when
  /// the nearest surface is the container or an instance within kShapeReach
  /// of its radius (its grid); farther from every instance the instance term
  /// is its grid's edge value plus the distance to the grid, an upper bound.
  /// Outside the grid: the nearest grid value minus the distance to it.
  double distance(const Vec3& p) const;
  /// (√3 + 0.1)·h: trilinear in the world grid (at most √3/2·h for a
  /// 1-Lipschitz field) of world-grid values read trilinearly from the shape
  /// grids (√3/2·h·scale, scale ≤ 1), plus float storage and OpenVDB's
  /// distances. Measured: 0.47·h at worst on 1,500 random points
  /// (tests/vdb/free_space_test.cpp).
  double error_bound() const;

  /// Local maxima of the field (voxels not below any of their 26 neighbours)
  /// with value ≥ min_radius: medial-ball centres, largest first, a ball kept
  /// only when no larger kept one covers or crosses it (centres closer than
  /// the sum of radii; paper §4.6), at most max_count. Radii are field values
  /// (within error_bound()): refine them with exact distances.
  std::vector<Ball> holes(double min_radius, int max_count) const;

  /// Largest inscribed radius of a registered shape at scale 1 (deepest
  /// value of its own field; within its error bound).
  double inscribed_radius(int shape) const;

  double voxel_size() const;
  long voxels() const;
  /// Bytes held by the world grid, the shape grids and the instance lists.
  long memory_bytes() const;
  /// Cost of the last insert or remove.
  FieldUpdateStats last_update() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A shape's rest-frame grid spans its box grown by this many radii.
inline constexpr double kShapeReach = 1.5;

}  // namespace ipack::vdb
