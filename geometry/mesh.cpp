#include "geometry/mesh.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <numeric>

namespace ipack::geometry {

Box3 bounding_box(const Mesh& mesh) {
  Box3 box;
  for (const Vec3& v : mesh.vertices) box.extend(v);
  return box;
}

double signed_volume(const Mesh& mesh) {
  // Sum over faces of det[a b c]/6 relative to a reference point near the
  // mesh, which keeps the cancellation error small for far-off meshes.
  if (mesh.vertices.empty()) return 0.0;
  const Vec3 ref = mesh.vertices.front();
  double six_v = 0.0;
  for (const Face& f : mesh.faces) {
    const Vec3 a = mesh.vertices[f[0]] - ref, b = mesh.vertices[f[1]] - ref, c = mesh.vertices[f[2]] - ref;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

Vec3 volume_centroid(const Mesh& mesh) {
  if (mesh.vertices.empty()) return Vec3::Zero();
  const Vec3 ref = mesh.vertices.front();
  double six_v = 0.0;
  Vec3 moment = Vec3::Zero();
  for (const Face& f : mesh.faces) {
    const Vec3 a = mesh.vertices[f[0]] - ref, b = mesh.vertices[f[1]] - ref, c = mesh.vertices[f[2]] - ref;
    const double d = a.dot(b.cross(c));
    six_v += d;
    moment += d * (a + b + c);  // tetrahedron (ref,a,b,c) centroid * 4 * 6V
  }
  if (std::abs(six_v) < 1e-300) {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& v : mesh.vertices) mean += v;
    return mean / double(mesh.vertices.size());
  }
  return ref + moment / (4.0 * six_v);
}

Mat3 principal_axes(const Mesh& mesh) {
  // Second moment of the solid about its centroid, summed over the signed
  // tetrahedra (c, a, b, d) with the closed-form covariance of a tetrahedron.
  const Vec3 c = volume_centroid(mesh);
  Mat3 cov = Mat3::Zero();
  for (const Face& f : mesh.faces) {
    const Vec3 a = mesh.vertices[f[0]] - c, b = mesh.vertices[f[1]] - c, d = mesh.vertices[f[2]] - c;
    const double det = a.dot(b.cross(d));
    // ∫ x xᵀ over tetrahedron (0,a,b,d) = det/120 * (Σ pᵢpᵢᵀ + (Σpᵢ)(Σpᵢ)ᵀ)
    const Vec3 s = a + b + d;
    cov += det / 120.0 * (a * a.transpose() + b * b.transpose() + d * d.transpose() + s * s.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Mat3 axes;
  // Eigen sorts ascending; we want decreasing extent.
  for (int k = 0; k < 3; ++k) axes.col(k) = eig.eigenvectors().col(2 - k);
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  return axes;
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (const Face& f : mesh.faces)
    area += 0.5 * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]).norm();
  return area;
}

void flip_orientation(Mesh& mesh) {
  for (Face& f : mesh.faces) std::swap(f[1], f[2]);
}

Mesh merge_meshes(const std::vector<Mesh>& parts) {
  Mesh out;
  for (const Mesh& m : parts) {
    const int base = int(out.vertices.size());
    out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const Face& f : m.faces) out.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  return out;
}

std::vector<int> component_representatives(const Mesh& mesh) {
  const int n = int(mesh.vertices.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<char> used(n, 0);
  for (const Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) used[f[k]] = 1;
    for (int k = 1; k < 3; ++k) {
      const int a = find(f[0]), b = find(f[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> reps;
  for (int v = 0; v < n; ++v)
    if (used[v] && find(v) == v) reps.push_back(v);
  return reps;
}

}  // namespace ipack::geometry
