#include "engine/continuous/initial_placement.h"

#include "engine/continuous/orientation_choice.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "geometry/random.h"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>

namespace ipack::engine {

namespace {

// At most this many diagram points in all: the assignment costs points × sites
// per weight update, and 20k points already resolve each cell to 1 % or so.
constexpr int kMaxDiagramPoints = 20000;
// r of the scene-chosen selection (select_for_growth), on convex hull
// volumes: the paper's 0.3, which it counts on volumes.
constexpr double kSceneCoverage = 0.3;
// Convex shapes (solidity ≥ kConvexSolidity) in a scene whose candidates hold
// at most kSparseScene of the container select more: growth brings nearly all
// of r = 0.3 to full size there (polyhedra: 41-43 of 44 in < 30 s) and r = 0.4
// gained 3 objects (median of 3 seeds); fig12 (0.96 of its box) lost 10 cubes
// on seed 3 with 0.4, so dense scenes keep 0.3.
constexpr double kConvexSceneCoverage = 0.4;
constexpr double kConvexSolidity = 0.95;
constexpr double kSparseScene = 0.6;
// Solidity classes of the solid-first order (PlacementParams::solid_first):
// solidities within this of each other are one class.
constexpr double kSolidityTolerance = 0.02;
constexpr int kWeightIterations = 12;
constexpr int kMaxShrinkSteps = 8;
// Finest grid tried for the start sites (cells along the longest side).
constexpr int kMaxGridCells = 200;

// Power cell of every point: argmin_j |x − p_j|² − w_j.
void assign_cells(const std::vector<Vec3>& points, const std::vector<Vec3>& sites, const std::vector<double>& weights,
                  std::vector<int>& cell) {
  cell.resize(points.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 512), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      int best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (size_t j = 0; j < sites.size(); ++j) {
        const double d = (points[i] - sites[j]).squaredNorm() - weights[j];
        if (d < best_d) best_d = d, best = int(j);
      }
      cell[i] = best;
    }
  });
}

double worst_relative_error(const std::vector<int>& counts, const std::vector<double>& capacities) {
  double worst = 0.0;
  for (size_t j = 0; j < counts.size(); ++j) worst = std::max(worst, std::abs(counts[j] - capacities[j]) / capacities[j]);
  return worst;
}

// Growth turns an object by little per step, so where it starts decides
// which local optimum it keeps: the random start turn or one of the shape's
// symmetry-aware orientations (orientation_choice.h), whichever fits its
// power cell largest (the random turn on ties).
Mat3 start_orientation(const Problem& problem, const ObjectState& object, const std::vector<Vec3>& cell,
                       geometry::Rng& rng) {
  if (cell.empty()) return object.pose.rotation;
  std::vector<Mat3> candidates = {object.pose.rotation};
  // No random turns among them: no draw, so the other objects' start turns stay as they were.
  const std::vector<Mat3> turns = orientation_candidates(problem, problem.shapes[object.shape], 0, rng);
  candidates.insert(candidates.end(), turns.begin(), turns.end());
  return best_cell_orientation(problem.shapes[object.shape], cell, object.pose.position, candidates);
}

}  // namespace

std::vector<int> solidity_classes(const Problem& problem) {
  std::vector<int> by_solidity(problem.shapes.size());
  std::iota(by_solidity.begin(), by_solidity.end(), 0);
  auto solid = [&](int shape) { return solidity(problem.shapes[shape]); };
  std::stable_sort(by_solidity.begin(), by_solidity.end(), [&](int a, int b) { return solid(a) > solid(b); });
  // A gap wider than the tolerance between neighbours in that order starts
  // the next class. Rounding to a grid instead would split two equal shapes
  // whose solidities straddle a grid line (e.g. 0.9749 and 0.9751 at 0.05).
  std::vector<int> rank(problem.shapes.size(), 0);
  for (size_t k = 1; k < by_solidity.size(); ++k) {
    const bool gap = solid(by_solidity[k - 1]) - solid(by_solidity[k]) > kSolidityTolerance;
    rank[by_solidity[k]] = rank[by_solidity[k - 1]] + (gap ? 1 : 0);
  }
  return rank;
}

