#include "engine/combinatorial/relaxed_insertion.h"

#include "engine/combinatorial/hole_filling.h"
#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/continuous/initial_placement.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"

#include <algorithm>
#include <cstdio>
#include <random>

namespace ipack::engine {
namespace {

// Holes taken in turn by successive attempts until one succeeds (then the
// holes are searched again).
constexpr int kHoles = 6;
// A relaxation counts as settled when no sample is deeper than this share
// of the margin inside another surface's margin.
constexpr double kSettled = 0.5;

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

}  // namespace

State insert_by_relaxation(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  State cur = state;
  if (params.relax.attempts <= 0 || cur.unplaced.empty() || observer.should_stop()) return cur;
  const OverlapRelaxation relaxation(problem, params.relax.voxels_per_radius, params.relax.sample_spacing,
                                     params.relax.margin);
  std::mt19937_64 rng(params.seed ^ 0x2545f4914f6cdd1dull);
  std::vector<Hole> holes;
  bool holes_stale = true;
  int failures = 0, kept_count = 0;
  // Successive failures try the next smaller shape, then wrap around.
  std::size_t shape_cursor = 0;
  for (int attempt = 0; !cur.unplaced.empty() && failures < params.relax.attempts && !observer.should_stop();
       ++attempt) {
    if (holes_stale) {
      holes = find_holes(problem, cur, params.fill.probes, params.seed + 104729ull * (attempt + 1), 0.0, kHoles);
      holes_stale = false;
    }
    if (holes.empty()) {
      observer.on_message("relaxation: no empty space found");
      break;
    }
    const Hole& hole = holes[failures % holes.size()];
    const std::vector<int> shapes = unplaced_shapes(problem, cur);
    const int shape = shapes[shape_cursor % shapes.size()];
    int pick = -1;
    for (int c : cur.unplaced)
      if (problem.candidates[c] == shape) {
        pick = c;
        break;
      }

    State trial = cur;
    ObjectState newcomer;
    newcomer.candidate = pick;
    newcomer.shape = shape;
    newcomer.pose.position = hole.centre;
    trial.objects.push_back(newcomer);
    trial.unplaced.erase(std::find(trial.unplaced.begin(), trial.unplaced.end(), pick));
    // The least overlapping of a few random turns starts.
    double best = std::numeric_limits<double>::infinity();
    Mat3 best_turn = Mat3::Identity();
    for (int t = 0; t < params.relax.turns; ++t) {
      trial.objects.back().pose.rotation = random_rotation(rng, M_PI);
      const double e = relaxation.energy(trial);
      if (e < best) best = e, best_turn = trial.objects.back().pose.rotation;
    }
    trial.objects.back().pose.rotation = best_turn;

    const std::vector<char> movable(trial.objects.size(), 1);
    const RelaxationResult relaxed = relaxation.relax(trial, movable, params.relax.max_evaluations);
    bool kept = false;
    // A relaxation that ends pressed a little into the margin is as good:
    // L-BFGS often closes in on zero energy without reaching it.
    const bool settled = relaxed.deepest <= kSettled * relaxation.margin();
    if (settled) {
      const std::vector<int> conflicts = conflicting_objects(problem, relaxed.state, movable);
      kept = conflicts.empty();
    }
    Progress pg = progress_of(problem, kept ? relaxed.state : cur, "relaxation", 1.0, attempt + 1, observer);
    char detail[240];
    std::snprintf(detail, sizeof detail,
                  "hole radius %.4g, start energy %.3g, after %d evaluations %.3g (deepest %.3g)%s", hole.radius, best,
                  relaxed.evaluations, relaxed.energy, relaxed.deepest,
                  kept ? ": kept" : settled ? ": but objects cross exactly" : ": overlap left");
    pg.detail = detail;
    observer.on_progress(pg);
    if (kept) {
      cur = relaxed.state;
      ++kept_count;
      failures = 0;
      shape_cursor = 0;
      holes_stale = true;
    } else {
      ++failures;
      ++shape_cursor;
    }
  }
  observer.on_message("relaxation: " + std::to_string(kept_count) + " objects inserted");
  return cur;
}

}  // namespace ipack::engine
