#include "engine/combinatorial/hole_filling.h"

#include "engine/combinatorial/compaction.h"
#include "engine/combinatorial/enlargement.h"
#include "engine/combinatorial/feasibility.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/initial_placement.h"
#include "engine/continuous/orientation_choice.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/regrow.h"
#include "engine/object_geometry.h"
#include "engine/work_units.h"
#include "vdb/level_set.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>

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
// Start pose search: random turns tried beside the symmetry-aware ones, and
// the share of the largest free scale the object starts at (room to turn).
constexpr int kStartTurns = 8;
constexpr double kStartMargin = 0.9;
// Growth steps of the newcomers alone before their neighbours make room.
constexpr int kAloneIterations = 12;
// One hole at a time: holes tried alone per round, and the scale a newcomer
// must reach alone for its neighbours to make room (fig10a, 21 rounds with
// the alone growth logged: the newcomers that ended at full size had reached
// 0.80-0.99 alone; of the 0.72-0.77 ones none got past 0.97).
constexpr int kProbeHoles = 3;
constexpr double kCommitScale = 0.78;

double volume_radius(const Shape& shape) { return std::cbrt(3.0 * shape.volume / (4.0 * M_PI)); }

}  // namespace

namespace {

// The feasibility screen (feasibility.h) against the round's field, and what it saved.
struct Screening {
  const FeasibilityScreen* screen = nullptr;
  const vdb::FreeSpaceField* field = nullptr;
  geometry::Rng rng{0};
  ScreenCounts counts;
};

// Newcomers put into holes and grown alone there.
struct Insertion {
  State trial;                 // the state with the newcomers at their start poses
  State alone;                 // ... after they grew alone
  std::vector<int> newcomers;  // indices into trial.objects
  std::vector<Hole> used;      // the hole of each newcomer
  double start_scale = 1.0;    // the smallest newcomer's scale, as inserted
  double alone_scale = 0.0;    // ... after growing alone
};

// Each hole takes the largest unplaced candidate it can plausibly hold, at
// its centre, turned and sized as found below; then, as a score (the
// paper's suitability, Algorithm 2, for a hole), the newcomers grow alone in
// their CDT cells, the others holding still: the program turns and moves
// each to the largest size its hole allows.
Insertion insert(const Problem& problem, const State& cur, const std::vector<Hole>& holes, geometry::Rng& rng,
                 const Params& params, Observer& observer, Screening& screening) {
  Insertion ins;
  ins.trial = cur;
  State& trial = ins.trial;
  for (const Hole& hole : holes) {
    if (observer.interrupted()) break;
    int pick = -1;
    std::vector<signed char> fits(problem.shapes.size(), -1);  // the screen's verdict per shape
    for (int c : trial.unplaced) {
      const Shape& shape = problem.shapes[problem.candidates[c]];
      if (volume_radius(shape) > kMaxObjectPerHole * hole.radius) continue;
      if (pick >= 0 && shape.volume <= problem.shapes[problem.candidates[pick]].volume) continue;
      signed char& fit = fits[problem.candidates[c]];
      if (fit < 0 && screening.screen) {
        fit = screening.screen->check(*screening.field, problem.candidates[c], hole, screening.rng) == Feasibility::kMayFit;
        ++screening.counts.pairs_checked;
        screening.counts.pairs_rejected += !fit;
      }
      if (fit != 0) pick = c;
    }
    if (pick < 0) {
      screening.counts.trials_saved += std::count(fits.begin(), fits.end(), 0) > 0;
      continue;
    }
    ++screening.counts.trials_made;
    ObjectState object;
    object.candidate = pick;
    object.shape = problem.candidates[pick];
    object.pose.position = hole.centre;
    // The orientation, of the shape's symmetry-aware ones and a few random
    // turns (orientation_choice.h), at which the object fits the hole
    // largest, and a bit less than that size: the paper's "half the medial
    // sphere" start wastes barriers when the object is thin.
    const double half = std::min(1.0, kStartFraction * hole.radius / problem.shapes[object.shape].radius);
    const FreeSpace space(problem, trial.objects);
    const std::vector<OrientationScore> best = rank_orientations(
        space, object, orientation_candidates(problem, problem.shapes[object.shape], kStartTurns, rng), half, 1.0, 1);
    const double best_scale = best.empty() ? 0.0 : best.front().scale;
    if (!best.empty()) object.pose.rotation = best.front().rotation;
    if (best_scale > 0.0) {
      // Freedom is not monotone in the scale for a non-convex object (a
      // neighbour can sit in a concavity), so the margin is checked too.
      object.pose.scale = std::max(half, kStartMargin * best_scale);
      if (!pose_is_free(problem, object, trial.objects, trial.objects.size())) object.pose.scale = best_scale;
    } else {  // no turn fits half the hole: halve the last one until it fits
      object.pose.rotation = random_turn(problem.shapes[object.shape].rotation, rng, M_PI);
      object.pose.scale = half;
      int halvings = 0;
      while (!pose_is_free(problem, object, trial.objects, trial.objects.size()) && halvings < kMaxStartHalvings) {
        object.pose.scale *= 0.5;
        ++halvings;
      }
      if (halvings >= kMaxStartHalvings) continue;
    }
    ins.newcomers.push_back(static_cast<int>(trial.objects.size()));
    trial.objects.push_back(object);
    trial.unplaced.erase(std::find(trial.unplaced.begin(), trial.unplaced.end(), pick));
    ins.used.push_back(hole);
    ins.start_scale = std::min(ins.start_scale, object.pose.scale);
  }
  if (ins.newcomers.empty() || observer.interrupted()) {
    ins.newcomers.clear();
    return ins;
  }
  ins.alone = enlarge_group(problem, trial, ins.newcomers, kAloneIterations, "hole filling", params, observer);
  ins.alone_scale = 1.0;
  for (int j : ins.newcomers) ins.alone_scale = std::min(ins.alone_scale, ins.alone.objects[j].pose.scale);
  return ins;
}

// Room for the newcomers: the objects around each hole shrink a little
// (the paper's §4.5 shrinks a new object's neighbours to 0.9) and
// everything regrows, the barriers rising from the smallest newcomer's
// size: newcomers grow first while the others hold theirs.
// Only the newcomers and the objects they could reach at full size
// take part ("let them iteratively grow in local CDT cells"); the rest
// hold still, and their far samples leave the tetrahedralization.
// The growth starts again from the start poses: from the pose grown
// alone (pressed against its neighbours, barriers from 0.8 or more) the
// neighbourhood has fewer steps to rearrange (fig10a, seeds 1-3: 17, 18,
// 17 bunnies going on from the pose grown alone, before holes were scored;
// 18, 18, 17 now).
State grow_with_neighbours(const Problem& problem, const State& cur, const Insertion& ins, const Params& params,
                           Observer& observer) {
  if (ins.alone_scale >= 1.0) return ins.alone;
  const State& trial = ins.trial;
  State shrunk = trial;
  std::vector<char> active(trial.objects.size(), 0);
  for (std::size_t j = 0; j < trial.objects.size(); ++j) {
    if (j >= cur.objects.size()) {
      active[j] = 1;
      continue;
    }
    ObjectState& o = shrunk.objects[j];
    const geometry::Box3 box = placed_object(problem, o).box;
    for (std::size_t h = 0; h < ins.used.size(); ++h) {
      const double d = box.distance(ins.used[h].centre);
      const double reach = problem.shapes[trial.objects[ins.newcomers[h]].shape].radius + ins.used[h].radius;
      if (d < reach) active[j] = 1;
      if (d < kNeighbourhood * ins.used[h].radius && o.pose.scale == trial.objects[j].pose.scale) {
        o.pose.scale *= params.growth.regrow_shrink;
        o.contacts.clear();
      }
    }
  }
  shrunk = guard_step(problem, trial, shrunk, params.growth.backoff_halvings);
  State grown = continuous_growth(problem, shrunk, params, observer, ins.start_scale, active);
  // Near misses get a few regrow rounds while they help (more at full
  // size, or as many and more grown).
  for (int r = 0; r < kRegrowRounds && count_full_size(grown) < int(grown.objects.size()) && !observer.should_stop();
       ++r) {
    State next = regrow_round(problem, grown, params, observer, active);
    if (!better_state(problem, next, grown)) break;
    grown = std::move(next);
  }
  return grown;
}

}  // namespace

