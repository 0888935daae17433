#include "engine/combinatorial/swapping.h"

#include "engine/combinatorial/assignment.h"
#include "engine/combinatorial/suitability.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/regrow.h"
#include "engine/object_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>

namespace ipack::engine {
namespace {

// Two cells are neighbours when their objects' boxes come this close, times
// the larger bounding radius at its current scale.
constexpr double kNeighbourReach = 0.5;

double weight_of(const Problem& problem, int shape, double scale) {
  const double v = problem.shapes[shape].volume;
  return v * scale * scale * scale + (scale >= 1.0 ? v : 0.0);
}

// One group's scores: for each cell (slot) the fits of the shapes tried there.
struct GroupScores {
  std::vector<int> slots;
  std::vector<std::map<int, Fit>> fits;  ///< per slot: shape -> best trial
};

// Shapes worth trying in a slot: in a stalled object's cell every other
// shape of the group, in a full-size object's cell the shapes of the
// group's stalled objects (a full-size object only gives up its cell to one).
std::vector<int> shapes_to_try(const State& state, const std::vector<int>& slots, int slot) {
  std::vector<int> shapes;
  const ObjectState& own = state.objects[slot];
  for (int s : slots) {
    const ObjectState& o = state.objects[s];
    if (o.shape == own.shape) continue;
    if (own.pose.scale >= 1.0 && o.pose.scale >= 1.0) continue;
    if (std::find(shapes.begin(), shapes.end(), o.shape) == shapes.end()) shapes.push_back(o.shape);
  }
  std::sort(shapes.begin(), shapes.end());
  return shapes;
}

bool out_of_budget(const Observer& observer, const StageBudget* budget) {
  return observer.should_stop() || (budget && observer.exhausted(*budget));
}

GroupScores score_group(const Problem& problem, const State& state, const std::vector<int>& slots, int group,
                        const Params& params, Observer& observer, SwapStats& st, const StageBudget* budget) {
  GroupScores g;
  g.slots = slots;
  g.fits.resize(slots.size());
  for (std::size_t i = 0; i < slots.size() && !out_of_budget(observer, budget); ++i) {
    for (int shape : shapes_to_try(state, slots, slots[i])) {
      // Any candidate of that shape stands for it: suitability reads only its shape.
      const auto who = std::find_if(slots.begin(), slots.end(), [&](int s) { return state.objects[s].shape == shape; });
      const int candidate = state.objects[*who].candidate;
      const std::uint64_t seed = params.seed + 7919ull * group + 104729ull * slots[i] + static_cast<std::uint64_t>(shape);
      g.fits[i][shape] = suitability(problem, state, slots[i], candidate, params.swap.trials, seed, params, observer);
      ++st.scored;
      if (out_of_budget(observer, budget)) break;
    }
  }
  return g;
}

// The group's objects (rows) over its cells (columns).
std::vector<std::vector<double>> weights(const Problem& problem, const State& state, const GroupScores& g) {
  const double forbidden = -std::numeric_limits<double>::infinity();
  const std::size_t n = g.slots.size();
  std::vector<std::vector<double>> w(n, std::vector<double>(n, forbidden));
  for (std::size_t r = 0; r < n; ++r) {
    const ObjectState& o = state.objects[g.slots[r]];
    for (std::size_t c = 0; c < n; ++c) {
      if (r == c) {
        w[r][c] = weight_of(problem, o.shape, o.pose.scale);
        continue;
      }
      const auto fit = g.fits[c].find(o.shape);
      if (fit != g.fits[c].end() && fit->second.scale > 0.0) w[r][c] = weight_of(problem, o.shape, fit->second.scale);
    }
  }
  return w;
}

}  // namespace

std::vector<int> independent_groups(const Problem& problem, const State& state) {
  const int n = static_cast<int>(state.objects.size());
  std::vector<geometry::Box3> boxes(n);
  std::vector<double> radius(n);
  for (int j = 0; j < n; ++j) {
    boxes[j] = placed_object(problem, state.objects[j]).box;
    radius[j] = problem.shapes[state.objects[j].shape].radius * state.objects[j].pose.scale;
  }
  std::vector<std::vector<int>> adjacent(n);
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (boxes[a].overlaps(boxes[b], kNeighbourReach * std::max(radius[a], radius[b]))) {
        adjacent[a].push_back(b);
        adjacent[b].push_back(a);
      }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return adjacent[a].size() > adjacent[b].size(); });
  std::vector<int> colour(n, -1);
  for (int j : order) {
    std::vector<char> used(adjacent[j].size() + 1, 0);
    for (int k : adjacent[j])
      if (colour[k] >= 0 && colour[k] < static_cast<int>(used.size())) used[colour[k]] = 1;
    colour[j] = static_cast<int>(std::find(used.begin(), used.end(), 0) - used.begin());
  }
  return colour;
}

