#include "engine/combinatorial/suitability.h"

#include "engine/continuous/growth.h"
#include "engine/continuous/initial_placement.h"
#include "engine/continuous/orientation_choice.h"
#include "engine/continuous/overlap_guard.h"

#include <algorithm>
#include <cmath>

namespace ipack::engine {
namespace {

// Start size: the newcomer's bounding radius is this fraction of the leaving
// object's current one ("shrink object B' and translate it to the centre").
constexpr double kStartFraction = 0.5;
// Start-pose halvings before a trial counts as failed.
constexpr int kMaxStartHalvings = 6;
// A ranked orientation starts at this share of the largest scale free there
// (room to turn), as hole filling's newcomers do.
constexpr double kStartMargin = 0.9;
// Ranked orientations whose free scales differ by less than this (relative)
// are taken for symmetric copies of one another: one of them is tried.
constexpr double kDistinctScale = 1e-3;

// The orientations the trials start in: of the shape's symmetry-aware
// orientations (orientation_choice.h), those free at the largest scales at
// the leaving object's centre, one per distinct scale, best first.
std::vector<OrientationScore> start_orientations(const Problem& problem, const std::vector<ObjectState>& others,
                                                 const ObjectState& newcomer, double lowest, int trials,
                                                 geometry::Rng& rng) {
  const FreeSpace space(problem, others);
  const std::vector<Mat3> candidates = orientation_candidates(problem, problem.shapes[newcomer.shape], 0, rng);
  const std::vector<OrientationScore> ranked =
      rank_orientations(space, newcomer, candidates, lowest, 1.0, static_cast<std::size_t>(4 * trials));
  std::vector<OrientationScore> distinct;
  for (const OrientationScore& o : ranked) {
    if (!distinct.empty() && o.scale > distinct.back().scale * (1.0 - kDistinctScale)) continue;
    distinct.push_back(o);
    if (static_cast<int>(distinct.size()) >= trials) break;
  }
  return distinct;
}

}  // namespace

Fit suitability(const Problem& problem, const State& state, int slot, int candidate, int trials, std::uint64_t seed,
                const Params& params, Observer& observer) {
  Fit best;
  best.object.candidate = candidate;
  best.object.shape = problem.candidates[candidate];
  const ObjectState& leaving = state.objects[slot];
  const Shape& shape = problem.shapes[best.object.shape];
  const double leaving_radius = problem.shapes[leaving.shape].radius * leaving.pose.scale;
  const double step = params.growth.barrier_step > 0.0 ? params.growth.barrier_step : 0.1;
  std::vector<ObjectState> others = state.objects;  // what the newcomer must clear
  others.erase(others.begin() + slot);
  geometry::Rng rng(seed);
  const double start_scale = std::min(1.0, kStartFraction * leaving_radius / shape.radius);
  ObjectState newcomer = best.object;
  newcomer.pose.position = leaving.pose.position;
  const std::vector<OrientationScore> starts = start_orientations(
      problem, others, newcomer, start_scale * std::ldexp(1.0, -kMaxStartHalvings), std::max(1, trials), rng);
  for (int trial = 0; trial < std::max(1, trials); ++trial) {
    State cell = state;
    ObjectState& b = cell.objects[slot];
    b = newcomer;
    if (trial < static_cast<int>(starts.size())) {  // a ranked orientation, free at its scale
      b.pose.rotation = starts[trial].rotation;
      b.pose.scale = std::min(1.0, kStartMargin * starts[trial].scale);
      if (!pose_is_free(problem, b, others, others.size())) b.pose.scale = starts[trial].scale;
    } else {  // then random turns
      b.pose.rotation = random_turn(shape.rotation, rng, M_PI);
      b.pose.scale = start_scale;
    }
    int halvings = 0;
    while (!pose_is_free(problem, b, others, others.size()) && halvings < kMaxStartHalvings) {
      b.pose.scale *= 0.5;
      ++halvings;
    }
    if (halvings >= kMaxStartHalvings) continue;
    GrowthStepOptions options;
    options.cdt_cells = true;
    options.active.assign(cell.objects.size(), 0);
    options.active[slot] = 1;
    // One growth step per barrier, as Algorithm 2; at the last barrier more
    // steps while the object still grows (one step rarely closes the last
    // per mille, and "nearly 1" does not count as full size).
    for (int k = 1;; ++k) {
      options.barrier = std::min(1.0, k * step);
      if (options.barrier <= cell.objects[slot].pose.scale && options.barrier < 1.0) continue;
      cell = grow_step(problem, cell, options, params, observer);
      if (options.barrier >= 1.0 || observer.should_stop()) break;
    }
    for (int it = 1; it < params.growth.iterations_per_barrier && cell.objects[slot].pose.scale < 1.0 &&
                     !observer.should_stop();
         ++it) {
      const double before = cell.objects[slot].pose.scale;
      cell = grow_step(problem, cell, options, params, observer);
      if (!(cell.objects[slot].pose.scale > before)) break;
    }
    if (cell.objects[slot].pose.scale > best.scale) {
      best.scale = cell.objects[slot].pose.scale;
      best.object = cell.objects[slot];
    }
    if (best.scale >= 1.0 || observer.should_stop()) break;
  }
  return best;
}

}  // namespace ipack::engine
