#pragma once
// Rigid and similarity transforms used by layouts and the solver.

#include "geometry/mesh.h"

#include <Eigen/Geometry>

namespace ipack::geometry {

/// The layout format's one evaluation of R·v + t (DESIGN.md "Layout file"):
/// x' = ((R00·x + R01·y) + R02·z) + t0, and likewise for y' and z', in IEEE
/// double without fused multiply-add. Out of line and built with
/// -ffp-contract=off, so that the caller's compiler flags cannot change the
/// bits: every reader, writer and checker of a layout goes through it.
Vec3 rigid_apply(const Mat3& r, const Vec3& t, const Vec3& v);

/// World point = rotation * v + translation (the layout file's convention),
/// evaluated by rigid_apply.
struct RigidTransform {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& v) const { return rigid_apply(rotation, translation, v); }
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

/// Points of mesh transformed into world coordinates by rigid_apply.
std::vector<Vec3> transformed_vertices(const Mesh& mesh, const RigidTransform& pose);

}  // namespace ipack::geometry
