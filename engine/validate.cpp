#include "engine/validate.h"

#include "geometry/exact_intersect.h"
#include "geometry/mesh_check.h"
#include "geometry/transform.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <tuple>
#include <unordered_map>

namespace ipack::engine {

using geometry::Box3;
using geometry::Mesh;
using geometry::MeshQuery;
using geometry::PlacedMesh;
using geometry::Side;
using geometry::Vec3;

const char* violation_kind_name(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::kSurfaceIntersection: return "surface-intersection";
    case ViolationKind::kNested: return "nested";
    case ViolationKind::kContainerCrossing: return "container-crossing";
    case ViolationKind::kOutsideContainer: return "outside-container";
    case ViolationKind::kClearance: return "clearance";
    case ViolationKind::kBadRotation: return "bad-rotation";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Without a requested clearance, gaps are still measured between surfaces
// closer than this fraction of the median item size, to report min clearance.
constexpr double kScreenFraction = 0.02;
constexpr double kRotationTolerance = 1e-9;

// One vertex per connected component: a component that does not cross
// another surface is inside it or not as a whole, so one point decides.
std::vector<int> component_representatives(const Mesh& mesh) {
  const int n = int(mesh.vertices.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<char> used(n, 0);
  for (const geometry::Face& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) used[f[k]] = 1;
    const int a = find(f[0]);
    for (int k = 1; k < 3; ++k) {
      const int b = find(f[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> reps;
  for (int v = 0; v < n; ++v)
    if (used[v] && find(v) == v) reps.push_back(v);
  return reps;
}

struct MeshInfo {
  std::vector<int> reps;
  double volume = 0.0;
};

struct PairResult {
  int a = -1, b = -1;
  bool boxes_touch = false;
  bool intersect = false;
  bool nested = false;
  bool check_a_in_b = false;  ///< a representative of a lies in b's box
  bool check_b_in_a = false;
  double distance = kInf;
  double penetration = 0.0;
};

struct ContainerResult {
  bool crossing = false;
  bool outside = false;
  double distance = kInf;
  double penetration = 0.0;
};

bool box_contains(const Box3& b, const Vec3& p) {
  return (p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all();
}

// Deepest vertex of `x` inside `y`: the distance to y's surface is how far the
// overlap reaches at least.
double depth_inside(const PlacedMesh& x, const PlacedMesh& y, const MeshQuery& qy) {
  double depth = 0.0;
  for (const Vec3& p : x.points)
    if (box_contains(y.box, p) && qy.side(p) == Side::kInside) depth = std::max(depth, qy.distance(p));
  return depth;
}

// Deepest vertex of `x` outside the container.
double depth_outside(const PlacedMesh& x, const MeshQuery& container) {
  double depth = 0.0;
  for (const Vec3& p : x.points)
    if (container.side(p) == Side::kOutside) depth = std::max(depth, container.distance(p));
  return depth;
}

double rotation_defect(const geometry::Mat3& r) {
  if (!r.allFinite()) return kInf;
  return std::max((r * r.transpose() - geometry::Mat3::Identity()).cwiseAbs().maxCoeff(),
                  std::abs(r.determinant() - 1.0));
}

// Sort and sweep along x over boxes grown by `margin`: candidate pairs whose
// boxes come within `margin` of each other, i < j.
std::vector<std::pair<int, int>> close_pairs(const std::vector<PlacedMesh>& placed, double margin) {
  const int n = int(placed.size());
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return placed[a].box.lo.x() < placed[b].box.lo.x(); });
  std::vector<std::pair<int, int>> pairs;
  for (int s = 0; s < n; ++s) {
    const Box3& bi = placed[order[s]].box;
    if (bi.empty()) continue;
    for (int t = s + 1; t < n; ++t) {
      const Box3& bj = placed[order[t]].box;
      if (bj.lo.x() > bi.hi.x() + margin) break;
      if (!bj.empty() && bi.overlaps(bj, margin))
        pairs.emplace_back(std::min(order[s], order[t]), std::max(order[s], order[t]));
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

ValidationReport run_validation(const Mesh& container, const std::vector<ValidateItem>& items,
                                const ValidateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ValidationReport report;
  const int n = int(items.size());
  const double clearance = std::max(0.0, options.clearance);

  std::unordered_map<const Mesh*, MeshInfo> infos;
  for (const ValidateItem& it : items) {
    auto [pos, inserted] = infos.try_emplace(it.mesh);
    if (inserted) {
      pos->second.reps = component_representatives(*it.mesh);
      pos->second.volume = geometry::signed_volume(*it.mesh);
    }
  }
  report.container_volume = geometry::signed_volume(container);
  for (const ValidateItem& it : items) report.packed_volume += it.volume > 0.0 ? it.volume : infos.at(it.mesh).volume;
  report.coverage = report.container_volume > 0.0 ? report.packed_volume / report.container_volume : 0.0;

  for (int i = 0; i < n; ++i) {
    const double defect = rotation_defect(items[i].pose.rotation);
    if (!(defect <= kRotationTolerance)) report.violations.push_back({ViolationKind::kBadRotation, i, -1, defect});
  }

  // World points once per item, exactly R·v + t in double as the layout defines.
  std::vector<PlacedMesh> placed(n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i)
      placed[i] = geometry::make_placed_mesh(*items[i].mesh, geometry::transformed_vertices(*items[i].mesh, items[i].pose));
  });
  const PlacedMesh container_placed = geometry::make_placed_mesh(container, container.vertices);
  const MeshQuery container_query(container_placed);

  std::vector<double> diagonals;
  for (const PlacedMesh& p : placed)
    if (!p.box.empty()) diagonals.push_back(p.box.size().norm());
  double screen = 0.0;
  if (!diagonals.empty()) {
    std::nth_element(diagonals.begin(), diagonals.begin() + diagonals.size() / 2, diagonals.end());
    screen = kScreenFraction * diagonals[diagonals.size() / 2];
  }
  const double margin = clearance > 0.0 ? clearance : screen;

  // Item pairs: exact surface test where boxes touch, gaps where they are close.
  const std::vector<std::pair<int, int>> candidates = close_pairs(placed, margin);
  std::vector<PairResult> pairs(candidates.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      PairResult& pr = pairs[k];
      pr.a = candidates[k].first;
      pr.b = candidates[k].second;
      const PlacedMesh &pa = placed[pr.a], &pb = placed[pr.b];
      pr.boxes_touch = pa.box.overlaps(pb.box);
      if (pr.boxes_touch) pr.intersect = geometry::surfaces_intersect(pa, pb);
      if (pr.intersect) continue;
      if (pr.boxes_touch) {
        for (int v : infos.at(items[pr.a].mesh).reps) pr.check_a_in_b |= box_contains(pb.box, pa.points[v]);
        for (int v : infos.at(items[pr.b].mesh).reps) pr.check_b_in_a |= box_contains(pa.box, pb.points[v]);
      }
      pr.distance = geometry::surface_distance(pa, pb, margin);
    }
  });

  // Each item against the container wall.
  std::vector<ContainerResult> walls(n);
  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i) {
      ContainerResult& w = walls[i];
      const PlacedMesh& p = placed[i];
      if (p.box.empty()) continue;
      if (!p.box.overlaps(container_placed.box)) {
        w.outside = true;
        continue;
      }
      w.crossing = container_query.intersects(p);
      if (w.crossing) continue;
      for (int v : infos.at(items[i].mesh).reps)
        if (container_query.side(p.points[v]) != Side::kInside) w.outside = true;
      if (!w.outside) w.distance = container_query.surface_distance(p, margin);
    }
  });

  // Exact side queries only where a decision or a depth estimate needs them.
  std::vector<char> need_query(n, 0);
  for (const PairResult& pr : pairs) {
    if (pr.intersect || pr.check_a_in_b) need_query[pr.b] = 1;
    if (pr.intersect || pr.check_b_in_a) need_query[pr.a] = 1;
  }
  std::vector<int> queried;
  for (int i = 0; i < n; ++i)
    if (need_query[i]) queried.push_back(i);
  std::vector<std::unique_ptr<MeshQuery>> queries(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queried.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) queries[queried[k]] = std::make_unique<MeshQuery>(placed[queried[k]]);
  });

  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      PairResult& pr = pairs[k];
      const PlacedMesh &pa = placed[pr.a], &pb = placed[pr.b];
      if (!pr.intersect) {
        // No surface contact: a component is inside the other solid as a whole or not at all.
        if (pr.check_a_in_b)
          for (int v : infos.at(items[pr.a].mesh).reps)
            if (box_contains(pb.box, pa.points[v]) && queries[pr.b]->side(pa.points[v]) != Side::kOutside)
              pr.nested = true;
        if (pr.check_b_in_a)
          for (int v : infos.at(items[pr.b].mesh).reps)
            if (box_contains(pa.box, pb.points[v]) && queries[pr.a]->side(pb.points[v]) != Side::kOutside)
              pr.nested = true;
      }
      if (pr.intersect || pr.nested) {
        double depth = 0.0;
        if (queries[pr.b]) depth = std::max(depth, depth_inside(pa, pb, *queries[pr.b]));
        if (queries[pr.a]) depth = std::max(depth, depth_inside(pb, pa, *queries[pr.a]));
        pr.penetration = depth;
      }
    }
  });

  tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i < r.end(); ++i)
      if (walls[i].crossing || walls[i].outside) walls[i].penetration = depth_outside(placed[i], container_query);
  });

  double min_gap = kInf;
  for (const PairResult& pr : pairs) {
    if (pr.intersect)
      report.violations.push_back({ViolationKind::kSurfaceIntersection, pr.a, pr.b, pr.penetration});
    else if (pr.nested)
      report.violations.push_back({ViolationKind::kNested, pr.a, pr.b, pr.penetration});
    else {
      min_gap = std::min(min_gap, pr.distance);
      if (clearance > 0.0 && pr.distance < clearance)
        report.violations.push_back({ViolationKind::kClearance, pr.a, pr.b, clearance - pr.distance});
    }
  }
  for (int i = 0; i < n; ++i) {
    const ContainerResult& w = walls[i];
    if (w.crossing)
      report.violations.push_back({ViolationKind::kContainerCrossing, i, -1, w.penetration});
    else if (w.outside)
      report.violations.push_back({ViolationKind::kOutsideContainer, i, -1, w.penetration});
    else {
      min_gap = std::min(min_gap, w.distance);
      if (clearance > 0.0 && w.distance < clearance)
        report.violations.push_back({ViolationKind::kClearance, i, -1, clearance - w.distance});
    }
  }
  std::sort(report.violations.begin(), report.violations.end(), [](const Violation& x, const Violation& y) {
    return std::make_tuple(int(x.kind), x.item_a, x.item_b) < std::make_tuple(int(y.kind), y.item_a, y.item_b);
  });
  report.min_clearance = min_gap;
  report.certified = report.violations.empty();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace

