#include "engine/combinatorial/relaxed_insertion.h"

#include "engine/combinatorial/hole_filling.h"
#include "engine/combinatorial/hole_pool.h"
#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/combinatorial/shape_choice.h"
#include "engine/combinatorial/widening_rounds.h"
#include "engine/continuous/initial_placement.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "engine/work_units.h"
#include "vdb/level_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

namespace ipack::engine {
namespace {

// Holes taken in turn by successive attempts until one succeeds (then the
// holes are searched again).
constexpr int kHoles = 6;
// Holes read from the hole pool: its holes come back unchanged where an
// insertion did not reach, with the shapes that failed in them, so more are
// read for an attempt to find kHoles it has not failed in.
constexpr int kPoolHoles = 2 * kHoles;
// An attempt moves the object it changes and the kMovers objects nearest
// to it (by the gap between their balls); the rest hold still, so that an
// attempt costs what its neighbourhood costs (issue 12 §3). A count, not a
// distance: on small dense scenes the slack must come from the whole
// container (fig12's 64 cubes, seed 1, with the objects within one radius
// moving: 33 of 64 at the work limit against 64 with all moving), and a
// scene of up to kMovers objects moves as a whole as before.
constexpr std::size_t kMovers = 64;
// The margin of an attempt follows the free space around the object it
// changes (issue 11 §3): this share of the mean gap between surfaces in the
// ball of kFreeSpaceReach bounding radii around it, between
// kMinMarginShare and all of the relaxation's margin (params.relax.margin):
// a margin wider than the room eats the slack a dense scene has.
constexpr double kGapShare = 0.25;
constexpr double kMinMarginShare = 0.25;
constexpr double kFreeSpaceReach = 2.0;
// Lattice points per axis of the container's share of that ball.
constexpr int kFreeSpaceLattice = 8;
// Objects an attempt that changes object j moves (kMovers).
std::vector<char> neighbourhood(const Problem& problem, const State& state, int j) {
  const ObjectState& o = state.objects[j];
  const double r = o.pose.scale * problem.shapes[o.shape].radius;
  std::vector<std::pair<double, int>> gaps;
  for (std::size_t k = 0; k < state.objects.size(); ++k) {
    if (static_cast<int>(k) == j) continue;
    const ObjectState& b = state.objects[k];
    gaps.emplace_back((b.pose.position - o.pose.position).norm() - r - b.pose.scale * problem.shapes[b.shape].radius,
                      static_cast<int>(k));
  }
  const std::size_t keep = std::min(kMovers, gaps.size());
  std::nth_element(gaps.begin(), gaps.begin() + keep, gaps.end());
  std::vector<char> movable(state.objects.size(), 0);
  for (std::size_t k = 0; k < keep; ++k) movable[gaps[k].second] = 1;
  movable[j] = 1;
  return movable;
}

// A shape as the attempt's detail names it: its file name without folders.
std::string shape_label(const Problem& problem, int shape) {
  const std::string& source = problem.shapes[shape].source;
  const std::size_t slash = source.find_last_of('/');
  return slash == std::string::npos ? source : source.substr(slash + 1);
}

// The unplaced candidates' shapes, largest volume first.
std::vector<int> unplaced_shapes(const Problem& problem, const State& state) {
  std::vector<int> shapes;
  for (int c : state.unplaced) shapes.push_back(problem.candidates[c]);
  std::sort(shapes.begin(), shapes.end());
  shapes.erase(std::unique(shapes.begin(), shapes.end()), shapes.end());
  std::stable_sort(shapes.begin(), shapes.end(),
                   [&](int a, int b) { return problem.shapes[a].volume > problem.shapes[b].volume; });
  return shapes;
}

// One relaxation of `trial`, object j and its neighbourhood moving, the
// others holding still: the relaxed state when it settles and the exact
// test finds no crossing of the moved objects. Reports the attempt, with
// the progress of `trial` when kept and of `before` (the state the attempt
// started from) when not.
std::optional<State> relax_and_check(const Problem& problem, const State& before, const State& trial, int j,
                                     const OverlapRelaxation& relaxation,
                                     const Params& params, Observer& observer, int attempt, const std::string& what,
                                     double start_energy) {
  const std::vector<char> movable = neighbourhood(problem, trial, j);
  const double margin = relaxation_margin(problem, trial, j, relaxation.margin());
  const double started = observer.seconds();
  double exact_seconds = 0.0;  // of the exact tests, for the detail
  const WideningOutcome outcome = relax_with_widening(
      relaxation, trial, movable, params.relax.max_evaluations, observer, margin,
      [&](const State& relaxed) {
        const double t = observer.seconds();
        ExactFindings found{crossing_pairs(problem, relaxed, objects_moved(trial, relaxed, j))};
        exact_seconds += observer.seconds() - t;
        return found;
      });
  const double seconds = observer.seconds() - started;
  const RelaxationResult& relaxed = outcome.relaxed;
  const bool kept = outcome.kept;
  const int evaluations = outcome.evaluations, rounds = outcome.rounds;
  Progress pg = progress_of(problem, kept ? relaxed.state : before, "relaxation", 0.0, attempt, observer);
  char detail[560];
  const int moved = static_cast<int>(std::count(movable.begin(), movable.end(), 1));
  char widening[96] = "";
  if (rounds > 0) {
    std::string counts;  // pairs found crossing, per round: "13/4/2/2"
    for (int c : outcome.crossing_per_round) {
      if (!counts.empty()) counts += '/';
      counts += std::to_string(c);
    }
    std::snprintf(widening, sizeof widening, ", %d rounds widening %zu pairs (crossing %s)", rounds,
                  outcome.widened_pairs, counts.c_str());
  }
  std::snprintf(detail, sizeof detail,
                "%s, %d objects moving, margin %.3g, start energy %.3g, after %d evaluations%s %.3g (deepest %.3g), "
                "%.2f s (exact test %.2f s)%s",
                what.c_str(), moved, margin, start_energy, evaluations, widening, relaxed.energy, relaxed.deepest,
                seconds, exact_seconds,
                kept                ? ": kept"
                : relaxed.settled ? ": but objects cross exactly"
                : relaxed.jammed  ? ": overlap left, jammed (a guided round moved it no further)"
                                  : ": overlap left");
  pg.detail = detail;
  observer.progress(pg);
  if (!kept) return std::nullopt;
  return relaxed.state;
}

// Objects below full size, largest first: each at full size where it is,
// every object relaxing around it. Those that cannot be restored leave: they
// would be dropped at the finish, and as unplaced candidates they may go in
// again, elsewhere or turned, in the insertion attempts.
State restore_stalled(const Problem& problem, const State& state, const OverlapRelaxation& relaxation,
                      const Params& params, Observer& observer, int& attempt) {
  State cur = state;
  std::vector<int> stalled;
  for (std::size_t j = 0; j < cur.objects.size(); ++j)
    if (cur.objects[j].pose.scale < 1.0) stalled.push_back(static_cast<int>(j));
  if (stalled.empty()) return cur;
  std::stable_sort(stalled.begin(), stalled.end(),
                   [&](int a, int b) { return cur.objects[a].pose.scale > cur.objects[b].pose.scale; });
  int restored = 0;
  for (int j : stalled) {
    if (observer.should_stop()) break;
    State trial = cur;
    trial.objects[j].pose.scale = 1.0;
    trial.objects[j].contacts.clear();
    char what[64];
    std::snprintf(what, sizeof what, "object %d from scale %.3g to full size", j, cur.objects[j].pose.scale);
    observer.add_work(kWorkPerRelaxEvaluation);
    std::vector<char> changed(trial.objects.size(), 0);
    changed[j] = 1;
    std::optional<State> relaxed = relax_and_check(problem, cur, trial, j, relaxation, params, observer,
                                                   ++attempt, what, relaxation.energy_of(trial, changed));
    if (relaxed) cur = std::move(*relaxed), ++restored;
  }
  State full_size;
  full_size.unplaced = cur.unplaced;
  for (const ObjectState& o : cur.objects) {
    if (o.pose.scale >= 1.0) full_size.objects.push_back(o);
    else full_size.unplaced.push_back(o.candidate);
  }
  std::sort(full_size.unplaced.begin(), full_size.unplaced.end());
  observer.on_message("relaxation: " + std::to_string(restored) + " of " + std::to_string(stalled.size()) +
                      " objects below full size brought to it, the others unplaced");
  return full_size;
}

// A newcomer's start: `state` with a candidate of `shape` at full size at
// the centre of one of the holes offered, at the least overlapping pair of
// hole and turn (params.relax.turns random turns spread over the holes).
struct NewcomerStart {
  State trial;
  int hole = -1;  ///< index into the holes offered
  double energy = 0.0;
};

NewcomerStart with_newcomer(const Problem& problem, const State& state, int shape, const std::vector<Hole>& holes,
                            const std::vector<int>& offered, const OverlapRelaxation& relaxation,
                            const Params& params, geometry::Rng& rng, Observer& observer) {
  NewcomerStart start;
  start.trial = state;
  State& trial = start.trial;
  const auto pick = std::find_if(trial.unplaced.begin(), trial.unplaced.end(),
                                 [&](int c) { return problem.candidates[c] == shape; });
  ObjectState newcomer;
  newcomer.candidate = *pick;
  newcomer.shape = shape;
  trial.unplaced.erase(pick);
  trial.objects.push_back(newcomer);
  start.energy = std::numeric_limits<double>::infinity();
  geometry::ScaledPose best = newcomer.pose;
  // Only the newcomer's terms differ between turns.
  std::vector<char> newcomer_only(trial.objects.size(), 0);
  newcomer_only.back() = 1;
  // params.relax.turns in all, spread over the holes (at least 2 each).
  const int offered_count = std::max<int>(1, static_cast<int>(offered.size()));
  const int turns = std::max(2, (params.relax.turns + offered_count - 1) / offered_count);
  for (int h : offered) {
    trial.objects.back().pose.position = holes[h].centre;
    for (int t = 0; t < turns; ++t) {
      trial.objects.back().pose.rotation = random_turn(problem.shapes[shape].rotation, rng, M_PI);
      observer.add_work(kWorkPerRelaxEvaluation);
      const double e = relaxation.energy_of(trial, newcomer_only);
      if (e < start.energy) start.energy = e, start.hole = h, best = trial.objects.back().pose;
    }
  }
  trial.objects.back().pose = best;
  return start;
}

// The holes an attempt is offered: from the hole pool when a fresh search
// would thin below kFreshProbesPerObject per object (wants_hole_pool; built
// at the first such search, kept for the call with the probe count of that
// moment, or the caller's `pool`),
// else a fresh search. Work: one growth step per params.fill.probes probes
// measured (a fresh search's charge), at least one.
std::vector<Hole> search_holes(const Problem& problem, const State& state, const Params& params, int attempt,
                               HolePool*& pool, std::unique_ptr<HolePool>& own_pool, Observer& observer) {
  const std::uint64_t seed = params.seed + 104729ull * (attempt + 1ull);
  if (!pool && wants_hole_pool(state.objects.size(), params.fill.probes)) {
    own_pool = std::make_unique<HolePool>(problem, kProbesPerObject * static_cast<int>(state.objects.size()), seed);
    pool = own_pool.get();
  }
  if (!pool) {
    observer.add_work(kWorkPerGrowthStep);
    return find_holes(problem, state, params.fill.probes, seed, 0.0, kHoles);
  }
  if (!pool->sync(state, [&] { return observer.interrupted(); })) return {};  // the caller sees the interruption
  const long long searches = static_cast<long long>(pool->last_measured()) / std::max(1, params.fill.probes);
  observer.add_work(kWorkPerGrowthStep * std::max(1LL, searches));
  return pool->holes(0.0, kPoolHoles);
}

}  // namespace

std::vector<char> objects_moved(const State& trial, const State& relaxed, int j) {
  // A rotation the relaxation hands back unmoved differs from its start
  // only by the rounding of its orthonormalization.
  constexpr double kRoundingOnly = 1e-12;
  std::vector<char> moved(relaxed.objects.size(), 0);
  for (std::size_t k = 0; k < relaxed.objects.size(); ++k) {
    const geometry::ScaledPose &a = trial.objects[k].pose, &b = relaxed.objects[k].pose;
    moved[k] = static_cast<int>(k) == j || a.scale != b.scale || a.position != b.position ||
               (a.rotation - b.rotation).cwiseAbs().maxCoeff() > kRoundingOnly;
  }
  return moved;
}

// The free share φ of the ball of kFreeSpaceReach radii around object j
// (lattice points inside the container and outside every object, by the
// shapes' level sets: a point too close to a surface to tell counts half)
// spread over j's surface as it would be in a lattice of such objects: each
// holds φ/(1 − φ) of its volume V free around it, a gap of
// 2·φ/(1 − φ)·V/A between it and a neighbour (cubes of side a: φ/(1 − φ)·a/3).
double relaxation_margin(const Problem& problem, const State& state, int j, double margin) {
  const ObjectState& o = state.objects[j];
  const Shape& shape = problem.shapes[o.shape];
  const double reach = kFreeSpaceReach * o.pose.scale * shape.radius;
  std::vector<int> near;
  for (std::size_t k = 0; k < state.objects.size(); ++k) {
    const ObjectState& b = state.objects[k];
    const double r = reach + b.pose.scale * problem.shapes[b.shape].radius;
    if ((b.pose.position - o.pose.position).squaredNorm() < r * r) near.push_back(static_cast<int>(k));
  }
  double inside = 0.0, free = 0.0;
  const double step = 2.0 * reach / kFreeSpaceLattice;
  for (int x = 0; x < kFreeSpaceLattice; ++x)
    for (int y = 0; y < kFreeSpaceLattice; ++y)
      for (int z = 0; z < kFreeSpaceLattice; ++z) {
        const Vec3 p = o.pose.position + Vec3(x + 0.5, y + 0.5, z + 0.5) * step - Vec3::Constant(reach);
        if ((p - o.pose.position).squaredNorm() > reach * reach) continue;
        if (problem.container_query->side(p) != geometry::Side::kInside) continue;
        inside += 1.0;
        double open = 1.0;
        for (int k : near) {
          const ObjectState& b = state.objects[k];
          const vdb::LevelSet* ls = problem.shapes[b.shape].level_set.get();
          if (!ls) continue;
          const double d = ls->distance_bound(rest_point(problem, b, p));
          if (d < 0.0) open = 0.0;
          else if (d == 0.0) open = std::min(open, 0.5);
          if (open == 0.0) break;
        }
        free += open;
      }
  if (!(inside > 0.0)) return margin;
  const double phi = std::min(free / inside, 0.5);
  const double gap = 2.0 * phi / (1.0 - phi) * o.pose.scale * shape.volume / geometry::surface_area(shape.mesh);
  return std::clamp(kGapShare * gap, kMinMarginShare * margin, margin);
}

RelaxationGrids::RelaxationGrids() = default;
RelaxationGrids::~RelaxationGrids() = default;

const OverlapRelaxation* RelaxationGrids::get(const Problem& problem, const Params& params,
                                              const Observer& observer) {
  const bool same = relaxation_ && relaxation_->ready() && problem_ == &problem &&
                    voxels_per_radius_ == params.relax.voxels_per_radius &&
                    sample_spacing_ == params.relax.sample_spacing && margin_ == params.relax.margin;
  if (!same) {
    relaxation_ = std::make_unique<OverlapRelaxation>(problem, params.relax.voxels_per_radius,
                                                      params.relax.sample_spacing, params.relax.margin, &observer);
    problem_ = &problem;
    voxels_per_radius_ = params.relax.voxels_per_radius;
    sample_spacing_ = params.relax.sample_spacing;
    margin_ = params.relax.margin;
  }
  return relaxation_->ready() ? relaxation_.get() : nullptr;
}

State insert_by_relaxation(const Problem& problem, const State& state, const Params& params, Observer& observer,
                           RelaxationGrids* grids, HolePool* pool) {
  const bool stalled = std::any_of(state.objects.begin(), state.objects.end(),
                                   [](const ObjectState& o) { return o.pose.scale < 1.0; });
  if (params.relax.attempts <= 0 || observer.should_stop() || (!stalled && state.unplaced.empty())) return state;
  RelaxationGrids own;
  const OverlapRelaxation* built = (grids ? grids : &own)->get(problem, params, observer);
  if (!built) return state;  // interrupted while building its grids
  const OverlapRelaxation& relaxation = *built;
  int attempt = 0;
  State cur = restore_stalled(problem, state, relaxation, params, observer, attempt);

  geometry::Rng rng(params.seed ^ 0x2545f4914f6cdd1dull);
  std::vector<Hole> holes;
  bool holes_stale = true;
  std::unique_ptr<HolePool> own_pool;  // when wants_hole_pool (search_holes)
  int failures = 0, inserted = 0;
  // The shape of each attempt: the most volume expected from what its
  // recent attempts gained (shape_choice.h).
  std::vector<double> volumes;
  for (const Shape& s : problem.shapes) volumes.push_back(s.volume);
  ShapeChoice choice(std::move(volumes));
  // The holes each shape failed in: the next attempt of that shape takes
  // the best of the others. A new search keeps the failures in holes it
  // finds again unchanged (the same centre and radius: only the hole pool
  // finds them so, where the insertion did not reach) — on the large bench
  // an unchanged hole was tried again and again by the shape that had
  // jammed in it — and forgets the rest.
  std::vector<std::vector<Hole>> failed_in(problem.shapes.size());
  // With a time or work limit, hole filling gets a share of what is left:
  // on dense scenes (fig12's cubes) its growth-based rounds place what
  // relaxation cannot.
  const StageBudget budget = observer.share_of_rest(params.relax.time_share);
  while (!cur.unplaced.empty() && failures < params.relax.attempts && !observer.should_stop() &&
         !observer.exhausted(budget)) {
    if (holes_stale) {
      holes = search_holes(problem, cur, params, attempt, pool, own_pool, observer);
      if (observer.interrupted()) break;
      holes_stale = false;
      // A fresh search never finds a hole again unchanged: its failures go.
      for (std::vector<Hole>& f : failed_in) {
        if (!pool) f.clear();
        else std::erase_if(f, [&](const Hole& h) { return std::find(holes.begin(), holes.end(), h) == holes.end(); });
      }
    }
    if (holes.empty()) {
      observer.on_message("relaxation: no empty space found");
      break;
    }
    const std::vector<int> shapes = unplaced_shapes(problem, cur);
    const int shape = choice.choose(shapes);
    std::vector<Hole>& failed = failed_in[shape];
    if (failed.size() >= holes.size()) failed.clear();  // every hole tried: offer them all again
    std::vector<int> offered;
    for (int h = 0; h < static_cast<int>(holes.size()); ++h)
      if (static_cast<int>(offered.size()) < kHoles && std::find(failed.begin(), failed.end(), holes[h]) == failed.end())
        offered.push_back(h);
    const NewcomerStart start = with_newcomer(problem, cur, shape, holes, offered, relaxation, params, rng, observer);
    if (start.hole < 0) {  // no turn gave a finite energy: nothing to relax
      ++failures;
      continue;
    }
    char what[160];
    std::snprintf(what, sizeof what, "newcomer %s in a hole of radius %.4g", shape_label(problem, shape).c_str(),
                  holes[start.hole].radius);
    std::optional<State> relaxed =
        relax_and_check(problem, cur, start.trial, static_cast<int>(start.trial.objects.size()) - 1, relaxation,
                        params, observer, ++attempt, what, start.energy);
    choice.record(shape, relaxed.has_value());
    if (relaxed) {
      cur = std::move(*relaxed);
      ++inserted;
      failures = 0;
      holes_stale = true;
    } else {
      failed.push_back(holes[start.hole]);
      ++failures;
    }
  }
  observer.on_message("relaxation: " + std::to_string(inserted) + " objects inserted");
  return cur;
}

}  // namespace ipack::engine
