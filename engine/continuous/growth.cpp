#include "engine/continuous/growth.h"

#include "engine/continuous/growth_nlp.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "engine/work_units.h"
#include "geometry/exact_intersect.h"
#include "geometry/samples.h"
#include "geometry/tetrahedralize.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

namespace ipack::engine {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Objects closer than this (relative) to their cap count as having reached it.
constexpr double kCapTolerance = 1e-9;

// Samples closer to the wall than this, times the object's current radius,
// get the wall's exact tangent planes instead of CAT facets toward the wall.
constexpr double kWallReach = 0.5;
// Likewise near a neighbour (closer than this times the object's current
// radius): the sparse samples' CAT facets between two nearly touching
// objects tilt with the sample pattern, the neighbour's mesh does not.
constexpr double kNeighbourReach = 0.25;
// Growth in CDT cells (§4.4): the reach toward neighbours, times the
// object's current radius, within which their exact surfaces bound the
// samples; and the share of the gap a sample may close per step (all of it
// would let an edge graze the neighbour, which the guard then backs off).
constexpr double kCdtNeighbourReach = 1.0;
constexpr double kCdtGapShare = 0.95;
// Nearby surface points seen from a sample within this angle (cos 0.95: 18°)
// of a nearer one give one plane: the nearer, which binds first.
constexpr double kSameDirectionCos = 0.95;
// A facet's plane is a faithful bound only near the facet. The 2+2 tets
// between a skew object edge and wall edge give planes whose extension cuts
// far in front of the sample (measured before the wall planes above existed:
// a cube alone in a box reached 1.46 of 2 after 14 iterations with all
// planes, 1.81 with this filter; on Fig. 12 all planes gave 43 % grown
// coverage against 50 % with it). Planes that the sample does not face
// (angle between n and x − q above 60°) are dropped; the exact guard keeps
// the step safe.
constexpr double kMinFacingCos = 0.5;
// The solver looks for the largest copy up to this multiple of the cap (the
// cell closes it long before); the applied step is cut to the cap.
constexpr double kSolverReach = 100.0;
// A step that solves some objects only (GrowthStepOptions::active)
// tetrahedralizes the objects and wall sites within this distance, times the
// largest solved object's full-size radius, of a solved object's box: enough
// for their cells to close on real neighbours at any size they grow to.
constexpr double kContextReach = 1.5;
// Iterations without progress after which the last barrier stops.
constexpr int kPatience = 3;
// Iterations without a new full-size object after which the last barrier
// stops even while coverage still creeps up: only objects at full size are
// kept, and on scenes of jammed non-convex objects (issue 11's mixed torus)
// the creep went on for 25 iterations, 130 s, without one.
constexpr int kFullSizePatience = 6;

// Container sites. Their spacing follows the objects' world sample spacing
// (params.growth.container_sample_spacing times its mean), rounded to a
// quarter octave so that it changes in steps, but never so fine that the
// container outnumbers the objects' samples: the CAT facet between an object
// vertex and a wall triangle lies parallel to the triangle at half the
// distance whatever the triangle's size, so a denser wall buys little.
std::vector<Vec3> container_sites(const Problem& problem, double object_spacing, std::size_t object_samples) {
  const double area = geometry::surface_area(problem.container);
  double spacing = std::max(object_spacing, 1e-300);
  const double floor_spacing = std::sqrt(area / static_cast<double>(std::max<std::size_t>(object_samples, 64)));
  spacing = std::max(spacing, floor_spacing);
  spacing = std::exp2(std::ceil(std::log2(spacing) * 4.0) / 4.0);
  return geometry::surface_samples(problem.container, spacing);
}

template <class F>
void in_arena(int threads, F&& f) {
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(f);
  } else {
    f();
  }
}

std::string describe(const GrowthStats& s) {
  char line[512];
  std::snprintf(line, sizeof line,
                "%d sites, %d tets, %ld constraints, %d solved, %d grown, %d backed off, %d reverted, %d contacts, "
                "%d checks (%d screened) | samples %.2fs tets %.2fs cat %.2fs nlp %.2fs guard %.2fs total %.2fs",
                s.points, s.tets, s.constraints, s.solved, s.grown, s.backed_off, s.reverted, s.contacts,
                s.guard_checks, s.guard_screened, s.seconds_samples,
                s.seconds_tetrahedralize, s.seconds_constraints, s.seconds_nlp, s.seconds_guard, s.seconds_total);
  return line;
}

