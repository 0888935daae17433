#include "engine/fill/fill_layout.h"

#include "engine/combinatorial/enlargement.h"
#include "engine/fill/field_holes.h"
#include "engine/fill/near_insertion.h"
#include "engine/fill/placed_scene.h"
#include "engine/fill/probe_holes.h"
#include "engine/object_geometry.h"
#include "engine/rotation_mode.h"
#include "engine/work_units.h"
#include "geometry/random.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace ipack::engine {
namespace {

// Largest holes are measured up to this many times the largest candidate's
// bounding radius: a larger one takes it at any turn anyway.
constexpr double kHoleCap = 1.5;
// Neighbours of a growing newcomer: objects whose box comes this close
// (times its bounding radius, plus the hole's) to the hole's centre.
constexpr double kGrowthReach = 1.5;
// Growth starts at this share of the largest free scale found (room to turn),
// and only when that scale is at least kMinGrowthStart: hole filling's
// newcomers that grew alone from less never reached full size (fig10a).
constexpr double kGrowthMargin = 0.9;
constexpr double kMinGrowthStart = 0.6;
constexpr int kBisections = 8;
// Progress lines at most this often.
constexpr double kProgressEvery = 1.0;

double volume_radius(const Shape& shape) { return std::cbrt(3.0 * shape.volume / (4.0 * M_PI)); }

// The unplaced candidates by shape, and the shapes ordered largest first.
struct Pool {
  std::map<int, std::vector<int>> by_shape;  // shape -> candidates, last taken first

  int size() const {
    int n = 0;
    for (const auto& [shape, list] : by_shape) n += static_cast<int>(list.size());
    return n;
  }
  std::vector<int> all() const {
    std::vector<int> out;
    for (const auto& [shape, list] : by_shape) out.insert(out.end(), list.begin(), list.end());
    std::sort(out.begin(), out.end());
    return out;
  }
};

// How a newcomer went in.
enum class Way { kAtOnce, kGrown, kNear };

NearMoveParams near_params(const FillLayoutParams& fill) {
  NearMoveParams near;
  near.reach = fill.near_reach;
  near.max_movers = fill.near_movers;
  near.max_evaluations = fill.near_evaluations;
  near.margin = fill.near_margin;
  return near;
}

class Filler {
 public:
  Filler(const Problem& problem, const FillLayoutParams& fill, const Params& params, Observer& observer,
         PlacedScene& scene, Pool& pool)
      : problem_(problem), fill_(fill), params_(params), observer_(observer), scene_(scene), pool_(pool),
        rng_(fill.seed ^ 0x2545f4914f6cdd1dull), near_(problem, scene, params, near_params(fill), observer) {}

  // The widest size ratio a hole is offered at.
  double widest_ratio() const { return fill_.move_near ? std::max(fill_.size_ratio, fill_.near_size_ratio) : fill_.size_ratio; }

  // The smallest hole radius any unplaced shape is tried in.
  double min_radius() const {
    double r = std::numeric_limits<double>::infinity();
    for (const auto& [shape, list] : pool_.by_shape)
      if (!list.empty()) r = std::min(r, volume_radius(problem_.shapes[shape]) / widest_ratio());
    return r;
  }

  // Shapes worth trying in `hole` at `ratio` (FillLayoutParams::size_ratio), largest first, at most `count`.
  std::vector<int> shapes_for(const Hole& hole, double ratio, int count) const {
    std::vector<int> out;
    for (const auto& [shape, list] : pool_.by_shape)
      if (!list.empty() && volume_radius(problem_.shapes[shape]) <= ratio * hole.radius) out.push_back(shape);
    std::stable_sort(out.begin(), out.end(),
                     [&](int a, int b) { return problem_.shapes[a].volume > problem_.shapes[b].volume; });
    if (static_cast<int>(out.size()) > count) out.resize(count);
    return out;
  }

  // The exact check of a newcomer's pose, counted as work.
  bool checked_free(const ObjectState& o) {
    observer_.add_work(kWorkPerFreeCheck);
    return scene_.is_free(o);
  }

  ObjectState object_at(int shape, const Vec3& centre) const {
    ObjectState o;
    o.shape = shape;
    o.candidate = pool_.by_shape.at(shape).back();
    o.pose.position = centre;
    o.pose.scale = 1.0;
    return o;
  }

  // Full size at the hole's centre, the first of K turns that is free.
  bool fits_at_once(int shape, const Hole& hole, ObjectState* out) {
    ObjectState o = object_at(shape, hole.centre);
    const RotationMode mode = problem_.shapes[shape].rotation;
    const int turns = mode == RotationMode::kNone ? 1 : fill_.turns;
    for (int t = 0; t < turns && !observer_.interrupted(); ++t) {
      o.pose.rotation = random_turn(mode, rng_, M_PI);
      if (checked_free(o)) {
        *out = o;
        return true;
      }
    }
    return false;
  }

