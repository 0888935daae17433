#include "engine/combinatorial/compaction.h"

#include "engine/continuous/growth.h"
#include "engine/object_geometry.h"

#include <algorithm>
#include <cstdio>

namespace ipack::engine {
namespace {

// Settled: no object moved more than this fraction of its radius in a step.
constexpr double kSettled = 0.01;

}  // namespace

State compact(const Problem& problem, const State& state, const Vec3& direction, int iterations, const Params& params,
              Observer& observer, const StageBudget& budget) {
  State cur = state;
  if (cur.objects.empty() || direction.isZero(0.0)) return cur;
  GrowthStepOptions options;
  options.barrier = 1.0;
  options.drift = direction.normalized();
  for (int it = 0; it < iterations && !observer.exhausted(budget); ++it) {
    GrowthStats gs;
    State next = grow_step(problem, cur, options, params, observer, &gs);
    double moved = 0.0;  // largest move relative to the object's radius
    for (std::size_t j = 0; j < cur.objects.size(); ++j) {
      const double r = problem.shapes[cur.objects[j].shape].radius * cur.objects[j].pose.scale;
      moved = std::max(moved, (next.objects[j].pose.position - cur.objects[j].pose.position).norm() / r);
    }
    cur = std::move(next);
    Progress pg = progress_of(problem, cur, "compaction", 0.0, it + 1, observer);
    char detail[96];
    std::snprintf(detail, sizeof detail, "largest move %.3f radii, %d backed off", moved, gs.backed_off);
    pg.detail = detail;
    observer.progress(pg);
    if (observer.should_stop() || moved < kSettled) break;
  }
  return cur;
}

}  // namespace ipack::engine
