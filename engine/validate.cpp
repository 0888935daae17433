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
    case ViolationKind::kContainerInside: return "container-inside-item";
    case ViolationKind::kClearance: return "clearance";
    case ViolationKind::kBadRotation: return "bad-rotation";
    case ViolationKind::kRotationMode: return "rotation-mode";
  }
  return "unknown";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// pack keeps restricted rotations exact; a layout from elsewhere may round.
constexpr double kRotationModeTolerance = 1e-9;
// Without a requested clearance, gaps are still measured between surfaces
// closer than this fraction of the median item size, to report min clearance.
constexpr double kScreenFraction = 0.02;
// A triangle-triangle distance computed in double is off by a few units in
// the last place of the coordinates; this many of them bound it generously.
constexpr double kDistanceUlps = 64.0;

struct MeshInfo {
  std::shared_ptr<const std::vector<int>> components;
  double volume = 0.0;
};

struct PairResult {
  int a = -1, b = -1;
  bool intersect = false;
  bool nested = false;
  bool check_a_in_b = false;  ///< a representative of a lies in b's box
  bool check_b_in_a = false;
  double distance = kInf;
  double penetration = kNaN;
};

struct ContainerResult {
  bool crossing = false;
  bool outside = false;          ///< a component of the item is outside the container
  bool check_encloses = false;   ///< a shell representative of the container lies in the item's box
  bool encloses = false;         ///< a shell of the container lies inside the item
  double distance = kInf;
  double penetration = kNaN;
};

bool box_contains(const Box3& b, const Vec3& p) {
  return (p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all();
}

bool any_component_in_box(const PlacedMesh& x, const Box3& box) {
  for (int v : *x.components)
    if (box_contains(box, x.points[v])) return true;
  return false;
}

// Deepest vertex of `x` inside `y`: the distance to y's surface is how far the
// overlap reaches at least. NaN when no vertex of x is inside y.
double depth_inside(const PlacedMesh& x, const PlacedMesh& y, const MeshQuery& qy) {
  double depth = kNaN;
  for (const Vec3& p : x.points)
    if (box_contains(y.box, p) && qy.side(p) == Side::kInside) depth = std::fmax(depth, qy.distance(p));
  return depth;
}

// Deepest vertex of `x` outside the container (NaN when none is).
double depth_outside(const PlacedMesh& x, const MeshQuery& container) {
  double depth = kNaN;
  for (const Vec3& p : x.points)
    if (container.side(p) == Side::kOutside) depth = std::fmax(depth, container.distance(p));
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

// Gaps up to this distance are measured: the requested clearance, and at
// least a small fraction of the median item size (so that min clearance is
// reported without one, and the same whichever clearance is asked).
double measuring_distance(const std::vector<PlacedMesh>& placed, double clearance) {
  std::vector<double> diagonals;
  for (const PlacedMesh& p : placed)
    if (!p.box.empty()) diagonals.push_back(p.box.size().norm());
  double screen = 0.0;
  if (!diagonals.empty()) {
    std::nth_element(diagonals.begin(), diagonals.begin() + diagonals.size() / 2, diagonals.end());
    screen = kScreenFraction * diagonals[diagonals.size() / 2];
  }
  return std::max(clearance, screen);
}

// Rounding bound of a double-precision distance between points of magnitude
// up to the largest coordinate in the scene.
double distance_tolerance(const PlacedMesh& container, const std::vector<PlacedMesh>& placed) {
  double magnitude = 0.0;
  auto widen = [&](const Box3& b) {
    if (!b.empty()) magnitude = std::max({magnitude, b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff()});
  };
  widen(container.box);
  for (const PlacedMesh& p : placed) widen(p.box);
  return kDistanceUlps * std::numeric_limits<double>::epsilon() * magnitude;
}

// Exact surface test where boxes touch; gaps where they are within `margin`.
void test_pair(const PlacedMesh& pa, const PlacedMesh& pb, double margin, PairResult& pr) {
  const bool boxes_touch = pa.box.overlaps(pb.box);
  if (boxes_touch) pr.intersect = geometry::surfaces_intersect(pa, pb);
  if (pr.intersect) return;
  if (boxes_touch) {
    pr.check_a_in_b = any_component_in_box(pa, pb.box);
    pr.check_b_in_a = any_component_in_box(pb, pa.box);
  }
  pr.distance = geometry::surface_distance(pa, pb, margin);
}

// Exact tests of an item against the container wall: crossing, components
// outside, container shells that may lie inside it; the gap to the wall.
void test_wall(const PlacedMesh& p, const PlacedMesh& container, const MeshQuery& container_query, double margin,
               ContainerResult& w) {
  if (p.box.empty()) return;
  if (!p.box.overlaps(container.box)) {
    w.outside = true;
    return;
  }
  w.crossing = container_query.intersects(p);
  if (w.crossing) return;
  for (int v : *p.components)
    if (container_query.side(p.points[v]) != Side::kInside) w.outside = true;
  w.check_encloses = any_component_in_box(container, p.box);
  if (!w.outside) w.distance = container_query.surface_distance(p, margin);
}

template <class F>
void parallel_each(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k < r.end(); ++k) f(k);
  });
}