Mat3 random_rotation(geometry::Rng& rng, double max_angle) {
  // One draw per statement: the order of a constructor's arguments is unspecified.
  double g[4];
  if (max_angle >= M_PI) {
    for (double& x : g) x = geometry::standard_normal(rng);
    Eigen::Quaterniond q(g[0], g[1], g[2], g[3]);
    q.normalize();
    return q.toRotationMatrix();
  }
  for (int k = 0; k < 3; ++k) g[k] = geometry::standard_normal(rng);
  const Vec3 axis = Vec3(g[0], g[1], g[2]).normalized();
  const double angle = geometry::uniform(rng, 0.0, max_angle);
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

std::vector<Vec3> grid_sites(const Problem& problem, int count, geometry::Rng& rng) {
  const geometry::Box3& box = problem.container_box;
  const Vec3 size = box.size();
  const double longest = size.maxCoeff();
  std::vector<Vec3> nodes;
  // k cells along the box's longest side, as many of about the same size
  // along the others, each axis split evenly: a box container of k³ equal
  // objects gets exactly its k×k×k lattice. k grows until enough cell
  // centres lie inside the container.
  for (int k = 1; k <= kMaxGridCells && static_cast<int>(nodes.size()) < count; ++k) {
    nodes.clear();
    int m[3];
    Vec3 step;
    for (int a = 0; a < 3; ++a) {
      m[a] = std::max(1, static_cast<int>(std::lround(size[a] / longest * k)));
      step[a] = size[a] / m[a];
    }
    for (int i = 0; i < m[0]; ++i)
      for (int j = 0; j < m[1]; ++j)
        for (int l = 0; l < m[2]; ++l) {
          const Vec3 x = box.lo + Vec3((i + 0.5) * step.x(), (j + 0.5) * step.y(), (l + 0.5) * step.z());
          if (problem.container_query->side(x) == geometry::Side::kInside) nodes.push_back(x);
        }
  }
  if (static_cast<int>(nodes.size()) > count) {  // more centres than objects: a random subset
    geometry::shuffle(nodes.begin(), nodes.end(), rng);
    nodes.resize(count);
  }
  return nodes;
}

std::vector<Vec3> interior_samples(const Problem& problem, int count, std::uint64_t seed) {
  geometry::Rng rng(seed);
  const geometry::Box3& box = problem.container_box;
  std::vector<Vec3> points;
  points.reserve(count);
  // Candidates in batches, side tests in parallel; a container filling 1 % of
  // its box would need ~100 batches: bounded so a degenerate one cannot hang.
  for (int batch = 0; batch < 400 && int(points.size()) < count; ++batch) {
    std::vector<Vec3> candidates(std::max(1024, count));
    for (Vec3& c : candidates) {
      const double x = geometry::uniform(rng, box.lo.x(), box.hi.x());
      const double y = geometry::uniform(rng, box.lo.y(), box.hi.y());
      c = Vec3(x, y, geometry::uniform(rng, box.lo.z(), box.hi.z()));
    }
    std::vector<char> inside(candidates.size());
    tbb::parallel_for(size_t(0), candidates.size(), [&](size_t i) {
      inside[i] = problem.container_query->side(candidates[i]) == geometry::Side::kInside;
    });
    for (size_t i = 0; i < candidates.size() && int(points.size()) < count; ++i)
      if (inside[i]) points.push_back(candidates[i]);
  }
  return points;
}

std::vector<Vec3> capacity_power_diagram(const std::vector<Vec3>& points, const std::vector<double>& capacities,
                                         std::vector<Vec3> sites, const PlacementParams& params,
                                         std::vector<int>* assignment, double* worst_error,
                                         const Observer* observer) {
  const size_t m = sites.size();
  std::vector<double> weights(m, 0.0);
  std::vector<int> cell;
  std::vector<int> counts(m);
  // Weights are squared lengths: step them in units of a typical cell's size.
  geometry::Box3 box;
  for (const Vec3& p : points) box.extend(p);
  const double cell_length = std::cbrt(box.size().prod() / double(m));
  const double step = 0.5 * cell_length * cell_length;

  auto count_cells = [&] {
    assign_cells(points, sites, weights, cell);
    std::fill(counts.begin(), counts.end(), 0);
    for (int c : cell) ++counts[c];
  };
  for (int round = 0; round < params.lloyd_rounds && !(observer && observer->interrupted()); ++round) {
    // Capacity: raise the weight of cells that hold too few points.
    for (int it = 0; it < kWeightIterations; ++it) {
      count_cells();
      if (worst_relative_error(counts, capacities) <= params.capacity_tolerance) break;
      for (size_t j = 0; j < m; ++j) weights[j] += step * (capacities[j] - counts[j]) / capacities[j];
    }
    // Centroidal: move every site to the centroid of its cell.
    std::vector<Vec3> sum(m, Vec3::Zero());
    for (size_t i = 0; i < points.size(); ++i) sum[cell[i]] += points[i];
    for (size_t j = 0; j < m; ++j)
      if (counts[j] > 0) sites[j] = sum[j] / counts[j];
  }
  count_cells();
  if (worst_error) *worst_error = worst_relative_error(counts, capacities);
  if (assignment) *assignment = cell;
  return sites;
}

std::vector<int> select_for_growth(const Problem& problem, const Params& params, geometry::Rng& rng,
                                   PlacementStats* stats) {
  std::vector<int> order(problem.candidates.size());
  std::iota(order.begin(), order.end(), 0);
  geometry::shuffle(order.begin(), order.end(), rng);
  if (params.placement.solid_first) {
    const std::vector<int> rank = solidity_classes(problem);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return rank[problem.candidates[a]] < rank[problem.candidates[b]];
    });
  }
  const bool hull = params.placement.initial_coverage <= 0.0;
  double candidate_volume = 0.0;
  bool convex = true;
  for (int shape : problem.candidates) {
    candidate_volume += problem.shapes[shape].volume;
    convex = convex && solidity(problem.shapes[shape]) >= kConvexSolidity;
  }
  const bool sparse_convex = convex && candidate_volume <= kSparseScene * problem.container_volume;
  const double r = !hull ? params.placement.initial_coverage : sparse_convex ? kConvexSceneCoverage : kSceneCoverage;
  const double budget = r * problem.container_volume;
  double measure = 0.0;
  std::vector<int> selected;
  for (int candidate : order) {
    const Shape& shape = problem.shapes[problem.candidates[candidate]];
    const double v = hull ? shape.hull_volume : shape.volume;
    if (measure + v <= budget) selected.push_back(candidate), measure += v;
  }
  if (selected.empty() && !order.empty()) selected.push_back(order.front());  // r too small for even one object
  if (stats) stats->coverage_target = r, stats->hull_measure = hull, stats->sparse_convex = hull && sparse_convex;
  return selected;
}

