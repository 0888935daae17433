#include "engine/fill/fill_pack.h"

#include "engine/combinatorial/relaxed_insertion.h"
#include "engine/continuous/initial_placement.h"
#include "engine/fill/deposit.h"
#include "engine/fill/fill_layout.h"
#include "engine/fill/placed_scene.h"
#include "engine/fill/settle.h"
#include "engine/object_geometry.h"

#include <algorithm>
#include <string>

namespace ipack::engine {
namespace {

// Without a time or work limit the rounds stop after this many.
constexpr int kMaxFillRounds = 20;
// A settling and fill round that adds fewer objects than this ends the
// rounds; insertion by relaxation (relaxed_insertion.h: the newcomer and its
// 64 nearest objects move) takes the budget left. On the large bench (seed 2,
// 900 s) the rounds from the sixth added 4, 3, 7, 3, 2, 3, 0, 0 objects in
// 25-30 s each and the pipeline ended by itself at 432 s, 35.71 %;
// relaxation after them added 42 objects in the 470 s left (19 in its first
// 50 s), 40.04 %.
constexpr int kFewObjectsPerRound = 5;
// The fill rounds' near pass tries a shape in a hole when the ball of its
// volume is at most this times the hole's radius (fill's default 1.25). On
// the large bench's layout after the held rounds (seed 1, 206 objects,
// `ipack fill --move near`): 1.25 added 7 objects in 12 s, 2.0 22 in 31 s,
// 3.0 32 in 59 s, 5.0 36 in 101 s, 10 34 in 88 s.
constexpr double kNearSizeRatio = 3.0;

double largest_radius(const Problem& problem) {
  double r = 0.0;
  for (const Shape& s : problem.shapes) r = std::max(r, s.radius);
  return r;
}

// A seed per round: each round's turns and slides differ.
std::uint64_t round_seed(const Params& params, int round) {
  return params.seed ^ (0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(round + 1));
}

// The progress a round of stage `name` reports (within the driver's stage):
// `objects` in the container, all at full size, `added` of them by the
// round, `volume` their volume.
Progress round_progress(const Problem& problem, const Observer& observer, const std::string& name, int added,
                        int objects, double volume) {
  Progress pg;
  pg.stage = name;
  pg.within = observer.stage();
  pg.iteration = added;
  pg.full_size = pg.objects = objects;
  pg.requested = problem.requested();
  pg.coverage = volume / problem.container_volume;
  pg.seconds = observer.seconds();
  return pg;
}

}  // namespace

const char* pipeline_name(Pipeline pipeline) { return pipeline == Pipeline::kFill ? "fill" : "growth"; }

PipelineChoice choose_pipeline(const Problem& problem, const Params& params) {
  PipelineChoice choice;
  geometry::Rng rng(params.seed);  // the draw initial_placement makes
  choice.growth_selection = static_cast<int>(select_for_growth(problem, params, rng, nullptr).size());
  for (const Shape& shape : problem.shapes) choice.least_solidity = std::min(choice.least_solidity, solidity(shape));
  if (params.pipeline != 0) {
    choice.chosen_by_scene = false;
    choice.pipeline = params.pipeline == 2 ? Pipeline::kFill : Pipeline::kGrowth;
    return choice;
  }
  // An asked --initial-coverage is the growth path's selection: it keeps growth for a solid scene.
  const bool solid = choice.least_solidity >= kFillPipelineSolidity && !(params.placement.initial_coverage > 0.0);
  const bool fill = choice.growth_selection > kFillPipelineSelection || solid;
  choice.pipeline = fill ? Pipeline::kFill : Pipeline::kGrowth;
  return choice;
}

State fill_round(const Problem& problem, const State& state, const Params& params, int round, Observer& observer,
                 bool move_near) {
  std::vector<ObjectState> fixed;
  std::vector<geometry::RigidTransform> poses;
  double fixed_volume = 0.0;
  for (const ObjectState& o : state.objects) {
    fixed.push_back(o);
    fixed.back().contacts.clear();
    poses.push_back(o.pose.rigid(problem.shapes[o.shape].centroid));
    fixed_volume += problem.shapes[o.shape].volume;
  }
  FillLayoutParams fill;
  fill.settle = true;
  fill.seed = round_seed(params, round);
  fill.move_near = move_near;
  fill.near_size_ratio = kNearSizeRatio;
  const std::string name = round == 1 ? "fill" : "fill " + std::to_string(round);
  auto progress = [&](const FillProgress& p) {
    Progress pg =
        round_progress(problem, observer, name, p.inserted, p.fixed + p.inserted, fixed_volume + p.volume_added);
    pg.detail = std::to_string(p.holes_left) + " holes left, " + std::to_string(p.unplaced) + " candidates left";
    observer.progress(pg);
  };
  FillLayoutResult result = fill_layout(problem, fixed, poses, state.unplaced, fill, params, observer, progress);
  observer.on_message(name + ": " + fill_summary(result));
  return std::move(result.state);
}

State settle_round(const Problem& problem, const State& state, const Params& params, int round, Observer& observer) {
  PlacedScene scene(problem, 2.0 * largest_radius(problem));
  std::vector<geometry::RigidTransform> poses;
  for (const ObjectState& o : state.objects) poses.push_back(o.pose.rigid(problem.shapes[o.shape].centroid));
  scene.add_all(state.objects, poses);
  geometry::Rng rng(round_seed(params, round) ^ 0x5bd1e995ull);
  settle_all(problem, scene, SettleParams{}, rng, observer);
  State out;
  out.unplaced = state.unplaced;
  for (int i = 0; i < scene.size(); ++i) out.objects.push_back(scene.object(i));
  observer.progress(progress_of(problem, out, "settling", 0.0, round, observer));
  return out;
}

namespace {

// Stage "deposition": the unplaced candidates dropped on `state`'s objects.
State deposit_round(const Problem& problem, const State& state, const Params& params, int round, Observer& observer) {
  DepositParams deposit_params;
  deposit_params.seed = round_seed(params, round) ^ 0x94d049bb133111ebull;
  const std::string name = round == 1 ? "deposition" : "deposition " + std::to_string(round);
  auto progress = [&](const DepositProgress& p) {
    observer.progress(round_progress(problem, observer, name, p.added, p.placed, p.volume));
  };
  return deposit(problem, state, deposit_params, observer, progress);
}

}  // namespace

void fill_pipeline(const Problem& problem, const Params& params, Observer& observer, State& state,
                   const StageRunner& stage) {
  stage("deposition", [&] { return deposit_round(problem, state, params, 1, observer); });
  stage("fill", [&] { return fill_round(problem, state, params, 1, observer, false); });
  for (int round = 2; !state.unplaced.empty() && !observer.should_stop() &&
                      (observer.has_budget() || round <= kMaxFillRounds);
       ++round) {
    const std::size_t before = state.objects.size();
    const std::string settling = "settling " + std::to_string(round);
    stage(settling.c_str(), [&] { return settle_round(problem, state, params, round, observer); });
    if (observer.should_stop()) break;
    // The holes that took nothing held are offered again, the items around
    // each moving to make room (near_insertion.h): on the large bench's
    // layout where held rounds added 1-2 objects each, that added 32.
    const std::string filling = "fill " + std::to_string(round);
    stage(filling.c_str(), [&] { return fill_round(problem, state, params, round, observer, true); });
    if (state.objects.size() < before + kFewObjectsPerRound) break;
  }
  // Insertion by relaxation takes the budget left, in turns: when a turn
  // ends (its attempts failing params.relax.attempts times in a row) having
  // added objects, a settling round packs the layout down and another turn
  // starts there; the first turn that adds nothing ends the pipeline (so it
  // ends by itself without a limit too).
  Params rest = params;
  rest.relax.time_share = 1.0;
  RelaxationGrids grids;  // built once for every turn
  relaxation_turns(
      state, observer, stage, [&] { return insert_by_relaxation(problem, state, rest, observer, &grids); },
      [&](int turn) { return settle_round(problem, state, params, kMaxFillRounds + turn, observer); });
}

void relaxation_turns(const State& state, const Observer& observer, const StageRunner& stage,
                      const std::function<State()>& relax, const std::function<State(int turn)>& settle) {
  for (int turn = 1; !observer.should_stop() && !state.unplaced.empty(); ++turn) {
    const std::size_t before = state.objects.size();
    const std::string relaxation = turn == 1 ? "relaxation" : "relaxation " + std::to_string(turn);
    stage(relaxation.c_str(), relax);
    if (state.objects.size() == before || observer.should_stop() || state.unplaced.empty()) break;
    const std::string settling = "settling after " + relaxation;
    stage(settling.c_str(), [&] { return settle(turn); });
  }
}

}  // namespace ipack::engine
