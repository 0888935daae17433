#pragma once
// The project's triangle mesh: plain Eigen arrays, no third-party types.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace ipack::geometry {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Face = std::array<int, 3>;

/// Axis-aligned box; empty when lo > hi.
struct Box3 {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  void extend(const Box3& b) { lo = lo.cwiseMin(b.lo); hi = hi.cwiseMax(b.hi); }
  bool empty() const { return (lo.array() > hi.array()).any(); }
  bool overlaps(const Box3& b, double margin = 0.0) const {
    return ((lo.array() - margin) <= b.hi.array()).all() && ((b.lo.array() - margin) <= hi.array()).all();
  }
  Vec3 size() const { return hi - lo; }
  Vec3 center() const { return 0.5 * (lo + hi); }
  /// Distance from p to the box (0 inside).
  double distance(const Vec3& p) const { return (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm(); }
  /// Distance between the boxes (0 when they overlap).
  double distance(const Box3& b) const { return (b.lo - hi).cwiseMax(lo - b.hi).cwiseMax(0.0).norm(); }
};

/// Closed, consistently oriented (outward normals) triangle mesh after checks.
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Face> faces;  ///< counter-clockwise seen from outside
};

/// Bounding box of all vertices.
Box3 bounding_box(const Mesh& mesh);

/// Signed enclosed volume (divergence theorem); positive for outward orientation.
double signed_volume(const Mesh& mesh);

/// Volume centroid (centre of mass of the enclosed solid, uniform density).
/// Falls back to the vertex mean when the volume is zero.
Vec3 volume_centroid(const Mesh& mesh);

/// Principal axes of the solid's inertia about its volume centroid: columns
/// are unit axes sorted by decreasing extent, forming a right-handed frame.
Mat3 principal_axes(const Mesh& mesh);

/// Total surface area.
double surface_area(const Mesh& mesh);

/// Reverses every face (turns an inverted mesh outward).
void flip_orientation(Mesh& mesh);

/// The meshes' vertices and faces in one mesh, in order (several shells or parts).
Mesh merge_meshes(const std::vector<Mesh>& parts);

/// One vertex per connected component of the faces (edge- or vertex-connected),
/// the smallest index of each, ascending. A closed component that no other
/// surface meets lies inside that surface or outside it as a whole, so one
/// vertex decides for the component: every containment test needs one per
/// component, not one per mesh (an item of two parts, a container with inner
/// obstacle shells).
std::vector<int> component_representatives(const Mesh& mesh);

}  // namespace ipack::geometry
