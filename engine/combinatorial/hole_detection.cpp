#include "engine/combinatorial/hole_detection.h"

#include "engine/combinatorial/ball_grid.h"

#include "engine/continuous/initial_placement.h"
#include "engine/object_geometry.h"
#include "geometry/random.h"
#include "geometry/samples.h"
#include "geometry/tetrahedralize.h"
#include "vdb/free_space.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace ipack::engine {
namespace {

// Field maxima refined per ball asked: the exact climb and the exclusions
// drop some, so more are taken than kept.
constexpr int kFieldCandidatesPerHole = 4;
constexpr int kFieldExtraCandidates = 32;
// Circumcentres refined exactly, per ball asked (the largest circumspheres first).
constexpr int kDelaunayCandidatesPerHole = 50;
constexpr int kDelaunayExtraCandidates = 500;
// Pattern search of a field maximum: iterations at most.
constexpr int kClimbSteps = 40;

}  // namespace

std::vector<Hole> keep_apart(std::vector<Hole> balls, double min_radius, int max_count, const std::vector<Hole>& exclude) {
  std::stable_sort(balls.begin(), balls.end(), [](const Hole& a, const Hole& b) { return a.radius > b.radius; });
  std::vector<Hole> holes;
  for (const Hole& ball : balls) {
    if (static_cast<int>(holes.size()) >= max_count || !(ball.radius > 0.0) || ball.radius < min_radius) break;
    const bool excluded = std::any_of(exclude.begin(), exclude.end(),
                                      [&](const Hole& h) { return (h.centre - ball.centre).norm() < h.radius; });
    // The paper keeps the medial spheres not covered or crossed by a bigger one.
    const bool crossed = std::any_of(holes.begin(), holes.end(), [&](const Hole& h) {
      return (h.centre - ball.centre).norm() < h.radius + ball.radius;
    });
    if (!excluded && !crossed) holes.push_back(ball);
  }
  return holes;
}

// Exact queries go to each shape's rest surface (Shape::rest_surface, built
// once), the point mapped into the object's rest frame, instead of a tree of
// every placed copy a point needs: those trees were 22 % of a full-resolution
// bunny run (insertion by relaxation searches holes at every attempt). The
// broad phase (ball boxes) and the shapes' level sets (a bound on the
// distance, with its side) settle most points, so the cost follows the
// points' neighbourhoods, not the scene.
struct ExactFreeSpace::Impl {
  const Problem& problem;
  std::vector<ObjectState> objects;
  std::vector<geometry::Box3> ball;
  BallGrid near;  // over the balls: a probe visits its neighbourhood, not every object

  const geometry::MeshQuery& rest_query(int j) const { return problem.shapes[objects[j].shape].rest_surface->query; }
  // Lower bound of the signed distance from x to object j's surface (0: too close to tell).
  double bound(int j, const Vec3& x) const {
    const ObjectState& o = objects[j];
    const vdb::LevelSet* ls = problem.shapes[o.shape].level_set.get();
    return ls ? o.pose.scale * ls->distance_bound(rest_point(problem, o, x)) : 0.0;
  }
};

ExactFreeSpace::ExactFreeSpace(const Problem& problem, const State& state)
    : impl_(std::make_unique<Impl>(Impl{problem, state.objects, {}, {}})) {
  const int n = static_cast<int>(state.objects.size());
  impl_->ball.resize(n);
  std::vector<Vec3> centres(n);
  std::vector<double> half_widths(n);
  for (int j = 0; j < n; ++j) {
    impl_->ball[j] = ball_box(problem, state.objects[j]);
    centres[j] = impl_->ball[j].center();
    half_widths[j] = 0.5 * impl_->ball[j].size().maxCoeff();
  }
  impl_->near = BallGrid(centres, half_widths);
}

ExactFreeSpace::~ExactFreeSpace() = default;

double ExactFreeSpace::radius(const Vec3& x, bool check_container) const {
  Impl& m = *impl_;
  if (check_container && m.problem.container_query->side(x) != geometry::Side::kInside) return 0.0;
  double r = m.problem.container_query->distance(x);
  // The least distance over the objects does not depend on the order they
  // are met in; nearest first, it shrinks soonest and culls the most.
  m.near.visit_near(
      x,
      [&](int j) {
        if (r <= 0.0 || m.ball[j].distance(x) >= r) return;  // farther than the nearest surface so far
        const double b = m.bound(j, x);
        if (b < 0.0) {  // inside an object for sure (its distance is at most b)
          r = 0.0;
          return;
        }
        if (b >= r) return;  // its surface is at least b away
        // In the rest frame: the side of the mapped point, the distance times the scale.
        const geometry::MeshQuery& q = m.rest_query(j);
        const Vec3 y = rest_point(m.problem, m.objects[j], x);
        if (q.side(y) != geometry::Side::kOutside) r = 0.0;  // inside an object
        else r = std::min(r, m.objects[j].pose.scale * q.distance(y));
      },
      [&] { return r; });
  return r;
}

