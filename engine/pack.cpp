#include "engine/pack.h"

#include "engine/combinatorial/enlargement.h"
#include "engine/combinatorial/hole_filling.h"
#include "engine/combinatorial/relaxed_insertion.h"
#include "engine/combinatorial/replacement.h"
#include "engine/combinatorial/swapping.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/regrow.h"
#include "engine/object_geometry.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>
#include <unordered_map>

namespace ipack::engine {

namespace {

// Runs one stage on `before` and records its time, its work and what it added.
template <class F>
State run_stage(const Problem& problem, std::vector<StageRecord>& records, const char* name, const State& before,
                Observer& observer, F&& stage) {
  observer.enter_stage(name);
  StageRecord r;
  r.name = name;
  r.full_size_before = count_full_size(before);
  r.full_size_coverage_before = full_size_coverage(problem, before);
  r.coverage_before = coverage(problem, before);
  const double start = observer.seconds();
  const long long work_start = observer.work();
  State after = stage();
  r.seconds = observer.seconds() - start;
  r.work = observer.work() - work_start;
  r.full_size_after = count_full_size(after);
  r.full_size_coverage_after = full_size_coverage(problem, after);
  r.coverage_after = coverage(problem, after);
  records.push_back(std::move(r));
  return after;
}

// "regrow: +12 at full size (18 -> 30), full-size coverage +3.10 %, 45.2 s"
std::string describe(const StageRecord& r) {
  char line[256];
  std::snprintf(line, sizeof line, "%s: %+d at full size (%d -> %d), full-size coverage %+.2f %%, %.1f s",
                r.name.c_str(), r.full_size_after - r.full_size_before, r.full_size_before, r.full_size_after,
                100.0 * (r.full_size_coverage_after - r.full_size_coverage_before), r.seconds);
  return line;
}

// Same objects (candidate and pose, bit for bit) and the same unplaced candidates.
bool same_objects(const State& a, const State& b) {
  if (a.objects.size() != b.objects.size() || a.unplaced != b.unplaced) return false;
  for (std::size_t j = 0; j < a.objects.size(); ++j) {
    const geometry::ScaledPose &p = a.objects[j].pose, &q = b.objects[j].pose;
    if (a.objects[j].candidate != b.objects[j].candidate || p.scale != q.scale || p.rotation != q.rotation ||
        p.position != q.position)
      return false;
  }
  return true;
}

// Objects below full size are dropped (paper §4.2: only objects at their
// original size count); full-size ones get scale exactly 1.
State keep_full_size(const State& state, int* dropped) {
  State out;
  out.unplaced = state.unplaced;
  *dropped = 0;
  for (const ObjectState& o : state.objects) {
    if (o.pose.scale >= 1.0) {
      out.objects.push_back(o);
      out.objects.back().pose.scale = 1.0;
    } else {
      out.unplaced.push_back(o.candidate);
      ++*dropped;
    }
  }
  std::sort(out.unplaced.begin(), out.unplaced.end());
  return out;
}

// A certified state to certify the next one against: its objects that are
// still there at the same pose bit for bit, and their pairs, need no test.
struct CertifiedBase {
  const State* state = nullptr;   ///< null: certify everything
  double distance_tolerance = 0;  ///< of its report: a larger one would refuse gaps it passed
};

// Per object of `state`: 1 unless `base` has the same candidate at the same pose, bit for bit.
std::vector<char> changed_since(const State& state, const State& base) {
  std::unordered_map<int, const ObjectState*> before;
  for (const ObjectState& o : base.objects) before[o.candidate] = &o;
  std::vector<char> changed(state.objects.size(), 1);
  for (std::size_t j = 0; j < state.objects.size(); ++j) {
    const ObjectState& o = state.objects[j];
    const auto it = before.find(o.candidate);
    if (it == before.end()) continue;
    changed[j] = same_pose(o.pose, it->second->pose) ? 0 : 1;
  }
  return changed;
}

// The growth guard checks every step in the solver's own arithmetic; the
// layout file uses R·v + (p − R·c0), which can differ in the last bit. Drop
// whatever the exact certifier rejects, worst offender first, until it passes.
// The certificate asks for the problem's clearance, so that the float files
// written from the layout (STL, 3MF) certify too. With a base (a checkpoint,
// itself certified), only the objects that changed since are tested against
// everything (ValidateOptions::tested); *full tells whether every pair was.
State certify(const Problem& problem, State state, ValidationReport* report, int* dropped, CertifiedBase base = {},
              bool* full = nullptr) {
  *dropped = 0;
  for (;;) {
    ValidateOptions options;
    options.clearance = problem.clearance;
    options.wall_clearance = problem.wall_clearance;
    options.check_rotation = true;  // every stage keeps restricted rotations exact
    if (base.state) options.tested = changed_since(state, *base.state);
    const bool incremental = std::count(options.tested.begin(), options.tested.end(), 0) > 0;
    if (!incremental) options.tested.clear();
    *report = validate_items(problem.container, validate_items_of(problem, state), options);
    if (incremental && report->distance_tolerance > base.distance_tolerance) {
      base = {};  // the base's gaps were passed at a smaller rounding bound: test them again
      continue;
    }
    if (full) *full = !incremental;
    if (report->certified) return state;
    std::vector<int> blame(state.objects.size(), 0);
    for (const Violation& v : report->violations) {
      if (v.item_a >= 0) ++blame[v.item_a];
      if (v.item_b >= 0) ++blame[v.item_b];
    }
    const size_t worst = std::max_element(blame.begin(), blame.end()) - blame.begin();
    state.unplaced.push_back(state.objects[worst].candidate);
    state.objects.erase(state.objects.begin() + worst);
    std::sort(state.unplaced.begin(), state.unplaced.end());
    ++*dropped;
  }
}

}  // namespace

std::vector<ValidateItem> validate_items_of(const Problem& problem, const State& state) {
  std::vector<ValidateItem> items;
  for (const ObjectState& o : state.objects) {
    const Shape& shape = problem.shapes[o.shape];
    items.push_back({&shape.mesh, o.pose.rigid(shape.centroid), shape.volume, shape.rotation});
  }
  return items;
}

namespace {

// The progress line that says which pipeline runs and why.
std::string pipeline_message(const PipelineChoice& choice) {
  char line[256];
  std::snprintf(line, sizeof line,
                "pipeline: %s (%s%d objects in growth's selection, fill above %d; least solidity %.3f, fill from %.2f)",
                pipeline_name(choice.pipeline), choice.chosen_by_scene ? "scene: " : "--pipeline; scene: ",
                choice.growth_selection, kFillPipelineSelection, choice.least_solidity, kFillPipelineSolidity);
  return line;
}

// "hole filling", "hole filling 2", ...
std::string turn_name(const char* stage, int turn) {
  return turn == 1 ? stage : std::string(stage) + " " + std::to_string(turn);
}

// After a relaxation turn that added objects, hole filling's turn may cost
// what this many objects cost that turn (its time and work per object
// added), within its share of the rest: on the mixed scenes its turn took
// 50-95 s and placed nothing while relaxation placed one object per 10 s.
// A hole filling that gains keeps its turns; the budget left when both sit
// out still goes to hole filling ("hole filling (rest)").
constexpr double kFillTurnObjects = 3.0;

// The share of the budget left that hole filling's turn gets: `cap`, or less
// when relaxation's last turn added objects at `seconds_per_object` and
// `work_per_object` (infinite when it added none).
double fill_turn_share(const Observer& observer, double cap, double seconds_per_object, double work_per_object) {
  double share = cap;
  const double time_left = observer.time_limit() - observer.seconds();
  if (observer.has_time_limit() && time_left > 0.0)
    share = std::min(share, kFillTurnObjects * seconds_per_object / time_left);
  const double work_left = static_cast<double>(observer.work_limit() - observer.work());
  if (observer.has_work_limit() && work_left > 0.0)
    share = std::min(share, kFillTurnObjects * work_per_object / work_left);
  return share;
}

// The insertion stages take turns while they gain (issue 11 §1: the time
// goes where it adds objects): objects still below full size set to it, then
// unplaced ones at full size into the largest holes, everyone near shifting
// to make room (insertion by relaxation, our addition); then hole filling
// (§4.6) until its rounds fail params.fill.max_failures times in a row. A
// stage whose turn adds nothing sits out the later turns. With a time or
// work limit the budget left when both have dropped out goes, as before the
// turns, to hole filling until no hole is left and then to relaxation.
// On the mixed torus scene of issue 11 (seed 1, 300 s) hole filling had
// spent 91 s on rounds that placed one object, while relaxation, stopped by
// its time share at 210 s, was still placing one every 8 s.
template <class Stage>
void insertion_turns(const Problem& problem, const Params& params, Observer& observer, State& state, Stage& stage,
                     ScreenCounts& screen) {
  bool relax_gains = true, fill_gains = true;
  RelaxationGrids grids;  // built at the first relaxation turn, kept for the others
  HoleFinder finder(problem, params);  // its field built at the first hole-filling turn, kept in step after
  const double infinity = std::numeric_limits<double>::infinity();
  double seconds_per_object = infinity, work_per_object = infinity;  // relaxation's last turn
  for (int turn = 1; (relax_gains || fill_gains) && !observer.should_stop() && (turn == 1 || !state.unplaced.empty());
       ++turn) {
    if (relax_gains) {
      const double before = full_size_coverage(problem, state);
      const int count = count_full_size(state);
      const double seconds = observer.seconds();
      const long long work = observer.work();
      const std::string name = turn_name("relaxation", turn);
      stage(name.c_str(), [&] { return insert_by_relaxation(problem, state, params, observer, &grids); });
      relax_gains = full_size_coverage(problem, state) > before;
      const int added = count_full_size(state) - count;
      seconds_per_object = added > 0 ? (observer.seconds() - seconds) / added : infinity;
      work_per_object = added > 0 ? static_cast<double>(observer.work() - work) / added : infinity;
    }
    if (fill_gains && !observer.should_stop()) {
      const double before = full_size_coverage(problem, state);
      const std::string name = turn_name("hole filling", turn);
      // At most what relaxation leaves (1 - --relax-time-share): the two
      // split each remainder as they did the whole budget before the turns.
      const double share =
          fill_turn_share(observer, 1.0 - params.relax.time_share, seconds_per_object, work_per_object);
      stage(name.c_str(), [&] { return fill_holes(problem, state, params, observer, share, &screen, &finder); });
      fill_gains = full_size_coverage(problem, state) > before;
    }
  }
  if (!observer.has_budget() || observer.should_stop() || state.unplaced.empty()) return;
  stage("hole filling (rest)",
        [&] { return fill_holes(problem, state, params, observer, std::nullopt, &screen, &finder); });
  if (observer.should_stop()) return;
  Params rest = params;
  rest.relax.time_share = 1.0;
  stage("relaxation again", [&] { return insert_by_relaxation(problem, state, rest, observer, &grids); });
}

// The growth path after the initial placement: growth from small scales,
// the paper's stages for stalled objects, then the insertion turns.
template <class Stage>
void growth_stages(const Problem& problem, const Params& params, Observer& observer, State& state, Stage& stage,
                   ScreenCounts& screen) {
  stage("continuous growth", [&] { return continuous_growth(problem, state, params, observer); });
  // Shrink-and-regrow rounds while some object is stalled below full size.
  stage("regrow", [&] { return regrow_stalled(problem, state, params, observer); });
  // Objects trade cells where their shapes fit better, then grow on (§4.3, the outer loop).
  stage("swapping", [&] { return swap_rounds(problem, state, params, observer); });
  // Objects still stalled grow into the room their neighbours leave (§4.4).
  stage("enlargement", [&] { return enlarge_stalled(problem, state, params, observer); });
  // Objects still stalled make way for better-suited unplaced ones or leave (§4.5).
  stage("replacement", [&] { return replace_stalled(problem, state, params, observer); });
  insertion_turns(problem, params, observer, state, stage, screen);
}

// `best_coverage`: the full-size coverage of the best result already in hand
// (a restart's): checkpoints at or below it are not handed on.
PackResult run_stages(const Problem& problem, const Params& params, Observer& observer, double best_coverage) {
  PackResult result;
  // The last checkpoint: the full-size objects it was made of, and what
  // certify() made of them (certified against the checkpoint before it:
  // checkpoint_full says whether every pair was tested).
  State checkpoint_input, checkpoint;
  ValidationReport checkpoint_report;
  int checkpoint_dropped = 0;
  bool have_checkpoint = false, checkpoint_full = false;
  // only_if_more: the fill pipeline's settling moves objects without adding
  // any; a checkpoint then would keep no more than the last one.
  auto make_checkpoint = [&](const State& state, bool only_if_more) {
    if (!observer.wants_checkpoints()) return;
    int below = 0;
    State kept = keep_full_size(state, &below);
    if (kept.objects.empty() || (have_checkpoint && same_objects(kept, checkpoint_input))) return;
    if (only_if_more && have_checkpoint && kept.objects.size() <= checkpoint.objects.size()) return;
    if (full_size_coverage(problem, kept) <= best_coverage) return;
    const double start = observer.seconds();
    checkpoint_input = kept;
    const CertifiedBase base =
        have_checkpoint ? CertifiedBase{&checkpoint, checkpoint_report.distance_tolerance} : CertifiedBase{};
    checkpoint = certify(problem, std::move(kept), &checkpoint_report, &checkpoint_dropped, base, &checkpoint_full);
    have_checkpoint = true;
    result.checkpoint_seconds += observer.seconds() - start;
    // The certificate may have dropped objects: then it may not beat the best either.
    if (full_size_coverage(problem, checkpoint) <= best_coverage) return;
    ++result.checkpoints;
    observer.on_checkpoint(checkpoint);
  };

  // A stage of the combinatorial phase: run, record, checkpoint.
  State state;
  auto stage = [&](const char* name, auto&& run) {
    state = run_stage(problem, result.stages, name, state, observer, run);
    observer.on_message(describe(result.stages.back()));
    make_checkpoint(state, false);
  };
  result.pipeline = choose_pipeline(problem, params);
  observer.on_message(pipeline_message(result.pipeline));
  if (result.pipeline.pipeline == Pipeline::kFill) {
    for (int c = 0; c < static_cast<int>(problem.candidates.size()); ++c) state.unplaced.push_back(c);
    fill_pipeline(problem, params, observer, state, [&](const char* name, const std::function<State()>& run) {
      state = run_stage(problem, result.stages, name, state, observer, run);
      observer.on_message(describe(result.stages.back()));
      make_checkpoint(state, true);
    });
  } else {
    state = run_stage(problem, result.stages, "initial placement", State{}, observer,
                      [&] { return initial_placement(problem, params, observer, &result.placement); });
    observer.on_message("initial placement: " + std::to_string(state.objects.size()) + " objects selected, " +
                        std::to_string(result.placement.shrunk) + " shrunk below the start scale");
    growth_stages(problem, params, observer, state, stage, result.screen);
  }
  result.stop_reason = observer.stop_reason();
  result.stopped_early = result.stop_reason != StopReason::kNone;
  result.work = observer.work();
  result.grown = state;

  // The finish is not interrupted: it is what makes the result certified.
  state = run_stage(problem, result.stages, "finish", state, observer, [&] {
    State kept = keep_full_size(state, &result.below_full_size);
    if (have_checkpoint && checkpoint_full && same_objects(kept, checkpoint_input)) {
      result.certificate = checkpoint_report;
      result.dropped_by_certificate = checkpoint_dropped;
      return checkpoint;
    }
    return certify(problem, std::move(kept), &result.certificate, &result.dropped_by_certificate);
  });
  if (result.checkpoints > 0) result.stages.push_back({"checkpoints", result.checkpoint_seconds});
  result.state = std::move(state);
  const Progress done = progress_of(problem, result.state, "done", 0.0, 0, observer);
  observer.progress(done);
  return result;
}

// Restarts (issue 11 §1, the budget goes where it gains): the stages can end
// by themselves long before a time or work limit — fig15's 16 L-pieces at
// 18 s of 600, fig14's at 3 s of 300 — when no stage finds a move that
// gains. Run again from the empty container with another seed, a run can
// end elsewhere; the best certified result is kept. A restart starts only
// when the budget left holds the time the last run took to reach its result
// (its last new high of objects at full size).
std::uint64_t restart_seed(std::uint64_t seed, int restart) {
  return seed ^ (0xd1b54a32d192ed03ull * static_cast<std::uint64_t>(restart));
}

bool restart_fits(const Observer& observer, double seconds, long long work) {
  if (!observer.has_budget() || observer.should_stop()) return false;
  if (observer.has_time_limit() && observer.time_limit() - observer.seconds() < seconds) return false;
  if (observer.has_work_limit() && observer.work_limit() - observer.work() < work) return false;
  return true;
}

// Folds a restart's result into the best so far: `next` replaces it when
// `record.kept`; the runs and the checkpoints handed on stay counted.
void merge_run(PackResult& best, PackResult&& next, const RunRecord& record) {
  std::vector<RunRecord> runs = std::move(best.runs);
  const int checkpoints = best.checkpoints + next.checkpoints;
  const double checkpoint_seconds = best.checkpoint_seconds + next.checkpoint_seconds;
  if (record.kept) {
    for (RunRecord& r : runs) r.kept = false;
    best = std::move(next);
  }
  runs.push_back(record);
  best.runs = std::move(runs);
  best.checkpoints = checkpoints;
  best.checkpoint_seconds = checkpoint_seconds;
}

PackResult run_with_restarts(const Problem& problem, const Params& params, Observer& observer) {
  double started = observer.seconds();
  long long work_before = observer.work();
  observer.watch_gains();
  PackResult best = run_stages(problem, params, observer, -1.0);
  best.runs.push_back({params.seed, static_cast<int>(best.state.objects.size()),
                       full_size_coverage(problem, best.state), observer.seconds() - started, true});
  // When the last run's stages ended (PackResult::stop_reason, ::work).
  StopReason stop_reason = best.stop_reason;
  long long work = best.work;
  for (int restart = 1; restart <= params.restarts && !best.state.unplaced.empty(); ++restart) {
    // Another run fits when the budget left holds what the last one needed
    // to reach its result: fig10a's first run placed its last bunny at
    // 52 s and failed on for 144 s more, ending at 196 s of 300.
    if (!restart_fits(observer, observer.gain_seconds() - started, observer.gain_work() - work_before)) break;
    Params again = params;
    again.seed = restart_seed(params.seed, restart);
    const double best_coverage = full_size_coverage(problem, best.state);
    observer.on_message("restart " + std::to_string(restart) + " (seed " + std::to_string(again.seed) +
                        "): the stages ended with " + std::to_string(best.state.unplaced.size()) +
                        " candidates left out and the budget left holds the time the last run took to reach its result");
    started = observer.seconds();
    work_before = observer.work();
    observer.watch_gains();
    PackResult next = run_stages(problem, again, observer, best_coverage);
    stop_reason = next.stop_reason;
    work = next.work;
    const double coverage = full_size_coverage(problem, next.state);
    const RunRecord record{again.seed, static_cast<int>(next.state.objects.size()), coverage,
                           observer.seconds() - started, coverage > best_coverage};
    observer.on_message("restart " + std::to_string(restart) + ": " + std::to_string(record.placed) + " placed" +
                        (record.kept ? ", better: kept" : ", not better"));
    merge_run(best, std::move(next), record);
  }
  if (best.runs.size() > 1) {
    const auto kept = std::find_if(best.runs.begin(), best.runs.end(), [](const RunRecord& r) { return r.kept; });
    observer.on_message("restarts: the best of " + std::to_string(best.runs.size()) + " runs is run " +
                        std::to_string(kept - best.runs.begin() + 1) + " (seed " + std::to_string(kept->seed) + "), " +
                        std::to_string(kept->placed) + " placed");
  }
  best.stop_reason = stop_reason;
  best.stopped_early = stop_reason != StopReason::kNone;
  best.work = work;
  return best;
}

}  // namespace

PackResult pack(const Problem& problem, const Params& params, Observer& observer) {
  if (params.threads <= 0) return run_with_restarts(problem, params, observer);
  tbb::task_arena arena(params.threads);
  return arena.execute([&] { return run_with_restarts(problem, params, observer); });
}

}  // namespace ipack::engine