  // The largest free scale of `o` at its pose (bisection from `lo`, which must be free).
  double largest_free_scale(ObjectState o, double lo) {
    o.pose.scale = 1.0;
    if (checked_free(o)) return 1.0;
    double hi = 1.0;
    for (int k = 0; k < kBisections; ++k) {
      o.pose.scale = 0.5 * (lo + hi);
      if (checked_free(o)) lo = o.pose.scale;
      else hi = o.pose.scale;
    }
    return lo;
  }

  // The newcomer grows alone in its CDT cell among its neighbours only (a
  // state of those objects and it), from the turn at which it fits largest.
  bool fits_by_growth(int shape, const Hole& hole, ObjectState* out) {
    if (fill_.growth_iterations <= 0) return false;
    const Shape& s = problem_.shapes[shape];
    ObjectState o = object_at(shape, hole.centre);
    const RotationMode mode = s.rotation;
    const double floor_scale = std::min(1.0, 0.5 * hole.radius / s.radius);  // half the hole: free at any turn
    double best = 0.0;
    Mat3 best_turn = Mat3::Identity();
    const int turns = mode == RotationMode::kNone ? 1 : fill_.growth_turns;
    for (int t = 0; t < turns && !observer_.interrupted(); ++t) {
      o.pose.rotation = random_turn(mode, rng_, M_PI);
      o.pose.scale = floor_scale;
      if (!checked_free(o)) continue;
      const double scale = largest_free_scale(o, floor_scale);
      if (scale > best) best = scale, best_turn = o.pose.rotation;
    }
    if (best < kMinGrowthStart || observer_.interrupted()) return false;
    ++growth_attempts;
    o.pose.rotation = best_turn;
    o.pose.scale = best >= 1.0 ? 1.0 : std::max(floor_scale, kGrowthMargin * best);
    if (o.pose.scale >= 1.0) {
      *out = o;
      return true;
    }
    geometry::Box3 around;
    around.extend(hole.centre);
    State local;
    for (int i : scene_.near(around, kGrowthReach * s.radius + hole.radius)) local.objects.push_back(scene_.object(i));
    local.objects.push_back(o);
    const int me = static_cast<int>(local.objects.size()) - 1;
    const State grown = enlarge_group(problem_, local, {me}, fill_.growth_iterations, "fill growth", params_, observer_);
    ObjectState g = grown.objects[me];
    if (g.pose.scale < 1.0) return false;
    g.pose.scale = 1.0;
    g.contacts.clear();
    if (!checked_free(g)) return false;  // the exact check against the exact neighbours decides
    *out = g;
    return true;
  }

  // One hole: the shapes that can work there, at once, then by growth
  // (first pass) or by moving the items near it (near pass, *moved).
  bool fill_hole(const Hole& hole, bool near_pass, ObjectState* placed, Way* way, NearMove* moved) {
    const std::vector<int> shapes = shapes_for(hole, fill_.size_ratio, fill_.shapes_per_hole);
    for (int shape : shapes) {
      if (fits_at_once(shape, hole, placed)) {
        *way = Way::kAtOnce;
        return true;
      }
      if (observer_.interrupted()) return false;
    }
    if (near_pass) return fits_by_moving(hole, placed, way, moved);
    for (int shape : shapes) {
      if (fits_by_growth(shape, hole, placed)) {
        *way = Way::kGrown;
        return true;
      }
      if (observer_.interrupted()) return false;
    }
    return false;
  }

  bool fits_by_moving(const Hole& hole, ObjectState* placed, Way* way, NearMove* moved) {
    for (int shape : shapes_for(hole, widest_ratio(), fill_.near_shapes)) {
      if (observer_.should_stop()) return false;
      if (near_.insert(object_at(shape, hole.centre), hole, rng_, moved)) {
        *placed = moved->newcomer;
        *way = Way::kNear;
        return true;
      }
    }
    return false;
  }

  // `placed` after falling and sliding among the scene's objects (FillLayoutParams::settle).
  ObjectState settled(const ObjectState& placed) {
    return settle(problem_, scene_, placed, {}, fill_.settling, rng_, observer_);
  }

  int growth_attempts = 0;
  int near_attempts() const { return near_.attempts(); }
  int near_settled() const { return near_.settled(); }
  int near_rescued() const { return near_.rescued(); }

