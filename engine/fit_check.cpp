#include "engine/fit_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace ipack::engine {

namespace {

using geometry::Vec3;

constexpr std::size_t kExactDiameterVertices = 4000;  // O(n^2) pairs: 8e6 distances at most

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Largest distance between two vertices, projected by `keep` (ones, or 1 1 0
// for the xy plane); the box's diagonal for large meshes (an upper bound).
double diameter(const geometry::Mesh& mesh, const Vec3& keep) {
  if (mesh.vertices.size() > kExactDiameterVertices) return bounding_box(mesh).size().cwiseProduct(keep).norm();
  double d2 = 0.0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (std::size_t j = i + 1; j < mesh.vertices.size(); ++j)
      d2 = std::max(d2, (mesh.vertices[i] - mesh.vertices[j]).cwiseProduct(keep).squaredNorm());
  return std::sqrt(d2);
}

// Extent of the mesh along `direction` (unit): a lower bound of its diameter.
double extent_along(const geometry::Mesh& mesh, const Vec3& direction) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Vec3& v : mesh.vertices) {
    const double t = v.dot(direction);
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  return hi - lo;
}

// The longest extent over the 13 directions of the axes, face and space
// diagonals (restricted to the xy plane when `horizontal`): however the
// shape turns, two of its points stay this far apart.
double longest_extent(const geometry::Mesh& mesh, bool horizontal) {
  double best = 0.0;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = horizontal ? 0 : -1; z <= (horizontal ? 0 : 1); ++z) {
        const Vec3 d(x, y, z);
        if (d.squaredNorm() == 0.0) continue;
        best = std::max(best, extent_along(mesh, d.normalized()));
      }
  return best;
}

const char* axis_name(int k) { return k == 0 ? "x" : k == 1 ? "y" : "z"; }

}  // namespace

Vec3 deepest_point(const geometry::MeshQuery& q, const geometry::Box3& box, double* depth) {
  Vec3 best = box.center();
  double best_d = -1.0;
  auto scan = [&](const Vec3& lo, const Vec3& step, int n) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          const Vec3 p = lo + Vec3((i + 0.5) * step.x(), (j + 0.5) * step.y(), (k + 0.5) * step.z());
          if (q.side(p) != geometry::Side::kInside) continue;
          const double d = q.distance(p);
          if (d > best_d) best_d = d, best = p;
        }
  };
  const int n = 16;
  Vec3 step = box.size() / n;
  scan(box.lo, step, n);
  for (int round = 0; round < 4 && best_d > 0.0; ++round) {
    const Vec3 centre = best;
    step *= 0.4;
    scan(centre - step * 3.5, step, 7);
  }
  *depth = best_d;
  return best;
}

ContainerReach container_reach(const geometry::Mesh& container, const geometry::MeshQuery* query, double volume) {
  ContainerReach reach;
  const geometry::Box3 box = bounding_box(container);
  reach.volume = volume;
  reach.size = box.size();
  reach.diameter = diameter(container, Vec3::Ones());
  reach.horizontal_diameter = diameter(container, Vec3(1, 1, 0));
  if (query) {
    double depth = 0.0;
    reach.deepest = deepest_point(*query, box, &depth);
    reach.depth = std::max(0.0, depth);
  }
  return reach;
}

std::optional<Misfit> cannot_fit(const geometry::Mesh& shape, double volume, double radius, RotationMode mode,
                                 const ContainerReach& reach, double wall_clearance) {
  const double gap = 2.0 * std::max(0.0, wall_clearance);  // the wall's gap on both sides of any extent
  Misfit misfit;
  misfit.max_scale = std::numeric_limits<double>::infinity();
  std::vector<std::string> reasons;
  // Each test: `have` must not exceed `room`; a scale below room / have passes it.
  auto test = [&](double have, double room, const std::string& why) {
    if (have <= 0.0) return;
    misfit.max_scale = std::min(misfit.max_scale, std::max(0.0, room) / have);
    if (have > room) reasons.push_back(why);
  };
  test(std::cbrt(volume), std::cbrt(reach.volume),
       "its volume " + number(volume) + " exceeds the container's " + number(reach.volume));
  const double length = longest_extent(shape, false);
  test(length, reach.diameter - gap,
       "it is " + number(length) + " long and no two points of the container are more than " +
           number(reach.diameter) + " apart" + (gap > 0 ? " (less the wall clearance)" : ""));
  const Vec3 size = bounding_box(shape).size();
  if (mode == RotationMode::kZ) {
    test(size.z(), reach.size.z() - gap,
         "it is " + number(size.z()) + " tall and the container " + number(reach.size.z()) +
             " (rot=z keeps it upright)");
    const double across = longest_extent(shape, true);
    test(across, reach.horizontal_diameter - gap,
         "it is " + number(across) + " across in the xy plane and the container at most " +
             number(reach.horizontal_diameter) + " (rot=z turns it about z only)");
  }
  if (mode == RotationMode::kNone)
    for (int k = 0; k < 3; ++k)
      test(size[k], reach.size[k] - gap,
           "it is " + number(size[k]) + " along " + axis_name(k) + " and the container " + number(reach.size[k]) +
               " (rot=none: it cannot turn)");
  if (reasons.empty()) return std::nullopt;
  for (const std::string& r : reasons) misfit.reason += (misfit.reason.empty() ? "" : "; ") + r;
  // Any orientation of the shape scaled about its pivot fits in a ball of
  // radius scale * radius around the deepest point.
  if (reach.depth > std::max(0.0, wall_clearance) && radius > 0.0)
    misfit.fit_scale = std::min(misfit.max_scale, (reach.depth - std::max(0.0, wall_clearance)) / radius);
  return misfit;
}

}  // namespace ipack::engine