// Nesting decisions (surfaces apart) and depth estimates, with the item
// queries that need them built once.
void decide_with_queries(const std::vector<PlacedMesh>& placed, const PlacedMesh& container,
                         const MeshQuery& container_query, std::vector<PairResult>& pairs,
                         std::vector<ContainerResult>& walls) {
  const std::size_t n = placed.size();
  std::vector<char> need_query(n, 0);
  for (const PairResult& pr : pairs) {
    if (pr.intersect || pr.check_a_in_b) need_query[pr.b] = 1;
    if (pr.intersect || pr.check_b_in_a) need_query[pr.a] = 1;
  }
  for (std::size_t i = 0; i < n; ++i) need_query[i] |= walls[i].check_encloses;
  std::vector<std::size_t> queried;
  for (std::size_t i = 0; i < n; ++i)
    if (need_query[i]) queried.push_back(i);
  std::vector<std::unique_ptr<MeshQuery>> queries(n);
  parallel_each(queried.size(), [&](std::size_t k) { queries[queried[k]] = std::make_unique<MeshQuery>(placed[queried[k]]); });

  parallel_each(pairs.size(), [&](std::size_t k) {
    PairResult& pr = pairs[k];
    const PlacedMesh &pa = placed[pr.a], &pb = placed[pr.b];
    if (!pr.intersect)
      pr.nested = (pr.check_a_in_b && geometry::component_inside(pa, pb, *queries[pr.b])) ||
                  (pr.check_b_in_a && geometry::component_inside(pb, pa, *queries[pr.a]));
    if (pr.intersect || pr.nested) {
      if (queries[pr.b]) pr.penetration = std::fmax(pr.penetration, depth_inside(pa, pb, *queries[pr.b]));
      if (queries[pr.a]) pr.penetration = std::fmax(pr.penetration, depth_inside(pb, pa, *queries[pr.a]));
    }
  });
  parallel_each(n, [&](std::size_t i) {
    ContainerResult& w = walls[i];
    if (w.check_encloses && !w.crossing) {
      w.encloses = geometry::component_inside(container, placed[i], *queries[i]);
      if (w.encloses) w.penetration = depth_inside(container, placed[i], *queries[i]);
    }
    if (w.crossing || w.outside) w.penetration = depth_outside(placed[i], container_query);
  });
}

struct Gaps {
  double clearance, wall_clearance, tolerance, measured_up_to;
  double min_gap = kInf;
  // Records a measured gap; true when it falls short of `required` (the
  // rounding bound counts against it).
  bool short_of(double distance, double required) {
    if (distance <= measured_up_to) min_gap = std::min(min_gap, distance);
    return required > 0.0 && distance < required + tolerance;
  }
};

void collect_violations(const std::vector<PairResult>& pairs, const std::vector<ContainerResult>& walls, Gaps& gaps,
                        std::vector<Violation>& out) {
  for (const PairResult& pr : pairs) {
    if (pr.intersect)
      out.push_back({ViolationKind::kSurfaceIntersection, pr.a, pr.b, pr.penetration});
    else if (pr.nested)
      out.push_back({ViolationKind::kNested, pr.a, pr.b, pr.penetration});
    else if (gaps.short_of(pr.distance, gaps.clearance))
      out.push_back({ViolationKind::kClearance, pr.a, pr.b, gaps.clearance - pr.distance});
  }
  for (int i = 0; i < int(walls.size()); ++i) {
    const ContainerResult& w = walls[i];
    if (w.crossing) out.push_back({ViolationKind::kContainerCrossing, i, -1, w.penetration});
    if (!w.crossing && w.outside) out.push_back({ViolationKind::kOutsideContainer, i, -1, w.penetration});
    if (w.encloses) out.push_back({ViolationKind::kContainerInside, i, -1, w.penetration});
    if (!w.crossing && !w.outside && !w.encloses && gaps.short_of(w.distance, gaps.wall_clearance))
      out.push_back({ViolationKind::kClearance, i, -1, gaps.wall_clearance - w.distance});
  }
  std::sort(out.begin(), out.end(), [](const Violation& x, const Violation& y) {
    return std::make_tuple(int(x.kind), x.item_a, x.item_b) < std::make_tuple(int(y.kind), y.item_a, y.item_b);
  });
}

