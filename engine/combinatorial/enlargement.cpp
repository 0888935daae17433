#include "engine/combinatorial/enlargement.h"

#include "engine/continuous/growth.h"
#include "engine/object_geometry.h"

#include <algorithm>
#include <numeric>

namespace ipack::engine {
namespace {

// Two stalled objects closer than this, times the larger current radius,
// are neighbours: enlarged together, each would advance into the gap the
// other fills.
constexpr double kNeighbourGap = 1.0;

}  // namespace

std::vector<std::vector<int>> enlargement_groups(const Problem& problem, const State& state) {
  std::vector<int> stalled;
  for (std::size_t j = 0; j < state.objects.size(); ++j)
    if (state.objects[j].pose.scale < 1.0) stalled.push_back(static_cast<int>(j));
  std::stable_sort(stalled.begin(), stalled.end(),
                   [&](int a, int b) { return state.objects[a].pose.scale > state.objects[b].pose.scale; });
  std::vector<geometry::Box3> box(state.objects.size());
  std::vector<double> radius(state.objects.size(), 0.0);
  for (int j : stalled) {
    box[j] = placed_object(problem, state.objects[j]).box;
    radius[j] = problem.shapes[state.objects[j].shape].radius * state.objects[j].pose.scale;
  }
  auto neighbours = [&](int a, int b) {
    return box[a].distance(box[b]) < kNeighbourGap * std::max(radius[a], radius[b]);
  };
  std::vector<std::vector<int>> groups;
  for (int j : stalled) {
    auto fits = [&](const std::vector<int>& g) {
      return std::none_of(g.begin(), g.end(), [&](int k) { return neighbours(j, k); });
    };
    auto it = std::find_if(groups.begin(), groups.end(), fits);
    if (it == groups.end()) groups.push_back({j});
    else it->push_back(j);
  }
  return groups;
}

State enlarge_group(const Problem& problem, const State& state, const std::vector<int>& group, int max_iterations,
                    const char* stage, const Params& params, Observer& observer) {
  State cur = state;
  GrowthStepOptions options;
  options.barrier = 1.0;
  options.cdt_cells = true;
  options.active.assign(cur.objects.size(), 0);
  for (int j : group) options.active[j] = 1;
  for (int it = 0; it < std::max(1, max_iterations); ++it) {
    GrowthStats gs;
    State next = grow_step(problem, cur, options, params, observer, &gs);
    bool grew = false, all_full = true;
    for (int j : group) {
      grew |= next.objects[j].pose.scale > cur.objects[j].pose.scale;
      all_full &= next.objects[j].pose.scale >= 1.0;
    }
    cur = std::move(next);
    Progress pg = progress_of(problem, cur, stage, 0.0, it + 1, observer);
    pg.detail = std::to_string(group.size()) + " objects enlarged, " + std::to_string(gs.grown) + " grown, " +
                std::to_string(gs.reverted) + " reverted";
    observer.progress(pg);
    if (observer.should_stop() || !grew || all_full) break;
  }
  return cur;
}

State enlarge_stalled(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  State cur = state;
  for (const std::vector<int>& group : enlargement_groups(problem, cur)) {
    cur = enlarge_group(problem, cur, group, params.growth.iterations_per_barrier, "enlargement", params, observer);
    if (observer.should_stop()) break;
  }
  return cur;
}

}  // namespace ipack::engine
