#include "engine/combinatorial/replacement.h"

#include "engine/combinatorial/suitability.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ipack::engine {
namespace {

// Neighbours of a newcomer: objects whose boxes come this close, times the
// newcomer's full-size radius, to its position.
constexpr double kNeighbourReach = 1.0;

// One unplaced candidate per shape, the `max_shapes` closest in volume to `volume`.
std::vector<int> candidates_by_shape(const Problem& problem, const State& state, double volume, int max_shapes) {
  std::vector<int> picks;
  for (int c : state.unplaced) {
    const bool seen = std::any_of(picks.begin(), picks.end(),
                                  [&](int p) { return problem.candidates[p] == problem.candidates[c]; });
    if (!seen) picks.push_back(c);
  }
  auto gap = [&](int c) { return std::abs(std::log(problem.shapes[problem.candidates[c]].volume / volume)); };
  std::stable_sort(picks.begin(), picks.end(), [&](int a, int b) { return gap(a) < gap(b); });
  if (max_shapes > 0 && static_cast<int>(picks.size()) > max_shapes) picks.resize(max_shapes);
  return picks;
}

void remove_object(State& state, int slot) {
  state.unplaced.push_back(state.objects[slot].candidate);
  std::sort(state.unplaced.begin(), state.unplaced.end());
  state.objects.erase(state.objects.begin() + slot);
}

// Puts `fit` into the slot (the old object goes to the unplaced list).
State with_newcomer(const State& state, int slot, const ObjectState& newcomer) {
  State out = state;
  out.unplaced.push_back(state.objects[slot].candidate);
  out.unplaced.erase(std::find(out.unplaced.begin(), out.unplaced.end(), newcomer.candidate));
  std::sort(out.unplaced.begin(), out.unplaced.end());
  out.objects[slot] = newcomer;
  return out;
}

}  // namespace

State replace_stalled(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  State cur = state;
  if (params.replace.trials <= 0) return cur;
  // Stalled objects by identity (candidate), smallest scale first: slots move as objects leave.
  std::vector<std::pair<double, int>> stalled;
  for (const ObjectState& o : cur.objects)
    if (o.pose.scale < 1.0) stalled.emplace_back(o.pose.scale, o.candidate);
  std::sort(stalled.begin(), stalled.end());
  int round = 0;
  for (const auto& [old_scale, candidate] : stalled) {
    if (observer.should_stop()) break;
    const auto it = std::find_if(cur.objects.begin(), cur.objects.end(),
                                 [&](const ObjectState& o) { return o.candidate == candidate; });
    if (it == cur.objects.end() || it->pose.scale >= 1.0) continue;  // grew meanwhile
    const int slot = static_cast<int>(it - cur.objects.begin());
    ++round;

    Fit best;
    const double volume = problem.shapes[it->shape].volume;
    for (int c : candidates_by_shape(problem, cur, volume, params.replace.max_shapes)) {
      const Fit fit = suitability(problem, cur, slot, c, params.replace.trials,
                                  params.seed + 104729ull * round + static_cast<std::uint64_t>(c), params, observer);
      if (fit.scale > best.scale) best = fit;
      if (best.scale >= 1.0 || observer.should_stop()) break;
    }

    std::string outcome;
    if (best.scale >= 1.0) {
      cur = with_newcomer(cur, slot, best.object);
      outcome = "replaced at full size";
    } else {
      bool kept = false;
      if (best.scale > 0.0 && !observer.should_stop()) {
        // The newcomer grows with its neighbours, shrunk to 0.9 first.
        State trial = with_newcomer(cur, slot, best.object);
        State shrunk = trial;
        std::vector<char> active(trial.objects.size(), 0);
        active[slot] = 1;
        const double reach = kNeighbourReach * problem.shapes[best.object.shape].radius;
        for (std::size_t j = 0; j < trial.objects.size(); ++j) {
          if (static_cast<int>(j) == slot) continue;
          if (placed_object(problem, trial.objects[j]).box.distance(best.object.pose.position) >= reach) continue;
          active[j] = 1;
          shrunk.objects[j].pose.scale *= params.growth.regrow_shrink;
          shrunk.objects[j].contacts.clear();
        }
        shrunk = guard_step(problem, trial, shrunk, params.growth.backoff_halvings);
        const State grown = continuous_growth(problem, shrunk, params, observer, best.scale, active);
        // No neighbour may pay for the newcomer: those at full size before
        // are at full size again. (Stalled ones only count once they reach
        // full size, so they may end a little smaller than they started.)
        bool fair = grown.objects[slot].pose.scale >= 1.0;
        for (std::size_t j = 0; j < grown.objects.size() && fair; ++j)
          if (static_cast<int>(j) != slot && trial.objects[j].pose.scale >= 1.0) fair = grown.objects[j].pose.scale >= 1.0;
        if (fair) {
          cur = grown;
          kept = true;
          outcome = "replaced, grown with its neighbours";
        }
      }
      if (!kept) {
        const Vec3 freed = cur.objects[slot].pose.position;
        const double reach = kNeighbourReach * problem.shapes[cur.objects[slot].shape].radius;
        remove_object(cur, slot);
        char fit[64];
        std::snprintf(fit, sizeof fit, "deleted (best fit %.9g)", best.scale);  // 0.99999 is not 1
        outcome = fit;
        // The stalled neighbours grow into the room it leaves.
        std::vector<char> active(cur.objects.size(), 0);
        for (std::size_t j = 0; j < cur.objects.size(); ++j)
          active[j] = cur.objects[j].pose.scale < 1.0 && placed_object(problem, cur.objects[j]).box.distance(freed) < reach;
        if (std::count(active.begin(), active.end(), 1) > 0 && !observer.should_stop())
          cur = continuous_growth(problem, cur, params, observer, -1.0, active);
      }
    }
    Progress pg = progress_of(problem, cur, "replacement", 0.0, round, observer);
    char detail[160];
    std::snprintf(detail, sizeof detail, "object at scale %.3f: ", old_scale);
    pg.detail = detail + outcome;
    observer.progress(pg);
  }
  return cur;
}

}  // namespace ipack::engine