ValidationReport run_validation(const Mesh& container, const std::vector<ValidateItem>& items,
                                const ValidateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ValidationReport report;
  const int n = int(items.size());
  const double clearance = std::max(0.0, options.clearance);
  const double wall_clearance = options.wall_clearance >= 0.0 ? options.wall_clearance : clearance;

  std::unordered_map<const Mesh*, MeshInfo> infos;
  for (const ValidateItem& it : items) {
    auto [pos, inserted] = infos.try_emplace(it.mesh);
    if (inserted) {
      pos->second.components = std::make_shared<const std::vector<int>>(geometry::component_representatives(*it.mesh));
      pos->second.volume = geometry::signed_volume(*it.mesh);
    }
  }
  report.container_volume = geometry::signed_volume(container);
  for (const ValidateItem& it : items) report.packed_volume += it.volume > 0.0 ? it.volume : infos.at(it.mesh).volume;
  report.coverage = report.container_volume > 0.0 ? report.packed_volume / report.container_volume : 0.0;

  for (int i = 0; i < n; ++i) {
    const double defect = rotation_defect(items[i].pose.rotation);
    if (!(defect <= options.rotation_tolerance)) report.violations.push_back({ViolationKind::kBadRotation, i, -1, defect});
    const double mode_defect = rotation_mode_defect(items[i].pose.rotation, items[i].rotation_mode);
    if (options.check_rotation && !(mode_defect <= kRotationModeTolerance))
      report.violations.push_back({ViolationKind::kRotationMode, i, -1, mode_defect});
  }

  // World points once per item, exactly R·v + t in double as the layout defines.
  std::vector<PlacedMesh> placed(n);
  parallel_each(n, [&](std::size_t i) {
    const Mesh& mesh = *items[i].mesh;
    placed[i] = geometry::make_placed_mesh(mesh, geometry::transformed_vertices(mesh, items[i].pose),
                                           infos.at(&mesh).components);
  });
  const PlacedMesh container_placed = geometry::make_placed_mesh(container, container.vertices);
  const MeshQuery container_query(container_placed);
  Gaps gaps{clearance, wall_clearance, distance_tolerance(container_placed, placed),
            measuring_distance(placed, std::max(clearance, wall_clearance))};
  report.measured_up_to = gaps.measured_up_to;
  report.distance_tolerance = gaps.tolerance;
  // Gaps just above the clearance must be measured to be refused.
  const double margin = gaps.measured_up_to + gaps.tolerance;

  std::vector<std::pair<int, int>> candidates = close_pairs(placed, margin);
  const bool incremental = options.tested.size() == static_cast<std::size_t>(n);
  auto tested = [&](int i) { return !incremental || options.tested[i] != 0; };
  if (incremental)
    std::erase_if(candidates, [&](const std::pair<int, int>& ab) { return !tested(ab.first) && !tested(ab.second); });
  std::vector<PairResult> pairs(candidates.size());
  parallel_each(candidates.size(), [&](std::size_t k) {
    pairs[k].a = candidates[k].first;
    pairs[k].b = candidates[k].second;
    test_pair(placed[pairs[k].a], placed[pairs[k].b], margin, pairs[k]);
  });
  std::vector<ContainerResult> walls(n);
  parallel_each(n, [&](std::size_t i) {
    if (tested(static_cast<int>(i))) test_wall(placed[i], container_placed, container_query, margin, walls[i]);
  });
  decide_with_queries(placed, container_placed, container_query, pairs, walls);

  collect_violations(pairs, walls, gaps, report.violations);
  report.min_clearance = gaps.min_gap;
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

Result<ValidationReport> load_and_validate(const Layout& layout, const std::string& layout_path,
                                           const ValidateOptions& options) {
  const auto start = std::chrono::steady_clock::now();

  auto load = [&](const std::string& relative, const std::string& field) -> Result<Mesh> {
    Result<Mesh> mesh = geometry::load_checked_mesh(resolve_relative(layout_path, relative));
    if (!mesh) return make_error(mesh.error().kind, layout_path + ": " + field + ": " + mesh.error().message);
    return mesh;
  };
  Result<Mesh> container = load(layout.container_mesh, "container.mesh");
  if (!container) return container.error();

  // Many items share a mesh: each file is read and checked once.
  std::map<std::string, std::unique_ptr<Mesh>> meshes;
  std::map<std::string, double> volumes;
  std::vector<ValidateItem> items;
  items.reserve(layout.items.size());
  for (std::size_t i = 0; i < layout.items.size(); ++i) {
    const LayoutItem& it = layout.items[i];
    const std::string key = resolve_relative(layout_path, it.mesh);
    auto pos = meshes.find(key);
    if (pos == meshes.end()) {
      Result<Mesh> mesh = load(it.mesh, "items[" + std::to_string(i) + "].mesh");
      if (!mesh) return mesh.error();
      volumes[key] = geometry::signed_volume(*mesh);
      pos = meshes.emplace(key, std::make_unique<Mesh>(std::move(mesh).value())).first;
    }
    items.push_back({pos->second.get(), it.pose, volumes[key], it.rotation_mode});
  }
  ValidationReport report = validate_items(*container, items, options);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace

Result<ValidationReport> validate_layout_file(const std::string& layout_path, const ValidateOptions& options) {
  Result<Layout> layout = read_layout(layout_path);
  if (!layout) return layout.error();
  return validate_layout(*layout, layout_path, options);
}

Result<ValidationReport> validate_layout(const Layout& layout, const std::string& layout_path,
                                         const ValidateOptions& options) {
  // The mesh checks while loading run parallel loops too (CGAL's
  // self-intersection test): the thread bound covers them as well.
  if (options.threads <= 0) return load_and_validate(layout, layout_path, options);
  tbb::task_arena arena(options.threads);
  return arena.execute([&] { return load_and_validate(layout, layout_path, options); });
}

}  // namespace ipack::engine