// What the constraints of one object's samples are built from, plus scratch.
struct SampleContext {
  const Problem& problem;
  const geometry::PointConstraints& cat;                                 ///< per-site CAT half-spaces
  const std::vector<geometry::PlacedMesh>& placed;                        ///< objects at their current poses
  const std::vector<ObjectState>& objects;                                ///< their poses
  double wall_reach = 0.0;
  double neighbour_reach = 0.0;
  double gap_share = 0.5;     ///< how far toward a neighbour's surface its plane lies (CAT: halfway)
  std::vector<int> near;      ///< labels whose CAT facets the exact planes replaced
  std::vector<Vec3> nearby;   ///< scratch of nearby_points
  /// Room the planes keep: the guard's clearance between items
  /// (Problem::solver_clearance) and to the wall (solver_wall_clearance).
  /// Without it two objects pressed against one shared plane end closer than
  /// the guard allows, every such step is a conflict without a crossing (no
  /// contact is learnt) and is backed off again: fig12 fell from 47 to 30 of
  /// 64. With half of the wall's gap a lone cube was backed off at every
  /// step on its way to the walls (see keep_room for the trap that made the
  /// full gap stall it).
  double item_room = 0.0;
  double wall_room = 0.0;
};

// A constraint plane moved toward the sample by `room`, so that the program
// keeps the guard's clearance, but never past the sample: the current pose
// (the guard kept the gaps) stays feasible. Where the sample is far, the
// plane aims 2·slack beyond the room and stops `slack` short of the sample,
// so that the identity step is strictly feasible for the solver. Where the
// sample is within 3·slack of the room, the plane is held at the room (at the
// sample, if closer): a plane at "the sample less slack" there would lie
// inside the guard's gap, the program would propose steps the guard must
// refuse, and each step would let the sample creep a slack further in — a
// lone cube stalled against its walls at scale 1.71 of 2, every step
// reverted. The identity step is then feasible in double (what the
// verification checks) if not by the solver's margin.
Vec3 keep_room(const Vec3& q, const Vec3& n, const Vec3& x, double room, double slack) {
  if (!(room > 0.0)) return q;
  const double to_sample = (x - q).dot(n);
  const double far = std::min(room + 2.0 * slack, to_sample - slack);
  return q + std::max({0.0, far, std::min(room, to_sample)}) * n;
}

// Half-spaces of one sample (site p, sample i of its object, world position
// x): exact planes toward the container and toward neighbours within reach,
// the separating plane of a recent contact, and the CAT facets toward
// everything else.
void add_sample_constraints(SampleContext& ctx, int p, int i, const Vec3& x, const Contact* contact,
                            double length_scale, std::vector<SampleConstraint>& out) {
  // The container is known exactly: near it, the tangent planes at the
  // closest points of the wall triangles in reach (one per direction: a
  // corner gives each of its walls) replace the CAT facets toward the wall,
  // which would stop the sample halfway and miss the wall between sites.
  // The program asks g >= 2e-9·length_scale (growth_nlp.cpp): a moved plane
  // stops short of the sample by more, so that the current pose stays
  // strictly feasible.
  const double slack = 4e-9 * length_scale;
  ctx.problem.container_query->nearby_points(x, ctx.wall_reach, kSameDirectionCos, ctx.nearby);
  const bool near_wall = !ctx.nearby.empty();
  for (const Vec3& c : ctx.nearby) {
    const Vec3 n = (x - c).normalized();
    out.push_back({i, keep_room(c, n, x, ctx.wall_room, slack), n});
  }
  // A recent contact: the point may not advance toward what it touched (a
  // tiny slack keeps the identity step strictly feasible).
  if (contact) out.push_back({i, x - 1e-6 * length_scale * contact->normal, contact->normal});
  // Neighbours within reach: the planes halfway to the neighbour's mesh,
  // facing the sample. The neighbour does the same from its side, so each
  // takes half the gap. (In a CDT cell the neighbour holds still and the
  // plane lies near its surface.)
  ctx.near.clear();
  const geometry::PointConstraints& cat = ctx.cat;
  for (int c = cat.offsets[p]; c < cat.offsets[p + 1]; ++c) {
    const int other = cat.planes[c].other;
    if (other <= 0 || std::find(ctx.near.begin(), ctx.near.end(), other) != ctx.near.end()) continue;
    if (ctx.placed[other - 1].box.distance(x) >= ctx.neighbour_reach) continue;
    nearby_surface_points(ctx.problem, ctx.objects[other - 1], x, ctx.neighbour_reach, kSameDirectionCos, ctx.nearby);
    if (ctx.nearby.empty()) continue;
    ctx.near.push_back(other);
    for (const Vec3& cp : ctx.nearby) {
      // Halfway exactly as 0.5·(x + cp): the packing's trajectory is chaotic, and
      // this keeps the CAT-cell growth bit-for-bit what it was before CDT cells.
      const Vec3 q = ctx.gap_share == 0.5 ? Vec3(0.5 * (x + cp)) : Vec3(x + ctx.gap_share * (cp - x));
      const Vec3 n = (x - cp).normalized();
      out.push_back({i, keep_room(q, n, x, ctx.gap_share * ctx.item_room, slack), n});
    }
  }
  for (int c = cat.offsets[p]; c < cat.offsets[p + 1]; ++c) {
    const geometry::HalfSpace& h = cat.planes[c];
    if (h.other == 0 ? near_wall : std::find(ctx.near.begin(), ctx.near.end(), h.other) != ctx.near.end()) continue;
    const Vec3 d = x - h.q;
    if (d.dot(h.n) < kMinFacingCos * d.norm()) continue;
    // A CAT facet lies about halfway to what is beyond it: half the gap on each side.
    out.push_back({i, keep_room(h.q, h.n, x, 0.5 * (h.other == 0 ? ctx.wall_room : ctx.item_room), slack), h.n});
  }
}

}  // namespace

