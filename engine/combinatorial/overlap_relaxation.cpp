#include "engine/combinatorial/overlap_relaxation.h"

#include "engine/work_units.h"
#include "geometry/samples.h"

#include <nlopt.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace ipack::engine {

struct OverlapRelaxation::Body {
  int shape = -1;
  double scale = 1.0;
  Mat3 rotation = Mat3::Identity();
  Vec3 position = Vec3::Zero();
  double reach = 0.0;  // scale · bounding radius
  bool held = false;   // holds still: its terms against other held bodies and the wall are left out
};

namespace {

// Interior lattice spacing, times the surface sample spacing, and the weight
// of a surface sample against an interior point: the energy approximates
// ∫ shortfall² over the object's volume, a surface sample standing for a
// layer half a lattice step thick (spacing² · step/2 against step³).
constexpr double kInteriorSpacing = 2.0;
constexpr double kSurfaceWeight = 1.0 / (2.0 * kInteriorSpacing * kInteriorSpacing);
// A relaxation has settled when no sample is deeper than this share of the
// margin inside another surface's margin: the surfaces are then a quarter
// of the margin apart as far as the grids can tell, and the exact test
// decides (fig12's dense cubes crawl toward half the margin). (Closer to zero, L-BFGS crawls: many contacts a little inside
// the margin leave an energy of 1e-8 and a gradient to match.)
constexpr double kSettledShare = 0.75;
// Rounds of raised weights on the pairs that still overlap.
constexpr int kGuidedRounds = 4;
// The guided rounds stop when one leaves a deep overlap as it was: the
// plain energy above kStalledShare of the round before's, the deepest
// sample past kStalledDepth margins. Such a jam does not come apart under
// more weight: in traces of the mixed scenes (session 18, 300 s, seeds 2)
// 16 attempts ended 3.5-15 margins deep with the energy unchanged over
// every round after the first, two of them spending 45 and 55 s on 1,500
// evaluations; no attempt that settled was deeper than 1.5 margins after
// its first round (BENCHMARKS.md "Session 18, relaxation attempts that jam").
constexpr double kStalledShare = 0.9;
constexpr double kStalledDepth = 2.0;
// The broad phase skips a lookup only when its bound clears the margin by
// this much (length, rest coordinates): a trilinear value may round a few
// ulps below the least of its grid points.
constexpr double kBoundSlack = 1e-9;
// A shape's grid is refined (voxel halved, up to kGridRefinements times)
// while the 99th percentile of what it reads at kSurfaceProbes points of the
// shape's surface (where the distance is 0) exceeds kSurfaceErrorShare of the
// margin: trilinear reads at sharp edges and thin parts lie outside, and a
// point that reads a margin out may be exactly inside. At 24 voxels per
// radius the mixed scene's anchor, cactus, dino, rotor and spool read
// 1.1-1.6 margins at the 99th percentile (knot1 0.33), at 48 0.4-0.6.
constexpr int kGridRefinements = 1;
constexpr int kSurfaceProbes = 4000;
constexpr double kSurfaceErrorShare = 0.5;

// The 99th percentile of the grid's reads at `probes` (points on the
// surface it was built from), 0 when they read inside.
double surface_overread(const vdb::DistanceGrid& grid, const std::vector<Vec3>& probes) {
  if (probes.empty()) return 0.0;
  std::vector<double> reads;
  reads.reserve(probes.size());
  for (const Vec3& p : probes) reads.push_back(std::max(0.0, grid.value(p, nullptr)));
  const auto at = reads.begin() + static_cast<std::ptrdiff_t>(0.99 * (reads.size() - 1));
  std::nth_element(reads.begin(), at, reads.end());
  return *at;
}

Mat3 cross_matrix(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Mat3 exp_rotation(const Vec3& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Mat3::Identity() + cross_matrix(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// SO(3)'s left Jacobian: exp(w + dw) = exp(J(w) dw) exp(w) to first order,
// so a world-frame torque τ gives dE/dw = J(w)ᵀ τ.
Mat3 left_jacobian(const Vec3& w) {
  const double a = w.norm();
  const Mat3 k = cross_matrix(w);
  if (a < 1e-6) return Mat3::Identity() + 0.5 * k;
  return Mat3::Identity() + (1.0 - std::cos(a)) / (a * a) * k + (a - std::sin(a)) / (a * a * a) * k * k;
}

}  // namespace

OverlapRelaxation::OverlapRelaxation(const Problem& problem, double voxels_per_radius, double sample_spacing,
                                     double margin, const Observer* observer)
    : problem_(problem) {
  std::function<bool()> interrupted;
  if (observer) interrupted = [observer] { return observer->interrupted(); };
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (const Shape& shape : problem.shapes) {
    smallest = std::min(smallest, shape.radius);
    largest = std::max(largest, shape.radius);
  }
  margin_ = margin * smallest;
  item_gap_ = problem.asked_clearance();
  wall_gap_ = problem.asked_wall_clearance();
  for (const Shape& shape : problem.shapes) {
    // Exact to the margin outside, through the whole inside (a sample may
    // arrive deep inside a newcomer put at full size into a gap).
    const std::vector<Vec3> probes = geometry::random_surface_points(shape.mesh, kSurfaceProbes, 0x5eedull);
    double h = shape.radius / voxels_per_radius;
    vdb::DistanceGrid grid(shape.mesh, h, margin_ + item_gap_ + 2.0 * h, shape.radius, interrupted);
    for (int refined = 0; refined < kGridRefinements && !grid.empty() &&
                          surface_overread(grid, probes) > kSurfaceErrorShare * margin_;
         ++refined) {
      h *= 0.5;
      grid = vdb::DistanceGrid(shape.mesh, h, margin_ + item_gap_ + 2.0 * h, shape.radius, interrupted);
    }
    if (grid.empty()) return;  // interrupted
    grids_.push_back(std::move(grid));
    bounds_.emplace_back(grids_.back());
    const double spacing = sample_spacing * shape.radius;
    // The solver's finest level (a proxy of a high-resolution input): the
    // grid above is the original's, so the samples need only its spacing.
    std::vector<Vec3> samples = geometry::surface_samples(shape.lods.back().mesh, spacing);
    surface_counts_.push_back(samples.size());
    // Interior lattice points too: surface points alone cost nothing when
    // two equal objects coincide (each one's surface lies on the other's),
    // a minimum the relaxation would fall into.
    const geometry::Box3 box = geometry::bounding_box(shape.mesh);
    const double step = kInteriorSpacing * spacing;
    for (double z = box.lo.z() + 0.5 * step; z < box.hi.z(); z += step)
      for (double y = box.lo.y() + 0.5 * step; y < box.hi.y(); y += step)
        for (double x = box.lo.x() + 0.5 * step; x < box.hi.x(); x += step)
          if (grids_.back().value(Vec3(x, y, z), nullptr) < -0.5 * spacing) samples.emplace_back(x, y, z);
    for (Vec3& s : samples) s -= shape.centroid;
    std::vector<SampleCluster> clusters;
    cluster_samples(samples, 0, surface_counts_.back(), clusters);
    cluster_samples(samples, surface_counts_.back(), samples.size(), clusters);
    clusters_.push_back(std::move(clusters));
    samples_.push_back(std::move(samples));
  }
  // A box container (strip packing's) is measured exactly, without a grid:
  // a grid of the whole box would take seconds to build.
  const double box_volume = problem.container_box.size().prod();
  if (std::abs(problem.container_volume - box_volume) <= 1e-12 * box_volume) {
    box_ = problem.container_box;
    ready_ = true;
    return;
  }
  // The container at the smallest shape's resolution, capped at about 300
  // points per axis (~100 MB of floats) for containers much larger than it.
  const Vec3 extent = problem.container_box.size();
  const double h = std::max(smallest / voxels_per_radius, extent.maxCoeff() / 300.0);
  const double wall_margin = margin_ + wall_gap_;
  container_grid_ = vdb::DistanceGrid(problem.container, h, largest + wall_margin,
                                      1.1 * largest + wall_margin + 2.0 * h, interrupted);
  container_bounds_ = GridBounds(container_grid_);
  ready_ = !container_grid_.empty();
}

double OverlapRelaxation::container_distance(const Vec3& p, Vec3* gradient) const {
  if (!box_) return container_grid_.value(p, gradient);
  const Vec3 below = box_->lo - p, above = p - box_->hi;  // > 0 outside that face
  const Vec3 out = below.cwiseMax(above);
  if ((out.array() > 0.0).any()) {  // outside: the distance to the nearest box point
    const Vec3 d = out.cwiseMax(0.0).cwiseProduct((above.array() > below.array()).select(Vec3::Ones(), -Vec3::Ones()));
    if (gradient) *gradient = d.normalized();
    return d.norm();
  }
  int axis = 0;  // inside: the nearest face, whose outward normal is the gradient
  out.maxCoeff(&axis);
  if (gradient) {
    *gradient = Vec3::Zero();
    (*gradient)[axis] = above[axis] > below[axis] ? 1.0 : -1.0;
  }
  return out[axis];
}

void OverlapRelaxation::cluster_samples(std::vector<Vec3>& samples, std::size_t begin, std::size_t end,
                                        std::vector<SampleCluster>& clusters) {
  if (begin >= end) return;
  Vec3 lo = samples[begin], hi = samples[begin];
  for (std::size_t q = begin; q < end; ++q) lo = lo.cwiseMin(samples[q]), hi = hi.cwiseMax(samples[q]);
  if (end - begin <= kClusterSize) {
    SampleCluster c{0.5 * (lo + hi), 0.0, begin, end};
    for (std::size_t q = begin; q < end; ++q) c.radius = std::max(c.radius, (samples[q] - c.centre).norm());
    clusters.push_back(c);
    return;
  }
  // Split at the median along the widest axis of the range's box.
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const std::size_t mid = begin + (end - begin) / 2;
  std::nth_element(samples.begin() + static_cast<std::ptrdiff_t>(begin),
                   samples.begin() + static_cast<std::ptrdiff_t>(mid),
                   samples.begin() + static_cast<std::ptrdiff_t>(end),
                   [axis](const Vec3& u, const Vec3& v) { return u[axis] < v[axis]; });
  cluster_samples(samples, begin, mid, clusters);
  cluster_samples(samples, mid, end, clusters);
}

bool OverlapRelaxation::cluster_reaches(const Body& b, const Vec3& centre, double spread, double m) const {
  if (!cluster_screen_) return true;
  const Vec3 r = centre - b.position;
  const double reach = b.reach + m + spread;
  if (r.squaredNorm() >= reach * reach) return false;
  // The box around the cluster's ball in b's rest frame, where b's grid
  // must read at least the margin for no sample to add a term.
  const Vec3 rest = b.rotation.transpose() * r / b.scale + problem_.shapes[b.shape].centroid;
  const Vec3 half = Vec3::Constant(spread / b.scale);
  return b.scale * (bounds_[b.shape].lower(rest - half, rest + half) - kBoundSlack) < m;
}

bool OverlapRelaxation::cluster_reaches_wall(const Vec3& centre, double spread, double mw, double ceiling) const {
  if (!cluster_screen_) return true;
  if (centre.z() + spread + mw > ceiling) return true;
  // The signed distance to a box is 1-Lipschitz: no sample is nearer the
  // wall than the centre less the spread.
  if (box_) return container_distance(centre, nullptr) + spread > -mw;
  const Vec3 half = Vec3::Constant(spread);
  return container_bounds_.upper(centre - half, centre + half) + kBoundSlack > -mw;
}

OverlapRelaxation::Body OverlapRelaxation::body_of(const ObjectState& o) const {
  return {o.shape, o.pose.scale, o.pose.rotation, o.pose.position, o.pose.scale * problem_.shapes[o.shape].radius};
}

std::vector<OverlapRelaxation::Body> OverlapRelaxation::bodies_of(const State& state) const {
  std::vector<Body> bodies;
  bodies.reserve(state.objects.size());
  for (const ObjectState& o : state.objects) bodies.push_back(body_of(o));
  return bodies;
}

std::vector<OverlapRelaxation::Body> OverlapRelaxation::context_of(const State& state, const std::vector<char>& free,
                                                                   double slack, std::vector<int>* index) const {
  const int n = static_cast<int>(state.objects.size());
  auto reach_of = [&](int j) {
    const ObjectState& o = state.objects[j];
    return o.pose.scale * problem_.shapes[o.shape].radius;
  };
  std::vector<int> movers;
  for (int j = 0; j < n; ++j)
    if (j < static_cast<int>(free.size()) && free[j]) movers.push_back(j);
  const double m = margin_ + item_gap_;
  // One box around every mover's reach grown by the farthest any object can
  // reach: an object whose centre lies outside it is near no mover. Most of
  // a large scene is culled by it, so the cost per object is one box test
  // (the relaxation runs once per insertion, energy_of once per start turn).
  double widest = 0.0;
  for (int j = 0; j < n; ++j) widest = std::max(widest, reach_of(j));
  geometry::Box3 near_movers;
  for (int j : movers) {
    const Vec3 grow = Vec3::Constant(reach_of(j) + widest + m + slack);
    near_movers.extend(state.objects[j].pose.position - grow);
    near_movers.extend(state.objects[j].pose.position + grow);
  }
  std::vector<Body> out;
  index->clear();
  for (int j = 0; j < n; ++j) {
    const bool moves = j < static_cast<int>(free.size()) && free[j];
    const Vec3& at = state.objects[j].pose.position;
    if (!moves && near_movers.distance(at) > 0.0) continue;
    bool near = moves;
    for (std::size_t k = 0; k < movers.size() && !near; ++k) {
      const ObjectState& b = state.objects[movers[k]];
      const double reach = reach_of(j) + reach_of(movers[k]) + m + slack;
      near = (at - b.pose.position).squaredNorm() < reach * reach;
    }
    if (!near) continue;
    out.push_back(body_of(state.objects[j]));
    out.back().held = !moves;
    index->push_back(j);
  }
  return out;
}

double OverlapRelaxation::evaluate(const std::vector<Body>& bodies, const Scoring& scoring, std::vector<Vec3>* force,
                                   std::vector<Vec3>* torque, double* deepest, Penalties* overlap) const {
  const int n = static_cast<int>(bodies.size());
  const bool volume_only = scoring.volume_only;
  const Penalties* weights = scoring.weights;
  const double ceiling = scoring.ceiling;
  // The margin beyond the asked clearances: a shortfall of at most
  // kSettledShare of the margin still keeps them. A widened term asks its
  // factor times the margin, and its shortfall counts in length units like
  // any other: settled is then within kSettledShare of the plain margin of
  // the widened one. (Counted in units of the widened margin, a pair widened
  // 2.5× settled 0.625 margins apart, where the grids of the mixed scene's
  // sharp parts read up to 1.3 margins for points exactly inside: the
  // widening round started settled and moved nothing.)
  const double margin = scoring.margin;
  auto pair_factor = [&](int i, int j) {
    return scoring.widen ? scoring.widen->pair[static_cast<std::size_t>(i) * n + j] : 1.0;
  };
  double widest = 1.0;
  if (scoring.widen)
    for (double f : scoring.widen->pair) widest = std::max(widest, f);
  const double m_reach = widest * margin + item_gap_;  // the farthest any pair term reaches
  // Per body: its samples' terms, with what they push on the bodies they
  // press into; summed in index order afterwards so that the result does
  // not depend on the thread schedule.
  struct Push {
    int body;
    Vec3 force, torque;
    double energy = 0.0;  // unweighted, of this pair
  };
  struct Terms {
    double energy = 0.0, worst = 0.0, wall_energy = 0.0;
    int opened = 0;  // pairs read
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    std::vector<Push> pushes;
  };
  std::vector<Terms> terms(n);
  SilentTerms* silent = scoring.silent;
  std::vector<char> same(n, 0);  // body i holds the pose the silent terms were found at
  if (silent) {
    for (int i = 0; i < n; ++i) same[i] = silent->same(i, bodies[i].position, bodies[i].rotation);
    silent->pair.resize(static_cast<std::size_t>(n) * n, 0);
    silent->wall.resize(n, 0);
  }
  tbb::parallel_for(0, n, [&](int i) {
    const Body& a = bodies[i];
    Terms& t = terms[i];
    // Wall: only when the centre is within reach of it (the grid is exact
    // that deep inside).
    const double wall_factor = scoring.widen ? scoring.widen->wall[i] : 1.0;
    const double mw = wall_factor * margin + wall_gap_;
    // A held body's wall term and its terms against other held bodies do not change.
    const bool reaches_wall = !a.held && (container_distance(a.position, nullptr) > -(a.reach + mw) ||
                                          a.position.z() + a.reach + mw > ceiling);
    char* silent_pair = silent ? &silent->pair[static_cast<std::size_t>(i) * n] : nullptr;
    // A term found silent at the poses both bodies still hold stays silent.
    const bool wall = reaches_wall && !(same[i] && silent->wall[i]);
    std::vector<int> near;
    std::vector<double> near_factor;  // each near pair's margin factor
    std::vector<char> near_open;      // 0: silent, skipped
    std::vector<char> near_heard;     // the pair added a term
    for (int j = 0; j < n; ++j)
      if (j != i && !(a.held && bodies[j].held) &&
          (bodies[j].position - a.position).norm() < a.reach + bodies[j].reach + m_reach) {
        near.push_back(j);
        near_factor.push_back(pair_factor(i, j));
        near_open.push_back(!(same[i] && same[j] && silent_pair[j]));
        t.pushes.push_back({j, Vec3::Zero(), Vec3::Zero()});
      }
    near_heard.assign(near.size(), 0);
    bool wall_heard = false;
    // Renews the silent terms of body i (those of skipped pairs stay).
    auto record = [&] {
      if (!silent) return;
      if (!reaches_wall || wall) silent->wall[i] = !wall_heard;
      std::fill(silent_pair, silent_pair + n, 1);  // pairs out of reach add nothing
      for (std::size_t k = 0; k < near.size(); ++k) silent_pair[near[k]] = near_open[k] ? !near_heard[k] : 1;
    };
    t.opened = static_cast<int>(std::count(near_open.begin(), near_open.end(), 1));
    const bool any_open = t.opened > 0;
    if (!wall && !any_open) {
      record();
      return;
    }
    const Mat3 ra = a.scale * a.rotation;
    const std::vector<Vec3>& samples = samples_[a.shape];
    std::vector<std::size_t> live;  // the open near pairs a cluster's ball may press into
    live.reserve(near.size());
    for (const SampleCluster& c : clusters_[a.shape]) {
      const bool surface = c.begin < surface_counts_[a.shape];
      if (surface && volume_only && surface_counts_[a.shape] < samples.size()) continue;
      const Vec3 centre = a.position + ra * c.centre;
      // Every sample of the cluster lies within `spread` of `centre` (with
      // room for the rounding of the rotation and of the sums).
      const double spread = a.scale * c.radius * (1.0 + 1e-9) + kBoundSlack;
      const bool cluster_wall = wall && cluster_reaches_wall(centre, spread, mw, ceiling);
      live.clear();
      for (std::size_t k = 0; k < near.size(); ++k)
        if (near_open[k] && cluster_reaches(bodies[near[k]], centre, spread, near_factor[k] * margin + item_gap_))
          live.push_back(k);
      if (!cluster_wall && live.empty()) continue;
      for (std::size_t q = c.begin; q < c.end; ++q) {
        const double w = surface ? kSurfaceWeight : 1.0;
        const Vec3 p = a.position + ra * samples[q];
        Vec3 de = Vec3::Zero();  // dE/dp of this sample
        if (cluster_wall) {
          // A wall term: the sample is `room` from a boundary whose distance
          // grows along -`outward` (the container's wall, the strip's ceiling).
          auto wall_term = [&](double room, const Vec3& outward) {
            if (room >= mw) return;
            wall_heard = true;
            const double short_by = mw - room;
            const double ww = weights ? w * weights->wall[i] : w;
            t.energy += ww * short_by * short_by;
            t.wall_energy += w * short_by * short_by;
            t.worst = std::max(t.worst, short_by);
            de += 2.0 * ww * short_by * outward;
          };
          // Broad phase: a sample whose block of the container's grid lies
          // deeper than the wall margin has no wall term (a box reads exactly).
          if (box_ || container_bounds_.upper_at(p) + kBoundSlack > -mw) {
            Vec3 g;
            const double inside = -container_distance(p, &g);
            wall_term(inside, g);
          }
          wall_term(ceiling - p.z(), Vec3::UnitZ());
        }
        for (const std::size_t k : live) {
          const Body& b = bodies[near[k]];
          const double m = near_factor[k] * margin + item_gap_;
          const Vec3 r = p - b.position;
          if (r.squaredNorm() >= (b.reach + m) * (b.reach + m)) continue;
          const Vec3 rest = b.rotation.transpose() * r / b.scale + problem_.shapes[b.shape].centroid;
          // Broad phase: where b's grid reads at least the margin in the
          // whole block around the sample, the lookup would add no term.
          if (b.scale * (bounds_[b.shape].lower_at(rest) - kBoundSlack) >= m) continue;
          Vec3 g;
          const double d = b.scale * grids_[b.shape].value(rest, &g);
          if (d >= m) continue;
          const double short_by = m - d;
          near_heard[k] = 1;
          const double ww = weights ? w * weights->pair[static_cast<std::size_t>(i) * n + near[k]] : w;
          t.energy += ww * short_by * short_by;
          t.pushes[k].energy += w * short_by * short_by;
          t.worst = std::max(t.worst, short_by);
          const Vec3 dp = -2.0 * ww * short_by * (b.rotation * g);  // dE/dp through b's field
          de += dp;
          t.pushes[k].force -= dp;
          t.pushes[k].torque -= r.cross(dp);
        }
        t.force += de;
        t.torque += (p - a.position).cross(de);
      }
    }
    record();
  });
  if (silent) {
    silent->position.resize(n);
    silent->rotation.resize(n);
    for (int i = 0; i < n; ++i) {
      silent->position[i] = bodies[i].position, silent->rotation[i] = bodies[i].rotation;
      silent->opened += terms[i].opened;
    }
  }
  if (force) force->assign(n, Vec3::Zero());
  if (torque) torque->assign(n, Vec3::Zero());
  if (overlap) {
    overlap->pair.assign(static_cast<std::size_t>(n) * n, 0.0);
    overlap->wall.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
      overlap->wall[i] = terms[i].wall_energy;
      for (const Push& push : terms[i].pushes) {
        overlap->pair[static_cast<std::size_t>(i) * n + push.body] += push.energy;
        overlap->pair[static_cast<std::size_t>(push.body) * n + i] += push.energy;
      }
    }
  }
  double energy = 0.0, worst = 0.0;
  for (int i = 0; i < n; ++i) {
    energy += terms[i].energy;
    worst = std::max(worst, terms[i].worst);
    if (force) (*force)[i] += terms[i].force;
    if (torque) (*torque)[i] += terms[i].torque;
    for (const Push& push : terms[i].pushes) {
      if (force) (*force)[push.body] += push.force;
      if (torque) (*torque)[push.body] += push.torque;
    }
  }
  if (deepest) *deepest = worst;
  return energy;
}

double OverlapRelaxation::energy(const State& state, double ceiling) const {
  Scoring scoring;
  scoring.ceiling = ceiling;
  scoring.margin = margin_;
  return evaluate(bodies_of(state), scoring, nullptr, nullptr, nullptr, nullptr);
}

double OverlapRelaxation::energy_of(const State& state, const std::vector<char>& involved, double ceiling) const {
  std::vector<int> index;
  Scoring scoring;
  scoring.ceiling = ceiling;
  scoring.margin = margin_;
  return evaluate(context_of(state, involved, 0.0, &index), scoring, nullptr, nullptr, nullptr, nullptr);
}

// NLopt's view of a relaxation. Variables per moving body: its translation
// in units of its reach, then a rotation vector applied on the left of its
// start rotation.
struct OverlapRelaxation::Run {
  const OverlapRelaxation* self = nullptr;
  std::vector<int> moving;  // body indices
  std::vector<Body> start;
  std::vector<Body> bodies;  // at the last evaluated point
  std::vector<Vec3> force, torque;
  Scoring scoring;
  int evaluations = 0;
  // Settled: no sample deeper than this; the optimizer is stopped at the
  // first such point, kept in settled_at.
  double settled = 0.0;
  nlopt_opt opt = nullptr;
  std::vector<double> settled_at;
  Observer* observer = nullptr;

  void place(const double* x) {
    for (std::size_t k = 0; k < moving.size(); ++k) {
      const int j = moving[k];
      bodies[j].position = start[j].position + start[j].reach * Vec3(x[6 * k], x[6 * k + 1], x[6 * k + 2]);
      const Vec3 mask = turn_axes(self->problem_.shapes[start[j].shape].rotation);
      bodies[j].rotation = exp_rotation(mask.cwiseProduct(Vec3(x[6 * k + 3], x[6 * k + 4], x[6 * k + 5]))) * start[j].rotation;
    }
  }

  static double objective(unsigned, const double* x, double* grad, void* data) {
    Run& run = *static_cast<Run*>(data);
    run.place(x);
    ++run.evaluations;
    double deepest = 0.0;
    const double e = run.self->evaluate(run.bodies, run.scoring, grad ? &run.force : nullptr,
                                          grad ? &run.torque : nullptr, &deepest, nullptr);
    if (deepest <= run.settled && run.settled_at.empty()) {
      run.settled_at.assign(x, x + 6 * run.moving.size());
      nlopt_force_stop(run.opt);
    }
    if (run.observer) {
      run.observer->add_work(kWorkPerRelaxEvaluation);
      if (run.observer->should_stop()) nlopt_force_stop(run.opt);
    }
    if (grad)
      for (std::size_t k = 0; k < run.moving.size(); ++k) {
        const int j = run.moving[k];
        const Vec3 dt = run.start[j].reach * run.force[j];
        const Vec3 mask = turn_axes(run.self->problem_.shapes[run.start[j].shape].rotation);
        const Vec3 w = mask.cwiseProduct(Vec3(x[6 * k + 3], x[6 * k + 4], x[6 * k + 5]));
        const Vec3 dw = mask.cwiseProduct(left_jacobian(w).transpose() * run.torque[j]);
        for (int d = 0; d < 3; ++d) grad[6 * k + d] = dt[d], grad[6 * k + 3 + d] = dw[d];
      }
    return e;
  }
};

OverlapRelaxation::Penalties OverlapRelaxation::widening_of(const std::vector<WidenedPair>& widened,
                                                           const std::vector<int>& index, std::size_t objects) {
  const std::size_t n = index.size();
  Penalties widen;
  if (widened.empty()) return widen;
  widen.pair.assign(n * n, 1.0);
  widen.wall.assign(n, 1.0);
  std::vector<int> body_of(objects, -1);  // object of the state -> body of the context
  for (std::size_t b = 0; b < n; ++b) body_of[index[b]] = static_cast<int>(b);
  for (const WidenedPair& w : widened) {
    const int a = w.a >= 0 && w.a < static_cast<int>(objects) ? body_of[w.a] : -1;
    if (a < 0) continue;
    if (w.b < 0) {
      widen.wall[a] = std::max(widen.wall[a], w.factor);
      continue;
    }
    const int b = w.b < static_cast<int>(objects) ? body_of[w.b] : -1;
    if (b < 0) continue;
    widen.pair[a * n + b] = widen.pair[b * n + a] = std::max(widen.pair[a * n + b], w.factor);
  }
  return widen;
}

RelaxationResult OverlapRelaxation::relax(const State& state, const std::vector<char>& movable, int max_evaluations,
                                          Observer* observer, double ceiling, double margin,
                                          const std::vector<WidenedPair>& widened) const {
  Run run;
  run.self = this;
  run.scoring.ceiling = ceiling;
  run.scoring.margin = margin > 0.0 ? std::min(margin, margin_) : margin_;
  run.observer = observer;
  // The movable bodies and the held ones they can reach: a mover's slack
  // to travel is its own reach (the exact test after the relaxation
  // checks the movers against every object, whatever they were read with).
  double slack = 0.0;
  for (std::size_t j = 0; j < state.objects.size() && j < movable.size(); ++j)
    if (movable[j]) slack = std::max(slack, state.objects[j].pose.scale * problem_.shapes[state.objects[j].shape].radius);
  std::vector<int> index;  // context body -> object of `state`
  run.start = context_of(state, movable, slack, &index);
  run.bodies = run.start;
  for (std::size_t j = 0; j < run.start.size(); ++j)
    if (!run.start[j].held) run.moving.push_back(static_cast<int>(j));
  const Penalties widen = widening_of(widened, index, state.objects.size());
  if (!widened.empty()) run.scoring.widen = &widen;
  const unsigned dims = static_cast<unsigned>(6 * run.moving.size());
  std::vector<double> x(dims, 0.0);
  // L-BFGS closes in on zero energy slowly, and many samples a little
  // inside the margin keep the energy up: it stops at the first point where
  // no sample is deeper than kSettledShare of the margin.
  run.settled = kSettledShare * run.scoring.margin;
  const double settled = run.settled;
  // Silent terms carry over between the evaluations of one minimization
  // (its scoring fixed).
  SilentTerms silent;
  run.scoring.silent = &silent;
  long long pairs_read = 0;
  auto minimize = [&](int budget) {
    if (dims == 0 || budget <= 0) return;
    pairs_read += silent.opened;
    silent = SilentTerms{};
    nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, dims);
    run.opt = opt;
    run.settled_at.clear();
    nlopt_set_min_objective(opt, &Run::objective, &run);
    nlopt_set_stopval(opt, 0.0);
    nlopt_set_maxeval(opt, budget);
    nlopt_set_ftol_rel(opt, 1e-12);
    nlopt_set_xtol_rel(opt, 1e-10);
    double value = 0.0;
    // Whatever the return code (a roundoff stop included), x holds the best point found.
    nlopt_optimize(opt, x.data(), &value);
    if (!run.settled_at.empty()) x = run.settled_at;
    nlopt_destroy(opt);
    run.opt = nullptr;
  };
  // Interior points alone first, where more overlap always costs more, so
  // that deep overlaps come apart (surface samples alone make two equal
  // objects that coincide a local minimum: each surface lies on the other);
  // then every sample, for the clearance at the surfaces.
  run.scoring.volume_only = true;
  minimize(max_evaluations / 3);
  run.scoring.volume_only = false;
  // Then, while overlap is left, guided rounds (the guided local search of
  // irregular nesting): the pairs that still overlap weigh more, in
  // proportion to their share of the overlap, so that the minimum found
  // moves off them.
  Penalties weights;
  bool jammed = false;
  double last_energy = std::numeric_limits<double>::infinity();
  for (int round = 0; round <= kGuidedRounds && run.evaluations < max_evaluations &&
                      !(observer && observer->should_stop());
       ++round) {
    minimize((max_evaluations - run.evaluations) / (kGuidedRounds + 1 - round));
    run.place(x.data());
    Penalties overlap;
    double deepest = 0.0;
    Scoring plain = run.scoring;
    plain.weights = nullptr;
    plain.silent = nullptr;
    const double energy = evaluate(run.bodies, plain, nullptr, nullptr, &deepest, &overlap);
    if (energy <= 0.0 || deepest <= settled) break;
    if (energy > kStalledShare * last_energy && deepest > kStalledDepth * run.scoring.margin) {
      jammed = true;
      break;
    }
    last_energy = energy;
    const double worst = std::max(*std::max_element(overlap.pair.begin(), overlap.pair.end()),
                                  *std::max_element(overlap.wall.begin(), overlap.wall.end()));
    if (weights.pair.empty()) {
      weights.pair.assign(overlap.pair.size(), 1.0);
      weights.wall.assign(overlap.wall.size(), 1.0);
    }
    for (std::size_t k = 0; k < overlap.pair.size(); ++k) weights.pair[k] += overlap.pair[k] / worst;
    for (std::size_t k = 0; k < overlap.wall.size(); ++k) weights.wall[k] += overlap.wall[k] / worst;
    run.scoring.weights = &weights;
  }
  run.place(x.data());
  RelaxationResult result;
  result.state = state;
  Scoring plain = run.scoring;
  plain.weights = nullptr;
  plain.silent = nullptr;
  result.energy = evaluate(run.bodies, plain, nullptr, nullptr, &result.deepest, nullptr);
  result.settled = result.deepest <= run.settled;
  result.jammed = jammed && !result.settled;
  result.evaluations = run.evaluations;
  result.pairs_read = pairs_read + silent.opened;
  for (int b : run.moving) {
    ObjectState& o = result.state.objects[index[b]];
    o.pose.position = run.bodies[b].position;
    o.pose.rotation =
        restrict_rotation(geometry::orthonormalize(run.bodies[b].rotation), problem_.shapes[o.shape].rotation);
    o.contacts.clear();
  }
  return result;
}

}  // namespace ipack::engine
