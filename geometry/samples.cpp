#include "geometry/samples.h"

#include "geometry/random.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace ipack::geometry {
namespace {

// Segments per length so consecutive samples are at most `spacing` apart;
// capped so a tiny spacing cannot exhaust memory on one face.
int divisions(double length, double spacing) {
  constexpr int kMaxDivisions = 4096;
  if (!(spacing > 0.0) || !std::isfinite(spacing) || !(length > spacing)) return 1;
  return int(std::min<double>(kMaxDivisions, std::ceil(length / spacing)));
}

}  // namespace

std::vector<Vec3> surface_samples(const Mesh& mesh, double spacing) {
  std::vector<Vec3> out = mesh.vertices;
  const auto& v = mesh.vertices;

  // Each edge once, in sorted order (deterministic, shared by both faces).
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.faces.size());
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) {
    const int n = divisions((v[b] - v[a]).norm(), spacing);
    for (int i = 1; i < n; ++i) out.push_back(v[a] + (double(i) / n) * (v[b] - v[a]));
  }

  // Interior points of a barycentric grid fine enough that every sub-triangle
  // has edges <= spacing; the face's own edges are covered by the edge samples.
  for (const Face& f : mesh.faces) {
    const Vec3 &a = v[f[0]], &b = v[f[1]], &c = v[f[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = divisions(longest, spacing);
    for (int i = 1; i < n; ++i)
      for (int j = 1; i + j < n; ++j) {
        const int k = n - i - j;
        out.push_back((double(i) * a + double(j) * b + double(k) * c) / double(n));
      }
  }
  return out;
}

std::vector<Vec3> random_surface_points(const Mesh& mesh, int count, std::uint64_t seed) {
  std::vector<Vec3> out;
  if (count <= 0 || mesh.faces.empty()) return out;
  const auto& v = mesh.vertices;
  std::vector<double> cumulative(mesh.faces.size());
  double total = 0.0;
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const Face& f = mesh.faces[i];
    total += 0.5 * (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).norm();
    cumulative[i] = total;
  }
  if (!(total > 0.0)) return out;
  Rng rng(seed);
  auto unit = [&] { return uniform01(rng); };
  out.reserve(count);
  for (int s = 0; s < count; ++s) {
    const double target = unit() * total;
    const size_t i = std::min<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), target) - cumulative.begin(),
                                      cumulative.size() - 1);
    const Face& f = mesh.faces[i];
    // Uniform in the triangle (Osada et al.): sqrt of the first variate.
    const double r1 = std::sqrt(unit()), r2 = unit();
    out.push_back((1.0 - r1) * v[f[0]] + r1 * (1.0 - r2) * v[f[1]] + r1 * r2 * v[f[2]]);
  }
  return out;
}

}  // namespace ipack::geometry