State swap_objects(const Problem& problem, const State& state, const Params& params, Observer& observer,
                   SwapStats* stats, const StageBudget* budget) {
  SwapStats local;
  SwapStats& st = stats ? *stats : local;
  st = {};
  State cur = state;
  if (params.swap.trials <= 0 || cur.objects.size() < 2) return cur;
  const std::vector<int> colour = independent_groups(problem, cur);
  st.groups = colour.empty() ? 0 : *std::max_element(colour.begin(), colour.end()) + 1;
  for (int group = 0; group < st.groups && !out_of_budget(observer, budget); ++group) {
    std::vector<int> slots;
    for (int j = 0; j < static_cast<int>(colour.size()); ++j)
      if (colour[j] == group) slots.push_back(j);
    const bool stalled = std::any_of(slots.begin(), slots.end(), [&](int s) { return cur.objects[s].pose.scale < 1.0; });
    const bool mixed = std::any_of(slots.begin(), slots.end(),
                                   [&](int s) { return cur.objects[s].shape != cur.objects[slots[0]].shape; });
    if (!stalled || !mixed) continue;

    const GroupScores scores = score_group(problem, cur, slots, group, params, observer, st, budget);
    if (out_of_budget(observer, budget)) break;  // a group scored in part is not assigned
    const std::vector<int> to = max_weight_assignment(weights(problem, cur, scores));
    State next = cur;
    std::vector<char> changed(cur.objects.size(), 0);
    int moved = 0;
    for (std::size_t r = 0; r < slots.size(); ++r) {
      if (to[r] == static_cast<int>(r)) continue;
      const ObjectState& o = cur.objects[slots[r]];
      ObjectState placed = scores.fits[to[r]].at(o.shape).object;
      placed.candidate = o.candidate;
      placed.shape = o.shape;
      placed.contacts.clear();
      next.objects[slots[to[r]]] = placed;
      changed[slots[to[r]]] = 1;
      ++moved;
    }
    if (moved == 0) continue;
    // Each trial cleared everything but its own cell's old object; the
    // colouring keeps new neighbours apart, and the exact guard confirms it.
    if (!conflicting_objects(problem, next, changed).empty()) {
      ++st.rejected;
      continue;
    }
    cur = std::move(next);
    st.moved += moved;
    Progress pg = progress_of(problem, cur, "swapping", 0.0, group + 1, observer);
    char detail[128];
    std::snprintf(detail, sizeof detail, "group %d of %d: %d objects changed cells", group + 1, st.groups, moved);
    pg.detail = detail;
    observer.progress(pg);
  }
  return cur;
}

State swap_rounds(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  State best = state;
  const StageBudget share = observer.share_of_rest(params.swap.time_share);
  for (int round = 0; round < params.swap.rounds && !observer.should_stop() && !observer.exhausted(share); ++round) {
    if (count_full_size(best) == static_cast<int>(best.objects.size())) break;
    SwapStats st;
    observer.set_round(round + 1);
    const State swapped = swap_objects(problem, best, params, observer, &st, &share);
    char line[160];
    std::snprintf(line, sizeof line, "swapping round %d: %d groups, %d trials, %d objects changed cells, %d groups refused",
                  round + 1, st.groups, st.scored, st.moved, st.rejected);
    observer.on_message(line);
    if (st.moved == 0 || observer.should_stop()) break;
    // Growth after a pass is part of the round even past the share: the moved
    // objects sit at their trial scale until they grow.
    const State grown = continuous_growth(problem, swapped, params, observer);
    if (!more_full_size_volume(problem, grown, best)) {
      observer.on_message("swapping: the round brought no full-size volume; kept the layout before it");
      break;
    }
    best = grown;
  }
  observer.set_round(0);
  return best;
}

}  // namespace ipack::engine