State initial_placement(const Problem& problem, const Params& params, Observer& observer, PlacementStats* stats) {
  geometry::Rng rng(params.seed);
  State state;
  if (observer.should_stop()) {
    for (int c = 0; c < static_cast<int>(problem.candidates.size()); ++c) state.unplaced.push_back(c);
    return state;
  }

  const std::vector<int> selected = select_for_growth(problem, params, rng, stats);
  std::vector<char> chosen(problem.candidates.size(), 0);
  for (int c : selected) chosen[c] = 1;
  for (int c = 0; c < static_cast<int>(problem.candidates.size()); ++c)
    if (!chosen[c]) state.unplaced.push_back(c);
  if (selected.empty()) return state;
  double selected_volume = 0.0;
  for (int c : selected) selected_volume += problem.shapes[problem.candidates[c]].volume;

  // Power diagram over interior samples, capacities ∝ object volume.
  const int point_count =
      std::min(kMaxDiagramPoints, std::max(64, params.placement.samples_per_object * int(selected.size())));
  const std::vector<Vec3> points = interior_samples(problem, point_count, params.seed ^ 0x9e3779b97f4a7c15ull);
  std::vector<double> capacities;
  for (int c : selected) capacities.push_back(problem.shapes[problem.candidates[c]].volume / selected_volume * points.size());
  std::vector<Vec3> sites;
  if (params.placement.grid_start) sites = grid_sites(problem, static_cast<int>(selected.size()), rng);
  if (sites.size() != selected.size()) {
    sites.clear();
    std::vector<size_t> pick(points.size());
    std::iota(pick.begin(), pick.end(), 0);
    geometry::shuffle(pick.begin(), pick.end(), rng);
    for (size_t j = 0; j < selected.size(); ++j) sites.push_back(points[pick[j % pick.size()]]);
  }
  std::vector<int> assignment;
  double worst_error = 0.0;
  sites = capacity_power_diagram(points, capacities, std::move(sites), params.placement, &assignment, &worst_error,
                                 &observer);

  // A non-convex container's cell centroid may lie outside: snap it to the
  // nearest sample of the same cell (samples are inside by construction).
  for (size_t j = 0; j < sites.size(); ++j) {
    if (problem.container_query->side(sites[j]) == geometry::Side::kInside) continue;
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < points.size(); ++i)
      if (assignment[i] == int(j) && (points[i] - sites[j]).squaredNorm() < best)
        best = (points[i] - sites[j]).squaredNorm(), sites[j] = points[i];
  }

  std::vector<std::vector<Vec3>> cells(sites.size());  // each object's share of the diagram's points
  for (size_t i = 0; i < points.size(); ++i) cells[assignment[i]].push_back(points[i]);
  int shrunk = 0;
  for (size_t j = 0; j < selected.size(); ++j) {
    ObjectState object;
    object.candidate = selected[j];
    object.shape = problem.candidates[selected[j]];
    object.pose.scale = params.placement.initial_scale;
    object.pose.rotation = random_turn(problem.shapes[object.shape].rotation, rng, params.placement.initial_rotation);
    if (params.placement.orient_start) object.pose.rotation = start_orientation(problem, object, cells[j], rng);
    object.pose.position = sites[j];
    state.objects.push_back(object);
    // Cells ignore shape: shrink until the start pose touches nothing.
    int steps = 0;
    while (!pose_is_free(problem, state.objects.back(), state.objects, state.objects.size() - 1) &&
           steps < kMaxShrinkSteps) {
      state.objects.back().pose.scale *= 0.5;
      ++steps;
    }
    if (steps == kMaxShrinkSteps) {
      state.unplaced.push_back(state.objects.back().candidate);
      state.objects.pop_back();
    }
    shrunk += steps > 0;
  }
  std::sort(state.unplaced.begin(), state.unplaced.end());
  if (stats) {
    stats->selected = static_cast<int>(selected.size());
    stats->interior_samples = static_cast<int>(points.size());
    stats->worst_capacity_error = worst_error;
    stats->shrunk = shrunk;
  }
  const Progress progress = progress_of(problem, state, "initial placement", 0.0, 0, observer);
  observer.progress(progress);
  return state;
}

}  // namespace ipack::engine