State grow_step(const Problem& problem, const State& state, const GrowthStepOptions& options, const Params& params,
                Observer& observer, GrowthStats* stats) {
  GrowthStats local;
  GrowthStats& st = stats ? *stats : local;
  st = {};
  const auto t_start = Clock::now();
  const int n = static_cast<int>(state.objects.size());
  if (n == 0 || observer.should_stop()) return state;
  observer.add_work(kWorkPerGrowthStep);
  const double cap = options.barrier;

  // The objects' original meshes at their current poses: their boxes pick a
  // local step's context, their surfaces give the exact neighbour planes.
  // A local step places only the solved objects and those within reach of
  // them (ball_box first, no mesh transform), so that it costs what its
  // neighbourhood costs; objects left unplaced are out of the step.
  auto t0 = Clock::now();
  const bool all_active = options.active.empty();
  std::vector<geometry::PlacedMesh> placed(n);
  std::vector<geometry::Box3> active_boxes;
  double context = 0.0;
  auto in_context = [&](const geometry::Box3& b) {
    return std::any_of(active_boxes.begin(), active_boxes.end(), [&](const geometry::Box3& a) {
      return b.distance(a) <= context;
    });
  };
  std::vector<char> near(n, all_active ? 1 : 0);
  if (!all_active) {
    for (int j = 0; j < n; ++j) {
      if (!options.active[j]) continue;
      const ObjectState& o = state.objects[j];
      placed[j] = placed_object(problem, o);
      active_boxes.push_back(placed[j].box);
      context = std::max(context, kContextReach * problem.shapes[o.shape].radius);
    }
    for (int j = 0; j < n; ++j) near[j] = options.active[j] || in_context(ball_box(problem, state.objects[j]));
  }
  in_arena(params.threads, [&] {
    tbb::parallel_for(0, n, [&](int j) {
      if (near[j] && placed[j].points.empty()) placed[j] = placed_object(problem, state.objects[j]);
    });
  });
  const double seconds_placed = since(t0);
  for (const geometry::PlacedMesh& m : placed) st.placed += !m.points.empty();

  // 1. Samples of every object's level of detail, in world coordinates.
  t0 = Clock::now();
  std::vector<const std::vector<Vec3>*> rest(n);
  std::vector<std::vector<Vec3>> with_contacts(n);
  std::vector<int> lod_count(n, 0);
  std::vector<int> first(n + 1, 0);
  double spacing_sum = 0.0;
  static const std::vector<Vec3> kNoSamples;
  for (int j = 0; j < n; ++j) {
    const ObjectState& o = state.objects[j];
    const Shape& shape = problem.shapes[o.shape];
    if (!all_active && !options.active[j] && (!near[j] || !in_context(placed[j].box))) {
      rest[j] = &kNoSamples;  // far from every solved object: out of the tetrahedralization
      first[j + 1] = first[j];
      continue;
    }
    int level = static_cast<int>(shape.lod_samples.size()) - 1;
    if (!options.finest_lod) {
      const double ratio = geometry::lod_edge_ratio(std::min(o.pose.scale, 1.0), params.lod.alpha, params.lod.beta);
      level = std::clamp(geometry::choose_lod_level(shape.lods, ratio), 0, level);
    }
    rest[j] = &shape.lod_samples[level];
    lod_count[j] = static_cast<int>(rest[j]->size());
    if (!o.contacts.empty()) {  // the level's samples, then where the guard saw contact
      with_contacts[j] = *rest[j];
      for (const Contact& c : o.contacts) with_contacts[j].push_back(c.rest_point);
      rest[j] = &with_contacts[j];
    }
    first[j + 1] = first[j] + static_cast<int>(rest[j]->size());
    spacing_sum += params.growth.sample_spacing * shape.radius * o.pose.scale;
  }
  const std::size_t object_samples = static_cast<std::size_t>(first[n]);
  std::vector<Vec3> wall = container_sites(problem, params.growth.container_sample_spacing * spacing_sum / n,
                                           object_samples);
  if (!all_active) {
    geometry::Box3 site;
    wall.erase(std::remove_if(wall.begin(), wall.end(),
                              [&](const Vec3& w) {
                                site.lo = site.hi = w;
                                return !in_context(site);
                              }),
               wall.end());
  }
  const int base = static_cast<int>(wall.size());
  std::vector<Vec3> points(wall.size() + object_samples);
  std::vector<int> labels(points.size(), 0);
  std::copy(wall.begin(), wall.end(), points.begin());
  std::vector<std::vector<Vec3>> u(n);  // R·(v − c0) of each sample
  tbb::parallel_for(0, n, [&](int j) {
    const ObjectState& o = state.objects[j];
    const Vec3& c0 = problem.shapes[o.shape].centroid;
    const std::vector<Vec3>& v = *rest[j];
    u[j].resize(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      u[j][i] = o.pose.rotation * (v[i] - c0);
      points[base + first[j] + i] = o.pose.position + o.pose.scale * u[j][i];
      labels[base + first[j] + i] = j + 1;
    }
  });
  st.points = static_cast<int>(points.size());
  st.seconds_samples = since(t0);

  // 2. Delaunay tetrahedralization of the labelled sites, then CAT constraints.
  t0 = Clock::now();
  geometry::TetrahedralizeParams tp;
  tp.jitter = params.growth.jitter;
  tp.seed = params.seed;
  auto tets = geometry::tetrahedralize(std::move(points), std::move(labels), tp);
  st.seconds_tetrahedralize = since(t0);
  if (!tets) {
    st.tetrahedralize_failed = true;
    observer.on_message("growth: tetrahedralization failed, iteration skipped: " + tets.error().message);
    st.seconds_total = since(t_start);
    return state;
  }
  st.tets = static_cast<int>(tets->tets.size());
  // Interrupted (signal, time limit): the input state is intersection-free;
  // what follows would only be thrown away.
  if (observer.interrupted()) {
    st.seconds_total = since(t_start);
    return state;
  }
  t0 = Clock::now();
  const geometry::PointConstraints pc = geometry::cat_point_constraints(*tets);
  st.seconds_constraints = since(t0);

  // Near a neighbour, a sample gets the plane halfway to the neighbour's
  // true surface instead of the CAT facets toward it (see kNeighbourReach),
  // asked of its shape's rest surface (nearby_surface_points): a tree of
  // every placed copy at every step was 47 % of a full-resolution bunny run.
  st.seconds_constraints += seconds_placed;

  // 3. Every object's program, in parallel; each solve depends only on its
  // own inputs, so the result does not depend on scheduling.
  t0 = Clock::now();
  // Every object is solved, also those at the barrier (Algorithm 1 applies
  // T(b/s, θ, t)): the largest copy's θ and t centre the object in its cell.
  // Measured on eight cubes in a box of 1.04: 2 of 8 at full size when
  // objects at their cap kept still; with this and the exact wall and
  // neighbour planes below, 8 of 8 for every orientation seed tried.
  State proposed = state;
  std::vector<long> counts(n, 0), evals(n, 0);
  std::vector<double> fractions(n, 1.0);
  in_arena(params.threads, [&] {
    tbb::parallel_for(0, n, [&](int j) {
      if (!all_active && !options.active[j]) return;  // holds still: `proposed` keeps its pose
      if (observer.interrupted()) return;
      const ObjectState& o = state.objects[j];
      const Shape& shape = problem.shapes[o.shape];
      GrowthNlpProblem pr;
      pr.samples = std::move(u[j]);
      pr.scale = o.pose.scale;
      pr.rotation = o.pose.rotation;
      pr.position = o.pose.position;
      pr.f_cap = cap / o.pose.scale;
      if (o.pose.scale >= cap * (1.0 - kCapTolerance)) pr.drift = options.drift;
      pr.f_max = std::min(std::max(pr.f_cap, 1.0) * kSolverReach, std::numeric_limits<double>::max());
      pr.max_rotation = params.growth.max_rotation;
      pr.rotation_axes = turn_axes(shape.rotation);
      pr.max_evaluations = params.growth.max_nlp_evaluations;
      pr.length_scale = std::max(shape.radius * o.pose.scale, 1e-300);
      pr.observer = &observer;
      const int lo = base + first[j], hi = base + first[j + 1];
      if (static_cast<std::size_t>(hi) < pc.offsets.size()) {
        pr.constraints.reserve(pc.offsets[hi] - pc.offsets[lo]);
        const double reach = options.cdt_cells ? kCdtNeighbourReach : kNeighbourReach;
        SampleContext ctx{problem, pc, placed, state.objects,
                          kWallReach * shape.radius * o.pose.scale + problem.asked_wall_clearance(),
                          reach * shape.radius * o.pose.scale + problem.asked_clearance(),
                          options.cdt_cells ? kCdtGapShare : 0.5, {}, {},
                          problem.solver_clearance(), problem.solver_wall_clearance()};
        for (int p = lo; p < hi; ++p) {
          const int i = p - lo;
          const int contact_index = i - lod_count[j];
          const Contact* contact = contact_index >= 0 ? &o.contacts[contact_index] : nullptr;
          if (contact && !(contact->age < params.growth.contact_life && contact->normal.squaredNorm() > 0))
            contact = nullptr;
          add_sample_constraints(ctx, p, i, o.pose.position + o.pose.scale * pr.samples[i], contact, pr.length_scale,
                                 pr.constraints);
        }
      }
      counts[j] = static_cast<long>(pr.constraints.size());
      GrowthNlpResult res = solve_growth_nlp(pr);
      evals[j] = res.evaluations;
      fractions[j] = res.step_fraction;
      geometry::ScaledPose pose = res.pose;
      pose.rotation = restrict_rotation(pose.rotation, shape.rotation);  // exact zeros for z-only turns
      // Algorithm 1: s·f is capped at the barrier; snap to it when within
      // round-off so that "at full size" means scale == 1 exactly.
      // (An object above the barrier — hole filling starts the schedule
      // below its neighbours — keeps its scale: the applied f is at least 1.)
      if (pose.scale >= cap * (1.0 - kCapTolerance) && pose.scale <= cap * (1.0 + kCapTolerance)) pose.scale = cap;
      proposed.objects[j].pose = pose;
    });
  });
  st.solved = all_active ? n : static_cast<int>(std::count(options.active.begin(), options.active.end(), 1));
  for (long c : counts) st.constraints += c;
  for (long e : evals) st.nlp_evaluations += e;
  for (double f : fractions) st.min_step_fraction = std::min(st.min_step_fraction, f);
  st.seconds_nlp = since(t0);
  if (observer.interrupted()) {  // some programs were cut short or skipped: the step is dropped
    st.seconds_total = since(t_start);
    return state;
  }

  // 4. Exact guard: back off whatever the vertex constraints let through.
  t0 = Clock::now();
  GuardStats gs;
  State out;
  in_arena(params.threads, [&] {
    out = guard_step(problem, state, proposed, params.growth.backoff_halvings, &gs, &observer);
  });
  // Contacts age; those the guard just found (appended or renewed) start at 0.
  for (int j = 0; j < n; ++j)
    for (std::size_t c = 0; c < out.objects[j].contacts.size(); ++c)
      if (c < state.objects[j].contacts.size() && out.objects[j].contacts[c].age == state.objects[j].contacts[c].age)
        ++out.objects[j].contacts[c].age;
  st.backed_off = gs.backed_off;
  st.contacts = gs.contacts;
  st.guard_checks = gs.checks;
  st.guard_screened = gs.screened;
  st.reverted = gs.reverted;
  st.seconds_guard = since(t0);
  for (int j = 0; j < n; ++j) {
    const double gain = out.objects[j].pose.scale / state.objects[j].pose.scale - 1.0;
    if (gain > 0.0) ++st.grown;
    st.max_scale_gain = std::max(st.max_scale_gain, gain);
  }
  st.seconds_total = since(t_start);
  return out;
}

