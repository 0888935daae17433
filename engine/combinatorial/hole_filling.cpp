#include "engine/combinatorial/hole_filling.h"

#include "engine/continuous/growth.h"
#include "engine/continuous/initial_placement.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/regrow.h"
#include "engine/object_geometry.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

namespace ipack::engine {
namespace {

// An object much larger than the hole cannot reach full size there: the
// neighbours are at full size already and only centre themselves. Sizes
// compare by the radius of the ball of the object's volume (the paper
// matches volumes); the hole is the largest empty ball, and the space
// around it (its CDT cell) is larger.
constexpr double kMaxObjectPerHole = 2.0;
// Start size: the object's bounding radius is this fraction of the hole's
// (the paper puts a sphere of half the medial sphere's radius).
constexpr double kStartFraction = 0.5;
// Objects whose bounding box comes this close (times the hole's radius) to
// the hole's centre border the hole: they shrink to make room.
constexpr double kNeighbourhood = 1.5;
// Regrow rounds (engine/continuous/regrow) an insertion may use before it
// counts as failed.
constexpr int kRegrowRounds = 3;
// Start-pose halvings before an insertion counts as failed.
constexpr int kMaxStartHalvings = 6;

double volume_radius(const Shape& shape) { return std::cbrt(3.0 * shape.volume / (4.0 * M_PI)); }

}  // namespace

Hole largest_hole(const Problem& problem, const State& state, int probe_count, std::uint64_t seed,
                  const std::vector<Hole>& exclude) {
  const int n = static_cast<int>(state.objects.size());
  std::vector<geometry::PlacedMesh> placed(n);
  std::vector<std::unique_ptr<geometry::MeshQuery>> query(n);
  tbb::parallel_for(0, n, [&](int j) {
    placed[j] = placed_object(problem, state.objects[j]);
    query[j] = std::make_unique<geometry::MeshQuery>(placed[j]);
  });
  const std::vector<Vec3> probes = interior_samples(problem, probe_count, seed);
  std::vector<double> free(probes.size(), 0.0);
  tbb::parallel_for(0, static_cast<int>(probes.size()), [&](int i) {
    const Vec3& x = probes[i];
    double r = problem.container_query->distance(x);
    for (int j = 0; j < n && r > 0.0; ++j) {
      if (placed[j].box.distance(x) >= r) continue;  // farther than the nearest surface so far
      if (query[j]->side(x) != geometry::Side::kOutside) {
        r = 0.0;  // inside an object
        break;
      }
      r = std::min(r, query[j]->distance(x));
    }
    free[i] = r;
  });
  Hole best;
  for (std::size_t i = 0; i < probes.size(); ++i) {
    if (free[i] <= best.radius) continue;
    const bool excluded = std::any_of(exclude.begin(), exclude.end(), [&](const Hole& h) {
      return (h.centre - probes[i]).norm() < h.radius;
    });
    if (!excluded) best = {probes[i], free[i]};
  }
  return best;
}

State fill_holes(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  State cur = state;
  if (params.fill.max_failures <= 0) return cur;
  std::mt19937_64 rng(params.seed ^ 0x5bd1e995ull);
  std::vector<Hole> failed;  // holes an insertion failed in: probes near them are skipped
  int failures = 0;
  for (int round = 0; !cur.unplaced.empty() && failures < params.fill.max_failures && !observer.should_stop() &&
                      (params.fill.max_rounds <= 0 || round < params.fill.max_rounds);
       ++round) {
    // The largest hole away from those that failed: the state there has not
    // changed enough to expect another outcome.
    const Hole hole = largest_hole(problem, cur, params.fill.probes, params.seed + 7919ull * (round + 1), failed);
    if (!(hole.radius > 0.0)) {
      observer.on_message("hole filling: no empty space found");
      break;
    }

    // The largest unplaced candidate the hole can plausibly take.
    int pick = -1;
    for (int c : cur.unplaced) {
      const Shape& shape = problem.shapes[problem.candidates[c]];
      if (volume_radius(shape) > kMaxObjectPerHole * hole.radius) continue;
      if (pick < 0 || shape.volume > problem.shapes[problem.candidates[pick]].volume) pick = c;
    }
    if (pick < 0) {  // nothing fits the largest hole: no smaller hole will take more
      observer.on_message("hole filling: the largest hole (radius " + std::to_string(hole.radius) +
                          ") is too small for every unplaced object");
      break;
    }

    ObjectState object;
    object.candidate = pick;
    object.shape = problem.candidates[pick];
    object.pose.position = hole.centre;
    object.pose.rotation = random_rotation(rng, M_PI);
    object.pose.scale = std::min(1.0, kStartFraction * hole.radius / problem.shapes[object.shape].radius);
    int halvings = 0;
    while (!pose_is_free(problem, object, cur.objects, cur.objects.size()) && halvings < kMaxStartHalvings) {
      object.pose.scale *= 0.5;
      ++halvings;
    }
    bool kept = false;
    if (halvings < kMaxStartHalvings) {
      // Room for the newcomer: its neighbours around the hole shrink a
      // little (the paper's §4.5 shrinks a new object's neighbours to 0.9)
      // and everything regrows. The round counts only if the volume at full
      // size grows; otherwise the state before it stays.
      State trial = cur;
      trial.objects.push_back(object);
      trial.unplaced.erase(std::find(trial.unplaced.begin(), trial.unplaced.end(), pick));
      State shrunk = trial;
      const double reach = kNeighbourhood * hole.radius;
      for (std::size_t j = 0; j + 1 < shrunk.objects.size(); ++j) {
        ObjectState& o = shrunk.objects[j];
        if (placed_object(problem, o).box.distance(hole.centre) < reach) {
          o.pose.scale *= params.growth.regrow_shrink;
          o.contacts.clear();
        }
      }
      shrunk = guard_step(problem, trial, shrunk, params.growth.backoff_halvings);
      // The barriers rise from the newcomer's size: it grows first while the
      // others hold theirs, then they regrow together (§4.2's schedule).
      State grown = continuous_growth(problem, shrunk, params, observer, object.pose.scale);
      // A near miss (one object just short) gets a few regrow rounds.
      for (int r = 0; r < kRegrowRounds && count_full_size(grown) < int(grown.objects.size()) &&
                      !more_full_size_volume(problem, grown, cur) && !observer.should_stop();
           ++r)
        grown = regrow_round(problem, grown, params, observer);
      kept = more_full_size_volume(problem, grown, cur);
      if (kept) cur = std::move(grown);
    }
    Progress pg;
    pg.stage = "hole filling";
    pg.barrier = 1.0;
    pg.iteration = round + 1;
    pg.full_size = count_full_size(cur);
    pg.objects = static_cast<int>(cur.objects.size());
    pg.coverage = coverage(problem, cur);
    pg.seconds = observer.seconds();
    pg.detail = "hole radius " + std::to_string(hole.radius) + ", newcomer start scale " +
                std::to_string(object.pose.scale) + (kept ? ": kept" : ": no gain, round undone");
    observer.on_progress(pg);
    if (kept) {
      failures = 0;
      failed.clear();
    } else {
      ++failures;
      failed.push_back(hole);
    }
  }
  return cur;
}

}  // namespace ipack::engine