std::vector<Hole> find_holes(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                             double min_radius, int max_count, const std::vector<Hole>& exclude) {
  const ExactFreeSpace exact(problem, state);
  const std::vector<Vec3> probes = interior_samples(problem, probe_count, seed);
  std::vector<Hole> balls(probes.size());
  tbb::parallel_for(0, static_cast<int>(probes.size()),
                    [&](int i) { balls[i] = {probes[i], exact.radius(probes[i], false)}; });
  // Ties keep the probe order (stable sort): the choice is deterministic.
  return keep_apart(std::move(balls), min_radius, max_count, exclude);
}

Hole largest_hole(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                  const std::vector<Hole>& exclude) {
  const std::vector<Hole> holes = find_holes(problem, state, probe_count, seed, 0.0, 1, exclude);
  return holes.empty() ? Hole{} : holes.front();
}

struct FreeSpaceTracker::Impl {
  const Problem& problem;
  std::unique_ptr<vdb::FreeSpaceField> field;
  std::vector<int> shape_id;  // problem shape → field shape
  struct Entry {
    int instance = -1;
    geometry::ScaledPose pose;
    bool seen = false;
  };
  std::map<int, Entry> by_candidate;
  std::uint64_t shuffle_seed = 0x9e3779b97f4a7c15ull;
};

FreeSpaceTracker::FreeSpaceTracker(const Problem& problem, const Params& params)
    : impl_(std::make_unique<Impl>(Impl{problem, nullptr, {}, {}})) {
  double smallest = std::numeric_limits<double>::infinity();
  for (const Shape& s : problem.shapes) smallest = std::min(smallest, s.radius);
  double h = smallest / std::max(1.0, params.fill.field_voxels);
  const Vec3 size = problem.container_box.size();
  const double cap = std::cbrt(size.prod() / static_cast<double>(kMaxFieldVoxels));
  h = std::max(h, cap);
  impl_->field = std::make_unique<vdb::FreeSpaceField>(problem.container, h);
  for (const Shape& s : problem.shapes) impl_->shape_id.push_back(impl_->field->add_shape(s.mesh));
}

FreeSpaceTracker::~FreeSpaceTracker() = default;

int FreeSpaceTracker::field_shape(int shape) const { return impl_->shape_id.at(shape); }

const vdb::FreeSpaceField& FreeSpaceTracker::sync(const State& state) {
  Impl& m = *impl_;
  for (auto& [candidate, entry] : m.by_candidate) entry.seen = false;
  std::vector<const ObjectState*> arrivals;
  for (const ObjectState& o : state.objects) {
    const auto it = m.by_candidate.find(o.candidate);
    if (it == m.by_candidate.end()) {
      arrivals.push_back(&o);
      continue;
    }
    it->second.seen = true;
    if (same_pose(it->second.pose, o.pose)) continue;
    m.field->move(it->second.instance, o.pose, m.problem.shapes[o.shape].centroid);
    it->second.pose = o.pose;
  }
  for (auto it = m.by_candidate.begin(); it != m.by_candidate.end();) {
    if (it->second.seen) {
      ++it;
      continue;
    }
    m.field->remove(it->second.instance);
    it = m.by_candidate.erase(it);
  }
  // In random order: a voxel then changes hands O(log n) times while the
  // field fills, not O(n) as when a sweep keeps flooding the empty rest.
  geometry::Rng rng(m.shuffle_seed);
  for (std::size_t q = arrivals.size(); q > 1; --q) std::swap(arrivals[q - 1], arrivals[geometry::uniform_index(rng, q)]);
  for (const ObjectState* o : arrivals) {
    const int id = m.field->insert(m.shape_id[o->shape], o->pose, m.problem.shapes[o->shape].centroid);
    m.by_candidate[o->candidate] = {id, o->pose, true};
  }
  return *m.field;
}