State fill_holes(const Problem& problem, const State& state, const Params& params, Observer& observer,
                 std::optional<double> turn_share, ScreenCounts* screen_counts, HoleFinder* shared_finder) {
  State cur = state;
  if (params.fill.max_failures <= 0) return cur;
  geometry::Rng rng(params.seed ^ 0x5bd1e995ull);
  std::vector<Hole> failed;  // holes whose insertions failed: probes in them are skipped
  std::optional<HoleFinder> own_finder;
  HoleFinder& finder = shared_finder ? *shared_finder : own_finder.emplace(problem, params);
  std::unique_ptr<FeasibilityScreen> screen;
  Screening screening;
  screening.rng.seed(params.seed ^ 0x2545f4914f6cdd1dull);  // its own: the screen must not change the other draws
  if (params.fill.screen) screen = std::make_unique<FeasibilityScreen>(problem, finder.tracker());
  int failures = 0;
  // With a time or work limit the rounds go on until it (failed holes are
  // skipped, so they end when no hole is left) unless the caller has another
  // stage for the time; without, after max_failures in a row.
  const bool turn = turn_share.has_value();
  const StageBudget budget = observer.share_of_rest(turn_share.value_or(1.0));
  auto give_up = [&] {
    return ((turn || !observer.has_budget()) && failures >= params.fill.max_failures) || observer.exhausted(budget);
  };
  for (int round = 0; !cur.unplaced.empty() && !give_up() && !observer.should_stop() &&
                      (params.fill.max_rounds <= 0 || round < params.fill.max_rounds);
       ++round) {
    // Objects at full size settle downward first: the room spread evenly
    // between them gathers at the top into holes that can take an object.
    if (params.fill.compaction_steps > 0) {
      // The turn's share is checked per step, not only per round: on the
      // mixed torus a round's ten steps took 15 s and the turn, checked
      // between rounds, 40.6 s of a 20 s share.
      cur = compact(problem, cur, Vec3(0, 0, -1), params.fill.compaction_steps, params, observer, budget);
      if (observer.should_stop() || observer.exhausted(budget)) break;
    }
    // Holes that can take the smallest unplaced object, largest first,
    // pairwise apart, away from those that failed before: the state there
    // has not changed enough to expect another outcome.
    double smallest = std::numeric_limits<double>::infinity();
    for (int c : cur.unplaced) smallest = std::min(smallest, volume_radius(problem.shapes[problem.candidates[c]]));
    const int batch = params.fill.batch > 0 ? params.fill.batch : static_cast<int>(cur.unplaced.size());
    const int wanted = batch == 1 ? kProbeHoles : std::min<int>(batch, static_cast<int>(cur.unplaced.size()));
    observer.add_work(kWorkPerGrowthStep);
    if (screen) screening.screen = screen.get(), screening.field = &finder.field(cur);
    const std::uint64_t seed = params.seed + 7919ull * (round + 1);
    const std::vector<Hole> holes = finder.find(cur, seed, smallest / kMaxObjectPerHole, wanted, failed);
    if (holes.empty()) {
      const std::vector<Hole> any = finder.find(cur, seed, 0.0, 1, failed);
      const Hole largest = any.empty() ? Hole{} : any.front();
      observer.on_message(largest.radius > 0.0
                              ? "hole filling: the largest hole left (radius " + std::to_string(largest.radius) +
                                    ") is too small for every unplaced object"
                              : "hole filling: no empty space found");
      break;
    }

    // Each hole takes the largest unplaced candidate it can plausibly hold,
    // which first grows there alone. One hole at a time (batch 1): up to
    // kProbeHoles holes are tried alone and the best goes on; a newcomer
    // that stays far below full size alone has never made it with its
    // neighbours' help either, so the round ends there.
    Insertion ins;
    std::vector<Hole> tried;
    bool short_alone = false;
    if (batch == 1) {
      for (const Hole& hole : holes) {
        if (observer.exhausted(budget)) break;  // a probe is 12 growth steps
        Insertion probe = insert(problem, cur, {hole}, rng, params, observer, screening);
        if (probe.newcomers.empty()) continue;
        tried.push_back(hole);
        if (ins.newcomers.empty() || probe.alone_scale > ins.alone_scale) ins = std::move(probe);
        if (ins.alone_scale >= 1.0 || observer.should_stop()) break;
      }
      short_alone = !ins.newcomers.empty() && ins.alone_scale < kCommitScale;
      if (short_alone) ins.newcomers.clear();
    } else {
      ins = insert(problem, cur, holes, rng, params, observer, screening);
      tried = ins.used;
    }
    const std::vector<int>& newcomers = ins.newcomers;

    bool kept = false;
    int placed_now = 0;
    // What the round left below full size (for the report): the smallest
    // newcomer and the smallest object that was there before.
    double newcomer_low = 1.0, resident_low = 1.0;
    int residents_below = 0;
    if (!newcomers.empty()) {
      const State grown = grow_with_neighbours(problem, cur, ins, params, observer);
      // Newcomers below full size are abandoned (the paper drops them);
      // removing objects keeps the state intersection-free.
      State settled;
      settled.unplaced = grown.unplaced;
      for (std::size_t j = 0; j < grown.objects.size(); ++j) {
        const bool newcomer = j >= cur.objects.size();
        const double scale = grown.objects[j].pose.scale;
        if (newcomer) newcomer_low = std::min(newcomer_low, scale);
        else if (scale < 1.0 && cur.objects[j].pose.scale >= 1.0) resident_low = std::min(resident_low, scale), ++residents_below;
        if (newcomer && scale < 1.0) {
          settled.unplaced.push_back(grown.objects[j].candidate);
        } else {
          settled.objects.push_back(grown.objects[j]);
          if (newcomer) ++placed_now;
        }
      }
      std::sort(settled.unplaced.begin(), settled.unplaced.end());
      kept = more_full_size_volume(problem, settled, cur);
      if (kept) cur = std::move(settled);
    }
    Progress pg = progress_of(problem, cur, "hole filling", 0.0, round + 1, observer);
    char detail[320];
    if (short_alone)
      std::snprintf(detail, sizeof detail,
                    "%zu holes (radius %.4g to %.4g) tried alone, the best newcomer reached %.3g (from %.3g), below %.2g: "
                    "none inserted",
                    holes.size(), holes.back().radius, holes.front().radius, ins.alone_scale, ins.start_scale,
                    kCommitScale);
    else
      std::snprintf(detail, sizeof detail,
                    "%zu holes (radius %.4g to %.4g), %zu inserted from scale %.3g, alone to %.3g, %d at full size "
                    "(smallest newcomer %.4g), %d residents fell below full size (smallest %.4g)%s",
                    holes.size(), holes.back().radius, holes.front().radius, newcomers.size(), ins.start_scale,
                    ins.alone_scale, placed_now, newcomer_low, residents_below, resident_low,
                    kept ? ": kept" : ": no gain, round undone");
    pg.detail = detail;
    observer.progress(pg);
    if (kept) {
      failures = 0;
      failed.clear();
    } else {
      ++failures;
      failed.insert(failed.end(), tried.begin(), tried.end());
    }
  }
  const ScreenCounts& n = screening.counts;
  char line[240];
  std::snprintf(line, sizeof line,
                "hole filling: feasibility screen rejected %d of %d shape-hole pairs checked, saved %d trials, %d trials made%s",
                n.pairs_rejected, n.pairs_checked, n.trials_saved, n.trials_made, screen ? "" : " (screen off)");
  observer.on_message(line);
  if (screen_counts) *screen_counts += n;
  return cur;
}

}  // namespace ipack::engine
