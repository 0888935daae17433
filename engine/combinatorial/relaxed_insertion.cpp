#include "engine/combinatorial/relaxed_insertion.h"

#include "engine/combinatorial/hole_filling.h"
#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/continuous/initial_placement.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "engine/work_units.h"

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

// One relaxation of `trial`, every object moving: the relaxed state when it
// settles and the exact test finds no crossing. Reports the attempt, with
// the progress of `trial` when kept and of `before` (the state the attempt
// started from) when not.
std::optional<State> relax_and_check(const Problem& problem, const State& before, const State& trial,
                                     const OverlapRelaxation& relaxation, const Params& params, Observer& observer,
                                     int attempt, const std::string& what, double start_energy) {
  const std::vector<char> movable(trial.objects.size(), 1);
  const RelaxationResult relaxed = relaxation.relax(trial, movable, params.relax.max_evaluations, &observer);
  // Interrupted (signal, time limit): the exact test is skipped and the attempt fails.
  const bool kept =
      relaxed.settled && !observer.interrupted() && conflicting_objects(problem, relaxed.state, movable).empty();
  Progress pg = progress_of(problem, kept ? relaxed.state : before, "relaxation", 0.0, attempt, observer);
  char detail[240];
  std::snprintf(detail, sizeof detail, "%s, start energy %.3g, after %d evaluations %.3g (deepest %.3g)%s",
                what.c_str(), start_energy, relaxed.evaluations, relaxed.energy, relaxed.deepest,
                kept ? ": kept" : relaxed.settled ? ": but objects cross exactly" : ": overlap left");
  pg.detail = detail;
  observer.on_progress(pg);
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
    std::optional<State> relaxed =
        relax_and_check(problem, cur, trial, relaxation, params, observer, ++attempt, what, relaxation.energy(trial));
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

// `state` with a candidate of `shape` at full size at the hole's centre, at
// the least overlapping of params.relax.turns random turns (its energy in
// *start_energy).
State with_newcomer(const Problem& problem, const State& state, int shape, const Hole& hole,
                    const OverlapRelaxation& relaxation, const Params& params, geometry::Rng& rng,
                    Observer& observer, double* start_energy) {
  State trial = state;
  const auto pick = std::find_if(trial.unplaced.begin(), trial.unplaced.end(),
                                 [&](int c) { return problem.candidates[c] == shape; });
  ObjectState newcomer;
  newcomer.candidate = *pick;
  newcomer.shape = shape;
  newcomer.pose.position = hole.centre;
  trial.unplaced.erase(pick);
  trial.objects.push_back(newcomer);
  double best = std::numeric_limits<double>::infinity();
  Mat3 best_turn = Mat3::Identity();
  for (int t = 0; t < params.relax.turns; ++t) {
    trial.objects.back().pose.rotation = random_turn(problem.shapes[shape].rotation, rng, M_PI);
    observer.add_work(kWorkPerRelaxEvaluation);
    const double e = relaxation.energy(trial);
    if (e < best) best = e, best_turn = trial.objects.back().pose.rotation;
  }
  trial.objects.back().pose.rotation = best_turn;
  *start_energy = best;
  return trial;
}

}  // namespace

State insert_by_relaxation(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  const bool stalled = std::any_of(state.objects.begin(), state.objects.end(),
                                   [](const ObjectState& o) { return o.pose.scale < 1.0; });
  if (params.relax.attempts <= 0 || observer.should_stop() || (!stalled && state.unplaced.empty())) return state;
  const OverlapRelaxation relaxation(problem, params.relax.voxels_per_radius, params.relax.sample_spacing,
                                     params.relax.margin, &observer);
  if (!relaxation.ready()) return state;  // interrupted while building its grids
  int attempt = 0;
  State cur = restore_stalled(problem, state, relaxation, params, observer, attempt);

  geometry::Rng rng(params.seed ^ 0x2545f4914f6cdd1dull);
  std::vector<Hole> holes;
  bool holes_stale = true;
  int failures = 0, inserted = 0;
  // Successive failures try the next smaller shape, then wrap around.
  std::size_t shape_cursor = 0;
  // With a time or work limit, hole filling gets a share of what is left:
  // on dense scenes (fig12's cubes) its growth-based rounds place what
  // relaxation cannot.
  const StageBudget budget = observer.share_of_rest(params.relax.time_share);
  while (!cur.unplaced.empty() && failures < params.relax.attempts && !observer.should_stop() &&
         !observer.exhausted(budget)) {
    if (holes_stale) {
      observer.add_work(kWorkPerGrowthStep);
      holes = find_holes(problem, cur, params.fill.probes, params.seed + 104729ull * (attempt + 1ull), 0.0, kHoles);
      holes_stale = false;
    }
    if (holes.empty()) {
      observer.on_message("relaxation: no empty space found");
      break;
    }
    const Hole& hole = holes[failures % holes.size()];
    const std::vector<int> shapes = unplaced_shapes(problem, cur);
    double start_energy = 0.0;
    const State trial = with_newcomer(problem, cur, shapes[shape_cursor % shapes.size()], hole, relaxation, params,
                                      rng, observer, &start_energy);
    char what[64];
    std::snprintf(what, sizeof what, "newcomer in a hole of radius %.4g", hole.radius);
    std::optional<State> relaxed =
        relax_and_check(problem, cur, trial, relaxation, params, observer, ++attempt, what, start_energy);
    if (relaxed) {
      cur = std::move(*relaxed);
      ++inserted;
      failures = 0;
      shape_cursor = 0;
      holes_stale = true;
    } else {
      ++failures;
      ++shape_cursor;
    }
  }
  observer.on_message("relaxation: " + std::to_string(inserted) + " objects inserted");
  return cur;
}

}  // namespace ipack::engine