State grow_iteration(const Problem& problem, const State& state, double barrier, const Params& params,
                     Observer& observer, GrowthStats* stats, const std::vector<char>& active) {
  GrowthStepOptions options;
  options.barrier = std::min(barrier, 1.0);
  options.active = active;
  return grow_step(problem, state, options, params, observer, stats);
}

State continuous_growth(const Problem& problem, const State& state, const Params& params, Observer& observer,
                        double from_scale, const std::vector<char>& active) {
  State cur = state;
  if (cur.objects.empty()) return cur;
  const double step = params.growth.barrier_step > 0.0 ? params.growth.barrier_step : 0.1;
  std::vector<double> barriers;
  for (int k = 1;; ++k) {
    const double b = std::min(1.0, k * step);
    barriers.push_back(b);
    if (b >= 1.0) break;
  }
  auto grows = [&](std::size_t j) { return active.empty() || active[j]; };
  double max_scale = from_scale;
  if (max_scale < 0.0)
    for (std::size_t j = 0; j < cur.objects.size(); ++j)
      if (grows(j)) max_scale = std::max(max_scale, cur.objects[j].pose.scale);
  std::size_t start = 0;
  while (start + 1 < barriers.size() && barriers[start] <= max_scale * (1.0 + kCapTolerance)) ++start;

  for (std::size_t k = start; k < barriers.size(); ++k) {
    const double b = barriers[k];
    auto all_reached = [&] {
      for (std::size_t j = 0; j < cur.objects.size(); ++j)
        if (grows(j) && cur.objects[j].pose.scale < b * (1.0 - kCapTolerance)) return false;
      return true;
    };
    if (all_reached()) continue;
    // The last barrier decides what is kept: objects still growing there get
    // more iterations, until progress stalls (no new full-size object and
    // under 0.1 % relative coverage gain over kPatience iterations, or no new
    // full-size object over kFullSizePatience iterations).
    const bool last = k + 1 == barriers.size();
    const int iterations = last ? std::max(params.growth.iterations_per_barrier, params.growth.final_iterations)
                                : params.growth.iterations_per_barrier;
    std::vector<std::pair<int, double>> history;  // (full size, coverage) after each iteration
    for (int it = 0; it < iterations; ++it) {
      GrowthStats gs;
      State next = grow_iteration(problem, cur, b, params, observer, &gs, active);
      bool moved = false;
      for (std::size_t j = 0; j < cur.objects.size() && !moved; ++j) {
        const auto& a = cur.objects[j].pose;
        const auto& c = next.objects[j].pose;
        moved = a.scale != c.scale || a.rotation != c.rotation || a.position != c.position;
      }
      cur = std::move(next);
      Progress pg = progress_of(problem, cur, "growth", b, it + 1, observer);
      pg.detail = describe(gs);
      observer.progress(pg);
      if (observer.should_stop()) return cur;
      // Deterministic iterations: an unchanged state would repeat itself.
      if (!moved || all_reached()) break;
      history.emplace_back(pg.full_size, pg.coverage);
      if (last && it >= params.growth.iterations_per_barrier && int(history.size()) > kPatience) {
        const auto& then = history[history.size() - 1 - kPatience];
        if (pg.full_size == then.first && pg.coverage < then.second * 1.001) break;
      }
      if (last && it >= params.growth.iterations_per_barrier && int(history.size()) > kFullSizePatience &&
          pg.full_size == history[history.size() - 1 - kFullSizePatience].first)
        break;
    }
  }
  return cur;
}

}  // namespace ipack::engine
