#include "engine/fill/probe_holes.h"

#include "engine/object_geometry.h"
#include "geometry/random.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>

namespace ipack::engine {
namespace {

// Uphill moves of a hole's centre: step sizes (times the probe spacing) and
// moves per step size.
constexpr double kClimbSteps[] = {0.5, 0.25, 0.125};
constexpr int kClimbMoves = 4;

class ProbeHoles final : public HoleSource {
 public:
  ProbeHoles(const Problem& problem, const PlacedScene& scene, const ProbeHoleParams& params)
      : problem_(problem), scene_(scene), cap_(params.max_radius) {
    const geometry::Box3& box = problem.container_box;
    const Vec3 size = box.size();
    spacing_ = params.spacing;
    while (size.x() / spacing_ * size.y() / spacing_ * size.z() / spacing_ > params.max_probes) spacing_ *= 1.25;
    for (int a = 0; a < 3; ++a) dims_[a] = std::max(1, static_cast<int>(std::ceil(size[a] / spacing_)));
    const long long cells = 1LL * dims_[0] * dims_[1] * dims_[2];
    points_.resize(cells);
    geometry::Rng rng(params.seed ^ 0x9e3779b97f4a7c15ull);
    for (long long c = 0; c < cells; ++c) {
      const long long i = c % dims_[0], j = (c / dims_[0]) % dims_[1], k = c / (1LL * dims_[0] * dims_[1]);
      const double u = geometry::uniform01(rng), v = geometry::uniform01(rng), w = geometry::uniform01(rng);
      points_[c] = box.lo + spacing_ * Vec3(double(i) + u, double(j) + v, double(k) + w);
    }
    radius_.assign(cells, 0.0);
    version_.assign(cells, 0);
    dead_.assign(cells, 0);
    tbb::parallel_for(0LL, cells, [&](long long c) {
      if (problem.container_query->side(points_[c]) == geometry::Side::kInside) radius_[c] = free_radius(points_[c], false);
    });
    for (long long c = 0; c < cells; ++c)
      if (radius_[c] > 0.0) heap_.push({radius_[c], c, 0});
  }

  void on_added(int index) override {
    const geometry::PlacedMesh& placed = scene_.placed(index);
    std::array<int, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(0, static_cast<int>(std::floor((placed.box.lo[a] - cap_ - problem_.container_box.lo[a]) / spacing_)));
      hi[a] = std::min(dims_[a] - 1, static_cast<int>(std::floor((placed.box.hi[a] + cap_ - problem_.container_box.lo[a]) / spacing_)));
    }
    std::vector<long long> cells;
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const long long c = i + 1LL * dims_[0] * (j + 1LL * dims_[1] * k);
          if (radius_[c] > 0.0 && placed.box.distance(points_[c]) < radius_[c]) cells.push_back(c);
        }
    std::vector<double> next(cells.size());
    tbb::parallel_for(0, static_cast<int>(cells.size()), [&](int n) {
      const Vec3& x = points_[cells[n]];
      const double r = radius_[cells[n]];
      const ObjectState& o = scene_.object(index);
      const double bound = problem_.shapes[o.shape].level_set->distance_bound(rest_point(problem_, o, x));
      next[n] = bound <= 0.0 ? 0.0 : bound >= r ? r : std::min(r, std::max(bound, placed.box.distance(x)));
    });
    for (std::size_t n = 0; n < cells.size(); ++n) {
      const long long c = cells[n];
      if (next[n] == radius_[c]) continue;
      radius_[c] = next[n];
      ++version_[c];
      if (next[n] > 0.0) heap_.push({next[n], c, version_[c]});
    }
  }

  Hole next(double min_radius) override {
    while (!heap_.empty()) {
      const Entry e = heap_.top();
      if (e.version != version_[e.cell] || dead_[e.cell]) {
        heap_.pop();
        continue;
      }
      if (e.radius < min_radius) return {};
      heap_.pop();
      if (in_rejected(points_[e.cell])) {
        dead_[e.cell] = 1;
        continue;
      }
      Hole hole = climb(points_[e.cell], free_radius(points_[e.cell], true));
      if (hole.radius < min_radius) continue;
      if (in_rejected(hole.centre)) {  // uphill led back into a hole that took nothing
        dead_[e.cell] = 1;
        continue;
      }
      return hole;
    }
    return {};
  }

