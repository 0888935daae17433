#include "geometry/transform.h"

#include <Eigen/SVD>

namespace ipack::geometry {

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
  for (const Vec3& v : mesh.vertices) out.push_back(pose.apply(v));
  return out;
}

}  // namespace ipack::geometry
