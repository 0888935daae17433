#pragma once
// Rigid and similarity transforms used by layouts and the solver.

#include "geometry/mesh.h"

#include <Eigen/Geometry>

namespace ipack::geometry {

/// World point = rotation * v + translation (the layout file's convention).
struct RigidTransform {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& v) const { return rotation * v + translation; }
};

/// Pose of a solver object: x = position + scale * rotation * (v - pivot),
/// pivot being the shape's volume centroid. At scale 1 it equals the rigid
/// transform {rotation, position - rotation * pivot}.
struct ScaledPose {
  double scale = 1.0;
  Mat3 rotation = Mat3::Identity();
  Vec3 position = Vec3::Zero();
  Vec3 apply(const Vec3& v, const Vec3& pivot) const { return position + scale * (rotation * (v - pivot)); }
  RigidTransform rigid(const Vec3& pivot) const { return {rotation, position - rotation * pivot}; }
};

/// Rotation of the paper (§4.2.2): R = Rx(θx) Ry(θy) Rz(θz) with the paper's sign convention.
inline Mat3 paper_rotation(const Vec3& theta) {
  const double cx = std::cos(theta.x()), sx = std::sin(theta.x());
  const double cy = std::cos(theta.y()), sy = std::sin(theta.y());
  const double cz = std::cos(theta.z()), sz = std::sin(theta.z());
  Mat3 rx, ry, rz;
  rx << 1, 0, 0, 0, cx, sx, 0, -sx, cx;
  ry << cy, 0, -sy, 0, 1, 0, sy, 0, cy;
  rz << cz, sz, 0, -sz, cz, 0, 0, 0, 1;
  return rx * ry * rz;
}

/// Nearest rotation matrix (polar decomposition via SVD), det +1.
Mat3 orthonormalize(const Mat3& m);

/// True when m is orthonormal with determinant +1 within tol.
bool is_proper_rotation(const Mat3& m, double tol = 1e-9);

/// Points of mesh transformed into world coordinates, evaluated in double.
std::vector<Vec3> transformed_vertices(const Mesh& mesh, const RigidTransform& pose);

}  // namespace ipack::geometry