  void reject(const Hole& hole) override {
    rejected_.push_back(hole);
    const Vec3 pad = Vec3::Constant(hole.radius);
    std::array<int, 3> lo = cell_index(hole.centre - pad), hi = cell_index(hole.centre + pad);
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j)
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const long long c = i + 1LL * dims_[0] * (j + 1LL * dims_[1] * k);
          if ((points_[c] - hole.centre).norm() < hole.radius) dead_[c] = 1;
        }
    const auto rc = rejected_cell(hole.centre);
    rejected_grid_[rc].push_back(static_cast<int>(rejected_.size()) - 1);
  }

  std::vector<Hole> holes(double min_radius, int max_count) const override {
    // Only the probes at least as far from every surface as their grid
    // neighbours can centre a ball that no larger one crosses (a neighbour h
    // away with a radius as large crosses it unless both are below h/2).
    std::vector<long long> live;
    const long long cells = static_cast<long long>(radius_.size());
    for (long long c = 0; c < cells; ++c)
      if (!dead_[c] && radius_[c] >= min_radius && radius_[c] > 0.0 && local_maximum(c)) live.push_back(c);
    std::stable_sort(live.begin(), live.end(), [&](long long a, long long b) { return radius_[a] > radius_[b]; });
    // Greedy: a ball is kept when it crosses no larger ball kept before
    // (the paper's "not covered or crossed by other bigger medial spheres").
    std::vector<Hole> out;
    std::unordered_map<long long, std::vector<int>> grid;  // cells of side 2·cap
    const double cell = 2.0 * cap_;
    auto key = [&](const Vec3& p, int dx, int dy, int dz) {
      const long long x = static_cast<long long>(std::floor(p.x() / cell)) + dx,
                      y = static_cast<long long>(std::floor(p.y() / cell)) + dy,
                      z = static_cast<long long>(std::floor(p.z() / cell)) + dz;
      return (x & 0x1fffff) << 42 | (y & 0x1fffff) << 21 | (z & 0x1fffff);
    };
    for (long long c : live) {
      if (static_cast<int>(out.size()) >= max_count) break;
      const Vec3& x = points_[c];
      bool crossed = false;
      for (int dx = -1; dx <= 1 && !crossed; ++dx)
        for (int dy = -1; dy <= 1 && !crossed; ++dy)
          for (int dz = -1; dz <= 1 && !crossed; ++dz) {
            const auto it = grid.find(key(x, dx, dy, dz));
            if (it == grid.end()) continue;
            for (int h : it->second)
              if ((out[h].centre - x).norm() < out[h].radius + radius_[c]) {
                crossed = true;
                break;
              }
          }
      if (crossed || in_rejected(x)) continue;
      grid[key(x, 0, 0, 0)].push_back(static_cast<int>(out.size()));
      out.push_back({x, radius_[c]});
    }
    return out;
  }

 private:
  struct Entry {
    double radius;
    long long cell;
    int version;
    bool operator<(const Entry& o) const { return radius < o.radius || (radius == o.radius && cell > o.cell); }
  };

  // Distance from x to the nearest surface, up to cap_; 0 inside an object,
  // outside the container, or too close to a surface for the shape's level
  // set to tell (within a few voxels: no hole is centred there). Each
  // object's level set settles what it can (inside; farther than the
  // distance so far). With `exact` the exact distance (AABB tree) decides the
  // rest, so a radius beyond the level sets' bands is exact; without, the
  // object's distance is bounded below by its box and its level set: a lower
  // bound of the radius for a fraction of the cost (the probes' first
  // measure; a hole is measured exactly when it comes up).
  double free_radius(const Vec3& x, bool exact) const {
    double r = std::min(cap_, problem_.container_query->distance(x));
    geometry::Box3 point;
    point.extend(x);
    std::vector<int> near = scene_.near(point, r);
    std::vector<std::pair<double, int>> order;
    for (int i : near) order.push_back({scene_.placed(i).box.distance(x), i});
    std::sort(order.begin(), order.end());
    for (const auto& [box_distance, i] : order) {
      if (box_distance >= r) break;
      const ObjectState& o = scene_.object(i);
      const double bound = problem_.shapes[o.shape].level_set->distance_bound(rest_point(problem_, o, x));
      if (bound <= 0.0) return 0.0;  // inside, or too close to tell
      if (bound >= r) continue;      // outside, and farther than what is nearest so far
      r = std::min(r, exact ? scene_.query(i).distance(x) : std::max(bound, box_distance));
    }
    return r;
  }

  // Moves x uphill on the free radius (the centre of the largest ball
  // nearby), coarse steps first.
  Hole climb(Vec3 x, double r) const {
    if (r >= cap_) return {x, r};
    for (double step : kClimbSteps) {
      const double h = step * spacing_;
      for (int move = 0; move < kClimbMoves; ++move) {
        Vec3 best = x;
        double best_r = r;
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) {
              if (dx == 0 && dy == 0 && dz == 0) continue;
              const Vec3 y = x + h * Vec3(dx, dy, dz);
              if (problem_.container_query->side(y) != geometry::Side::kInside) continue;
              const double ry = free_radius(y, true);
              if (ry > best_r) best = y, best_r = ry;
            }
        if (best_r <= r) break;
        x = best;
        r = best_r;
      }
    }
    return {x, r};
  }

  bool local_maximum(long long c) const {
    const int i = static_cast<int>(c % dims_[0]), j = static_cast<int>((c / dims_[0]) % dims_[1]),
              k = static_cast<int>(c / (1LL * dims_[0] * dims_[1]));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = i + dx, y = j + dy, z = k + dz;
          if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) continue;
          const long long n = x + 1LL * dims_[0] * (y + 1LL * dims_[1] * z);
          if (radius_[n] > radius_[c] || (radius_[n] == radius_[c] && n < c)) return false;
        }
    return true;
  }

  std::array<int, 3> cell_index(const Vec3& p) const {
    std::array<int, 3> out;
    for (int a = 0; a < 3; ++a)
      out[a] = std::clamp(static_cast<int>(std::floor((p[a] - problem_.container_box.lo[a]) / spacing_)), 0, dims_[a] - 1);
    return out;
  }

  long long rejected_cell(const Vec3& p) const {
    const double cell = 2.0 * cap_;
    const long long x = static_cast<long long>(std::floor(p.x() / cell)), y = static_cast<long long>(std::floor(p.y() / cell)),
                    z = static_cast<long long>(std::floor(p.z() / cell));
    return (x & 0x1fffff) << 42 | (y & 0x1fffff) << 21 | (z & 0x1fffff);
  }

  bool in_rejected(const Vec3& p) const {
    const double cell = 2.0 * cap_;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = rejected_grid_.find(rejected_cell(p + cell * Vec3(dx, dy, dz)));
          if (it == rejected_grid_.end()) continue;
          for (int h : it->second)
            if ((rejected_[h].centre - p).norm() < rejected_[h].radius) return true;
        }
    return false;
  }

  const Problem& problem_;
  const PlacedScene& scene_;
  double cap_;
  double spacing_ = 0.1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<Vec3> points_;
  std::vector<double> radius_;
  std::vector<int> version_;
  std::vector<char> dead_;
  std::priority_queue<Entry> heap_;
  std::vector<Hole> rejected_;
  std::unordered_map<long long, std::vector<int>> rejected_grid_;
};

}  // namespace

std::unique_ptr<HoleSource> make_probe_holes(const Problem& problem, const PlacedScene& scene,
                                             const ProbeHoleParams& params) {
  return std::make_unique<ProbeHoles>(problem, scene, params);
}

}  // namespace ipack::engine
