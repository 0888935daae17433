#include "vdb/level_set.h"

#include "vdb/openvdb_mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <cmath>

namespace ipack::vdb {


struct LevelSet::Impl {
  openvdb::FloatGrid::Ptr grid;
  double voxel = 1.0;
  // What the stored values may be off by: trilinear interpolation of a
  // 1-Lipschitz field (√3·h), the mesh rounded to float before voxelization
  // and the float values themselves (a small multiple of h covers both for
  // coordinates within a few thousand voxels of the origin).
  double slack = 0.0;
  // Subtracted in double before the float conversion, so that float
  // rounding is relative to the mesh's size, not to its distance from 0.
  Vec3 origin = Vec3::Zero();
};

LevelSet::LevelSet(const geometry::Mesh& mesh, double voxel_size, int half_width) : impl_(std::make_unique<Impl>()) {
  detail::initialize_openvdb_once();
  impl_->voxel = voxel_size;
  impl_->slack = (std::sqrt(3.0) + 0.01) * voxel_size;
  impl_->origin = geometry::bounding_box(mesh).center();
  const detail::OpenVdbMesh vdb_mesh = detail::openvdb_mesh(mesh, impl_->origin);
  const auto transform = openvdb::math::Transform::createLinearTransform(voxel_size);
  impl_->grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*transform, vdb_mesh.points, vdb_mesh.triangles,
                                                                    static_cast<float>(half_width));
}

LevelSet::~LevelSet() = default;
LevelSet::LevelSet(LevelSet&&) noexcept = default;
LevelSet& LevelSet::operator=(LevelSet&&) noexcept = default;

double LevelSet::distance_bound(const Vec3& p) const {
  const Vec3 u = p - impl_->origin;
  const openvdb::Vec3d index = impl_->grid->transform().worldToIndex(openvdb::Vec3d(u.x(), u.y(), u.z()));
  // Tree reads are thread-safe; an accessor per call would cost more than it caches here.
  const double value = openvdb::tools::BoxSampler::sample(impl_->grid->tree(), index);
  if (value > impl_->slack) return value - impl_->slack;
  if (value < -impl_->slack) return value + impl_->slack;
  return 0.0;
}

double LevelSet::voxel_size() const { return impl_->voxel; }

long LevelSet::active_voxels() const { return static_cast<long>(impl_->grid->activeVoxelCount()); }

}  // namespace ipack::vdb