std::vector<Hole> field_holes(const Problem& problem, const State& state, const vdb::FreeSpaceField& field,
                              double min_radius, int max_count, const std::vector<Hole>& exclude) {
  if (max_count <= 0) return {};
  const int wanted = kFieldCandidatesPerHole * (max_count + static_cast<int>(exclude.size())) + kFieldExtraCandidates;
  const std::vector<vdb::Ball> maxima = field.holes(std::max(0.0, min_radius - field.error_bound()), wanted);
  const ExactFreeSpace exact(problem, state);
  const double h = field.voxel_size();
  std::vector<Hole> balls(maxima.size());
  tbb::parallel_for(0, static_cast<int>(maxima.size()), [&](int i) {
    Vec3 x = maxima[i].centre;
    double r = exact.radius(x);
    double step = 0.5 * h;
    for (int k = 0; k < kClimbSteps && step > h / 16.0; ++k) {
      bool moved = false;
      for (int axis = 0; axis < 3 && !moved; ++axis)
        for (double sign : {1.0, -1.0}) {
          Vec3 y = x;
          y[axis] += sign * step;
          const double ry = exact.radius(y);
          if (ry > r) {
            x = y, r = ry, moved = true;
            break;
          }
        }
      if (!moved) step *= 0.5;
    }
    balls[i] = {x, r};
  });
  return keep_apart(std::move(balls), min_radius, max_count, exclude);
}

std::vector<Hole> delaunay_holes(const Problem& problem, const State& state, double min_radius, int max_count,
                                 const std::vector<Hole>& exclude) {
  if (max_count <= 0) return {};
  std::vector<Vec3> points;
  std::vector<int> labels;
  double spacing = 0.0;
  for (std::size_t j = 0; j < state.objects.size(); ++j) {
    const ObjectState& o = state.objects[j];
    const Shape& shape = problem.shapes[o.shape];
    for (const Vec3& v : shape.lod_samples.back()) {
      points.push_back(o.pose.apply(v, shape.centroid));
      labels.push_back(static_cast<int>(j));
    }
    spacing += o.pose.scale * shape.radius;
  }
  // The container's samples about as far apart as the objects' (0.3 radii).
  spacing = state.objects.empty() ? 0.1 * problem.container_box.size().maxCoeff()
                                  : 0.3 * spacing / static_cast<double>(state.objects.size());
  for (const Vec3& v : geometry::surface_samples(problem.container, spacing)) {
    points.push_back(v);
    labels.push_back(-1);
  }
  auto tets = geometry::tetrahedralize(std::move(points), std::move(labels));
  if (!tets) return {};
  const geometry::LabelledTets& t = *tets;
  std::vector<Hole> spheres;
  spheres.reserve(t.tets.size());
  for (const auto& tet : t.tets) {
    const Vec3& a = t.points[tet[0]];
    const Vec3 b = t.points[tet[1]] - a, c = t.points[tet[2]] - a, d = t.points[tet[3]] - a;
    const double det = 2.0 * b.dot(c.cross(d));
    if (std::abs(det) < 1e-300) continue;
    const Vec3 offset = (b.squaredNorm() * c.cross(d) + c.squaredNorm() * d.cross(b) + d.squaredNorm() * b.cross(c)) / det;
    const double r = offset.norm();
    if (r < min_radius) continue;
    const Vec3 centre = a + offset;
    if (problem.container_box.distance(centre) > 0.0) continue;
    spheres.push_back({centre, r});
  }
  std::sort(spheres.begin(), spheres.end(), [](const Hole& x, const Hole& y) { return x.radius > y.radius; });
  const std::size_t keep = static_cast<std::size_t>(kDelaunayCandidatesPerHole) * (max_count + exclude.size()) +
                           kDelaunayExtraCandidates;
  if (spheres.size() > keep) spheres.resize(keep);
  const ExactFreeSpace exact(problem, state);
  tbb::parallel_for(0, static_cast<int>(spheres.size()),
                    [&](int i) { spheres[i].radius = exact.radius(spheres[i].centre); });
  return keep_apart(std::move(spheres), min_radius, max_count, exclude);
}

HoleFinder::HoleFinder(const Problem& problem, const Params& params) : problem_(problem), params_(params) {}
HoleFinder::~HoleFinder() = default;

FreeSpaceTracker& HoleFinder::tracker() {
  if (!tracker_) tracker_ = std::make_unique<FreeSpaceTracker>(problem_, params_);
  return *tracker_;
}

const vdb::FreeSpaceField& HoleFinder::field(const State& state) { return tracker().sync(state); }

std::vector<Hole> HoleFinder::find(const State& state, std::uint64_t seed, double min_radius, int max_count,
                                   const std::vector<Hole>& exclude) {
  switch (params_.fill.hole_detector) {
    case kHoleField: return field_holes(problem_, state, field(state), min_radius, max_count, exclude);
    case kHoleDelaunay: return delaunay_holes(problem_, state, min_radius, max_count, exclude);
    default: return find_holes(problem_, state, params_.fill.probes, seed, min_radius, max_count, exclude);
  }
}

}  // namespace ipack::engine
