#include "geometry/transform.h"

#include <Eigen/SVD>

namespace ipack::geometry {

Vec3 rigid_apply(const Mat3& r, const Vec3& t, const Vec3& v) {
  const double x = v.x(), y = v.y(), z = v.z();
  return Vec3(((r(0, 0) * x + r(0, 1) * y) + r(0, 2) * z) + t.x(),
              ((r(1, 0) * x + r(1, 1) * y) + r(1, 2) * z) + t.y(),
              ((r(2, 0) * x + r(2, 1) * y) + r(2, 2) * z) + t.z());
}

Mat3 orthonormalize(const Mat3& m) {
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 u = svd.matrixU();
  const Mat3 v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0) u.col(2) = -u.col(2);
  return u * v.transpose();
}

bool is_proper_rotation(const Mat3& m, double tol) {
  if (!m.allFinite()) return false;
  return (m * m.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() <= tol && std::abs(m.determinant() - 1.0) <= tol;
}

std::vector<Vec3> transformed_vertices(const Mesh& mesh, const RigidTransform& pose) {
  std::vector<Vec3> out;
  out.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) out.push_back(rigid_apply(pose.rotation, pose.translation, v));
  return out;
}

}  // namespace ipack::geometry