ValidationReport validate_items(const Mesh& container, const std::vector<ValidateItem>& items,
                                const ValidateOptions& options) {
  if (options.threads > 0) {
    tbb::task_arena arena(options.threads);
    return arena.execute([&] { return run_validation(container, items, options); });
  }
  return run_validation(container, items, options);
}

namespace {

Result<ValidationReport> load_and_validate(const std::string& layout_path, const ValidateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Result<Layout> layout = read_layout(layout_path);
  if (!layout) return layout.error();

  auto load = [&](const std::string& relative, const std::string& field) -> Result<Mesh> {
    Result<Mesh> mesh = geometry::load_checked_mesh(resolve_relative(layout_path, relative));
    if (!mesh) return make_error(mesh.error().kind, layout_path + ": " + field + ": " + mesh.error().message);
    return mesh;
  };
  Result<Mesh> container = load(layout->container_mesh, "container.mesh");
  if (!container) return container.error();

  // Many items share a mesh: each file is read and checked once.
  std::map<std::string, std::unique_ptr<Mesh>> meshes;
  std::map<std::string, double> volumes;
  std::vector<ValidateItem> items;
  items.reserve(layout->items.size());
  for (std::size_t i = 0; i < layout->items.size(); ++i) {
    const LayoutItem& it = layout->items[i];
    const std::string key = resolve_relative(layout_path, it.mesh);
    auto pos = meshes.find(key);
    if (pos == meshes.end()) {
      Result<Mesh> mesh = load(it.mesh, "items[" + std::to_string(i) + "].mesh");
      if (!mesh) return mesh.error();
      volumes[key] = geometry::signed_volume(*mesh);
      pos = meshes.emplace(key, std::make_unique<Mesh>(std::move(mesh).value())).first;
    }
    items.push_back({pos->second.get(), it.pose, volumes[key]});
  }
  ValidationReport report = validate_items(*container, items, options);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace

Result<ValidationReport> validate_layout_file(const std::string& layout_path, const ValidateOptions& options) {
  // The mesh checks while loading run parallel loops too (CGAL's
  // self-intersection test): the thread bound covers them as well.
  if (options.threads <= 0) return load_and_validate(layout_path, options);
  tbb::task_arena arena(options.threads);
  return arena.execute([&] { return load_and_validate(layout_path, options); });
}

}  // namespace ipack::engine