 private:
  const Problem& problem_;
  const FillLayoutParams& fill_;
  const Params& params_;
  Observer& observer_;
  PlacedScene& scene_;
  Pool& pool_;
  geometry::Rng rng_;
  NearMover near_;
};

// The items a near insertion moved, in the scene, the result and the hole
// source (which learns where they are now; the room they left stays
// unknown to it, so fewer holes are offered, never wrong ones: every hole
// is measured exactly when it comes up). Returns their indices.
std::vector<int> apply_moves(const NearMove& near, PlacedScene& scene, HoleSource& holes, FillLayoutResult& result) {
  std::vector<int> moved;
  for (const auto& [i, o] : near.moved) {
    scene.move(i, o);
    result.state.objects[i] = o;
    if (i < result.fixed) result.moved[i] = 1;
    holes.on_added(i);
    moved.push_back(i);
  }
  return moved;
}

}  // namespace

FillLayoutResult fill_layout(const Problem& problem, const std::vector<ObjectState>& fixed,
                             const std::vector<geometry::RigidTransform>& fixed_poses, const std::vector<int>& unplaced,
                             const FillLayoutParams& fill, const Params& params, FillObserver& observer) {
  return fill_layout(problem, fixed, fixed_poses, unplaced, fill, params, observer,
                     [&](const FillProgress& p) { observer.on_fill_progress(p); });
}

FillLayoutResult fill_layout(const Problem& problem, const std::vector<ObjectState>& fixed,
                             const std::vector<geometry::RigidTransform>& fixed_poses, const std::vector<int>& unplaced,
                             const FillLayoutParams& fill, const Params& params, Observer& observer,
                             const std::function<void(const FillProgress&)>& progress) {
  FillLayoutResult result;
  result.fixed = static_cast<int>(fixed.size());
  result.moved.assign(fixed.size(), 0);
  result.state.objects = fixed;
  const double start = observer.seconds();

  Pool pool;
  for (int c : unplaced) pool.by_shape[problem.candidates[c]].push_back(c);
  for (auto& [shape, list] : pool.by_shape) std::sort(list.rbegin(), list.rend());  // smallest index taken first
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (const auto& [shape, list] : pool.by_shape) {
    largest = std::max(largest, problem.shapes[shape].radius);
    smallest = std::min(smallest, problem.shapes[shape].radius);
  }
  double cell = largest;
  for (const ObjectState& o : fixed) cell = std::max(cell, problem.shapes[o.shape].radius);
  PlacedScene scene(problem, 2.0 * cell);
  scene.add_all(fixed, fixed_poses);
  if (pool.by_shape.empty()) {
    result.seconds_holes = observer.seconds() - start;
    return result;
  }
  std::unique_ptr<HoleSource> holes;
  if (fill.holes == HoleSourceKind::kField) {
    FieldHoleParams field;
    field.voxel = fill.field_voxel * smallest;
    field.max_radius = kHoleCap * largest;
    holes = make_field_holes(problem, scene, field);
  } else {
    ProbeHoleParams probe;
    probe.spacing = fill.probe_spacing * smallest;
    probe.max_radius = kHoleCap * largest;
    probe.seed = fill.seed;
    holes = make_probe_holes(problem, scene, probe);
  }
  Filler filler(problem, fill, params, observer, scene, pool);
  result.holes_found = static_cast<int>(holes->holes(filler.min_radius(), std::numeric_limits<int>::max()).size());
  result.seconds_holes = observer.seconds() - start;

  const double loop_start = observer.seconds();
  double last_insertion = loop_start, last_progress = -1e9;
  // With move_near, the holes that took nothing with every item held are
  // tried again by moving items once the held pass has none left: a
  // relaxation costs ~70 exact checks' work, which would otherwise go to
  // relaxations in holes while others still take a newcomer as they are
  // (demo filled with cubes of 0.06 at --work-limit 3000: 262 inserted
  // with relaxations in turn, 268 without any).
  std::vector<Hole> deferred;
  std::size_t next_deferred = 0;
  bool near_pass = false;
  auto report = [&](bool force) {
    const double now = observer.seconds();
    if (!force && now - last_progress < kProgressEvery) return;
    last_progress = now;
    FillProgress p;
    p.inserted = static_cast<int>(result.insertions.size());
    p.holes_tried = result.holes_tried;
    p.unplaced = pool.size();
    p.fixed = result.fixed;
    p.volume_added = result.volume_added;
    p.seconds = now - loop_start;
    p.near_pass = near_pass;
    if (pool.size() == 0) p.holes_left = 0;
    else if (near_pass) p.holes_left = static_cast<int>(deferred.size() - next_deferred);
    else p.holes_left = static_cast<int>(holes->holes(filler.min_radius(), std::numeric_limits<int>::max()).size());
    p.rate = p.seconds > 0.0 ? p.inserted / p.seconds : 0.0;
    const double per_hole = p.holes_tried > 0 ? p.seconds / p.holes_tried : -1.0;
    p.eta = per_hole >= 0.0 ? per_hole * p.holes_left : -1.0;
    progress(p);
  };
  report(true);
  while (pool.size() > 0 && !observer.should_stop()) {
    Hole hole;
    if (!near_pass) {
      hole = holes->next(filler.min_radius());
      if (!(hole.radius > 0.0)) {
        if (!fill.move_near || deferred.empty()) break;
        near_pass = true;
        continue;
      }
    } else {
      if (next_deferred >= deferred.size()) break;
      hole = deferred[next_deferred++];
      hole.radius = scene.free_radius(hole.centre, kHoleCap * largest);  // newcomers and moves since may have narrowed it
      if (hole.radius < filler.min_radius()) continue;
    }
    ++result.holes_tried;
    ObjectState placed;
    Way way = Way::kAtOnce;
    NearMove near;
    if (!filler.fill_hole(hole, near_pass, &placed, &way, &near)) {
      if (observer.interrupted()) break;
      if (!near_pass) {
        holes->reject(hole);
        if (fill.move_near) deferred.push_back(hole);
      }
      report(false);
      continue;
    }
    if (fill.settle && way != Way::kNear) placed = filler.settled(placed);
    std::vector<int>& list = pool.by_shape[placed.shape];
    list.pop_back();
    if (list.empty()) pool.by_shape.erase(placed.shape);
    std::vector<int> moved;
    if (way == Way::kNear) moved = apply_moves(near, scene, *holes, result);
    result.state.objects.push_back(placed);
    holes->on_added(scene.add(placed));
    const double now = observer.seconds();
    result.insertions.push_back({placed.candidate, now - last_insertion, hole.radius, way == Way::kGrown,
                                 way == Way::kNear, moved});
    last_insertion = now;
    result.volume_added += problem.shapes[placed.shape].volume;
    report(false);
  }
  result.state.unplaced = pool.all();
  result.growth_attempts = filler.growth_attempts;
  result.near_attempts = filler.near_attempts();
  result.near_settled = filler.near_settled();
  result.near_rescued = filler.near_rescued();
  result.seconds_inserting = observer.seconds() - loop_start;
  result.stop_reason = observer.stop_reason();
  report(true);
  return result;
}

