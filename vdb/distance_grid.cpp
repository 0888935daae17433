#include "vdb/distance_grid.h"

#include "vdb/openvdb_mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <cmath>

namespace ipack::vdb {
namespace {

// OpenVDB's interrupter interface over a plain predicate (the base class's
// instantiation of meshToSignedDistanceField is the one the library ships).
struct PollingInterrupter : openvdb::util::NullInterrupter {
  explicit PollingInterrupter(const std::function<bool()>& poll) : poll_(poll) {}
  bool wasInterrupted(int) override { return poll_ && poll_(); }
  const std::function<bool()>& poll_;
};

}  // namespace


DistanceGrid::DistanceGrid(const geometry::Mesh& mesh, double voxel_size, double exterior, double interior,
                           const std::function<bool()>& interrupted)
    : voxel_(voxel_size) {
  detail::initialize_openvdb_once();
  const geometry::Box3 box = geometry::bounding_box(mesh);
  // Grid point (0,0,0) sits one band outside the box's low corner; OpenVDB
  // works in coordinates relative to it, so float rounding is relative to
  // the mesh's size.
  origin_ = box.lo - Vec3::Constant(exterior + voxel_size);
  const Vec3 extent = box.hi - box.lo + Vec3::Constant(2.0 * (exterior + voxel_size));
  nx_ = static_cast<int>(std::ceil(extent.x() / voxel_size)) + 1;
  ny_ = static_cast<int>(std::ceil(extent.y() / voxel_size)) + 1;
  nz_ = static_cast<int>(std::ceil(extent.z() / voxel_size)) + 1;

  const detail::OpenVdbMesh vdb_mesh = detail::openvdb_mesh(mesh, origin_);
  const std::vector<openvdb::Vec4I> no_quads;
  const auto transform = openvdb::math::Transform::createLinearTransform(voxel_size);
  // Bands in voxels, one more than asked so that trilinear reads at the
  // band's edge interpolate exact values.
  const float ex_band = static_cast<float>(exterior / voxel_size + 1.0);
  const float in_band = static_cast<float>(interior / voxel_size + 1.0);
  PollingInterrupter interrupter(interrupted);
  const openvdb::FloatGrid::Ptr grid = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      interrupter.interrupter(), *transform, vdb_mesh.points, vdb_mesh.triangles, no_quads, ex_band, in_band);
  if (interrupted && interrupted()) return;
  const openvdb::FloatGrid::ConstAccessor access = grid->getConstAccessor();
  const float outside = static_cast<float>(exterior + voxel_size), inside = static_cast<float>(-interior);
  values_.resize(static_cast<std::size_t>(nx_) * ny_ * nz_);
  for (int k = 0; k < nz_; ++k) {
    if (interrupted && interrupted()) {
      values_.clear();
      return;
    }
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        // Inactive voxels hold ±background: the sign is right, the size the band's.
        const float v = access.getValue(openvdb::Coord(i, j, k));
        values_[(static_cast<std::size_t>(k) * ny_ + j) * nx_ + i] = std::clamp(v, inside, outside);
      }
  }
}

double DistanceGrid::min_value() const {
  return values_.empty() ? 0.0 : *std::min_element(values_.begin(), values_.end());
}

double DistanceGrid::value(const Vec3& p, Vec3* gradient) const {
  const Vec3 g = (p - origin_) / voxel_;
  // Clamp into the grid (the last cell's far corner included).
  const Vec3 hi(nx_ - 1, ny_ - 1, nz_ - 1);
  const Vec3 c = g.cwiseMax(Vec3::Zero()).cwiseMin(hi);
  const int i = std::min(static_cast<int>(c.x()), nx_ - 2);
  const int j = std::min(static_cast<int>(c.y()), ny_ - 2);
  const int k = std::min(static_cast<int>(c.z()), nz_ - 2);
  const double fx = c.x() - i, fy = c.y() - j, fz = c.z() - k;
  const double v000 = at(i, j, k), v100 = at(i + 1, j, k), v010 = at(i, j + 1, k), v110 = at(i + 1, j + 1, k);
  const double v001 = at(i, j, k + 1), v101 = at(i + 1, j, k + 1), v011 = at(i, j + 1, k + 1),
               v111 = at(i + 1, j + 1, k + 1);
  const double x00 = v000 + fx * (v100 - v000), x10 = v010 + fx * (v110 - v010);
  const double x01 = v001 + fx * (v101 - v001), x11 = v011 + fx * (v111 - v011);
  const double y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
  double value = y0 + fz * (y1 - y0);
  const Vec3 beyond = (g - c) * voxel_;
  const double away = beyond.norm();
  if (gradient) {
    const double dx0 = (v100 - v000) + fy * ((v110 - v010) - (v100 - v000));
    const double dx1 = (v101 - v001) + fy * ((v111 - v011) - (v101 - v001));
    const double dy0 = x10 - x00, dy1 = x11 - x01;
    *gradient = Vec3(dx0 + fz * (dx1 - dx0), dy0 + fz * (dy1 - dy0), y1 - y0) / voxel_;
    if (away > 0.0) *gradient = beyond / away;
  }
  return value + away;
}

}  // namespace ipack::vdb
