#include "engine/continuous/regrow.h"

#include "engine/continuous/growth.h"
#include "engine/continuous/orientation_choice.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"

namespace ipack::engine {
namespace {

// A stalled object is turned when another orientation is free at a scale
// this much larger (relative) where it stands, of its symmetry-aware
// orientations and this many random turns.
constexpr double kReorientGain = 0.01;
constexpr int kReorientTurns = 8;

}  // namespace

bool more_full_size_volume(const Problem& problem, const State& a, const State& b) {
  return full_size_coverage(problem, a) > full_size_coverage(problem, b);
}

bool better_state(const Problem& problem, const State& a, const State& b) {
  return more_full_size_volume(problem, a, b) ||
         (!more_full_size_volume(problem, b, a) && coverage(problem, a) > coverage(problem, b));
}

State regrow_round(const Problem& problem, const State& state, const Params& params, Observer& observer,
                   const std::vector<char>& active) {
  // Stalled objects first take the orientation in which they are free
  // largest where they stand: growth alone turns them π/12 a step from
  // the local optimum they stalled in.
  const State turned = reorient_stalled(problem, state, active, kReorientTurns, params.seed, kReorientGain);
  State shrunk = turned;
  for (std::size_t j = 0; j < shrunk.objects.size(); ++j) {
    ObjectState& o = shrunk.objects[j];
    if (o.pose.scale < 1.0 && (active.empty() || active[j])) {
      o.pose.scale *= params.growth.regrow_shrink;
      o.contacts.clear();  // the jam they describe is what the round undoes
    }
  }
  const State guarded = guard_step(problem, turned, shrunk, params.growth.backoff_halvings);
  return continuous_growth(problem, guarded, params, observer, -1.0, active);
}

State regrow_stalled(const Problem& problem, const State& state, const Params& params, Observer& observer) {
  State best = state;
  State current = state;
  int since_best = 0;
  const StageBudget share = observer.share_of_rest(params.growth.regrow_time_share);
  for (int round = 0; !observer.should_stop(); ++round) {
    if (params.growth.regrow_rounds <= 0 || count_full_size(current) == int(current.objects.size())) break;
    if (observer.has_budget() ? since_best >= params.growth.regrow_rounds : round >= params.growth.regrow_rounds)
      break;
    observer.set_round(round + 1);
    current = regrow_round(problem, current, params, observer);
    ++since_best;
    const bool gained = more_full_size_volume(problem, current, best);
    if (better_state(problem, current, best)) best = current, since_best = 0;
    if (observer.exhausted(share) && !gained) {
      observer.on_message("regrow: its share of the budget is used and the last round brought no object to full size");
      break;
    }
  }
  observer.set_round(0);
  return best;
}

}  // namespace ipack::engine