std::string fill_summary(const FillLayoutResult& result) {
  int grown = 0, near = 0;
  for (const InsertionRecord& r : result.insertions) grown += r.grown, near += r.near;
  const int inserted = static_cast<int>(result.insertions.size());
  std::string out = std::to_string(inserted) + " inserted (" + std::to_string(inserted - grown - near) + " at once, " +
                    std::to_string(grown) + " grown in " + std::to_string(result.growth_attempts) + " growth attempts";
  if (result.near_attempts > 0)
    out += ", " + std::to_string(near) + " by moving items in " + std::to_string(result.near_attempts) + " tries";
  return out + "), " + std::to_string(result.holes_tried) + " holes tried";
}

geometry::RigidTransform item_pose(const Problem& problem, const FillLayoutResult& result,
                                   const std::vector<geometry::RigidTransform>& fixed_poses, std::size_t j) {
  if (j < fixed_poses.size() && !(j < result.moved.size() && result.moved[j])) return fixed_poses[j];
  const ObjectState& o = result.state.objects[j];
  return o.pose.rigid(problem.shapes[o.shape].centroid);
}

ValidationReport certify_fill(const Problem& problem, FillLayoutResult& result,
                              const std::vector<geometry::RigidTransform>& fixed_poses, const ValidateOptions& options,
                              int* dropped) {
  *dropped = 0;
  for (;;) {
    std::vector<ValidateItem> items;
    for (std::size_t j = 0; j < result.state.objects.size(); ++j) {
      const ObjectState& o = result.state.objects[j];
      const Shape& shape = problem.shapes[o.shape];
      items.push_back({&shape.mesh, item_pose(problem, result, fixed_poses, j), shape.volume, RotationMode::kFree});
    }
    ValidationReport report = validate_items(problem.container, items, options);
    if (report.certified) return report;
    std::vector<int> blame(items.size(), 0);
    for (const Violation& v : report.violations) {
      if (v.item_a >= result.fixed) ++blame[v.item_a];
      if (v.item_b >= result.fixed) ++blame[v.item_b];
    }
    const auto worst = std::max_element(blame.begin(), blame.end());
    if (worst == blame.end() || *worst == 0) return report;  // only fixed items are blamed
    const std::size_t j = static_cast<std::size_t>(worst - blame.begin());
    const ObjectState gone = result.state.objects[j];
    result.state.objects.erase(result.state.objects.begin() + static_cast<long>(j));
    result.state.unplaced.push_back(gone.candidate);
    std::sort(result.state.unplaced.begin(), result.state.unplaced.end());
    result.volume_added -= problem.shapes[gone.shape].volume;
    for (auto it = result.insertions.begin(); it != result.insertions.end(); ++it)
      if (it->candidate == gone.candidate) {
        result.insertions.erase(it);
        break;
      }
    ++*dropped;
  }
}

}  // namespace ipack::engine
