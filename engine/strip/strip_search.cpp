#include "engine/strip/strip_search.h"

#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "engine/pack.h"
#include "engine/work_units.h"
#include "geometry/random.h"
#include "geometry/shapes.h"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <limits>

namespace ipack::engine {

namespace {

// The first lowering takes this share of the height; each lowering that does
// not come apart halves it, down to kFinalStep (where a run without a time or
// work limit ends).
constexpr double kFirstStep = 0.05;
constexpr double kFinalStep = 0.001;
// Relaxations per ceiling: the lowered layout, then retries with its most
// overlapping object moved.
constexpr int kStrikes = 3;

struct Search {
  const Problem& problem;
  const Params& params;
  Observer& observer;
  const OverlapRelaxation& relaxation;
  geometry::Rng rng;
  std::vector<char> all;
};

// `best` under a ceiling `removed` lower: objects above a random cut move
// down by `removed` (the slab at the cut disappears), then any object still
// reaching above the ceiling moves down until it does not.
State lowered(const Problem& problem, const State& best, double ceiling, double removed, geometry::Rng& rng) {
  State trial = best;
  const double cut = geometry::uniform(rng, 0.0, ceiling);
  for (std::size_t j = 0; j < trial.objects.size(); ++j) {
    ObjectState& o = trial.objects[j];
    if (o.pose.position.z() > cut) o.pose.position.z() -= removed;
    const geometry::PlacedMesh placed = placed_object(problem, o);
    const double above = placed.box.hi.z() - ceiling;
    if (above > 0.0) o.pose.position.z() -= above;
    o.contacts.clear();
  }
  return trial;
}

// How much each object adds to the energy: the energy without it, taken from
// the energy of all.
std::vector<double> energy_shares(const OverlapRelaxation& relaxation, const State& state, double ceiling) {
  const double total = relaxation.energy(state, ceiling);
  std::vector<double> share(state.objects.size(), 0.0);
  for (std::size_t j = 0; j < state.objects.size(); ++j) {
    State without = state;
    without.objects.erase(without.objects.begin() + static_cast<long>(j));
    share[j] = total - relaxation.energy(without, ceiling);
  }
  return share;
}

// The relaxed state with its most overlapping object at the least
// overlapping of params.relax.turns random poses under the ceiling.
State disturbed(Search& s, const State& relaxed, const Footprint& footprint, double ceiling) {
  State trial = relaxed;
  const std::vector<double> share = energy_shares(s.relaxation, relaxed, ceiling);
  const std::size_t worst = std::max_element(share.begin(), share.end()) - share.begin();
  ObjectState& o = trial.objects[worst];
  const double r = s.problem.shapes[o.shape].radius;
  double best = std::numeric_limits<double>::infinity();
  geometry::ScaledPose best_pose = o.pose;
  for (int t = 0; t < std::max(1, s.params.relax.turns); ++t) {
    o.pose.rotation = random_turn(s.problem.shapes[o.shape].rotation, s.rng, M_PI);
    o.pose.position = Vec3(geometry::uniform(s.rng, 0.0, footprint.width), geometry::uniform(s.rng, 0.0, footprint.depth),
                           geometry::uniform(s.rng, std::min(r, 0.5 * ceiling), std::max(ceiling - r, 0.5 * ceiling)));
    s.observer.add_work(kWorkPerRelaxEvaluation);
    const double e = s.relaxation.energy(trial, ceiling);
    if (e < best) best = e, best_pose = o.pose;
  }
  o.pose = best_pose;
  o.contacts.clear();
  s.observer.add_work(kWorkPerRelaxEvaluation * static_cast<long long>(relaxed.objects.size()));
  return trial;
}

// One relaxation under the ceiling: the relaxed state, and whether it came
// apart exactly.
bool relax_apart(Search& s, const State& trial, double ceiling, State* relaxed_out, int round, double best_height) {
  const RelaxationResult relaxed =
      s.relaxation.relax(trial, s.all, s.params.relax.max_evaluations, &s.observer, ceiling);
  const bool apart = relaxed.settled && !s.observer.interrupted() &&
                     conflicting_objects(s.problem, relaxed.state, s.all).empty();
  Progress pg = progress_of(s.problem, relaxed.state, "strip", 1.0, round, s.observer);
  char detail[200];
  std::snprintf(detail, sizeof detail, "ceiling %.4f (best %.4f): after %d evaluations energy %.3g (deepest %.3g)%s",
                ceiling, best_height, relaxed.evaluations, relaxed.energy, relaxed.deepest,
                apart ? ": apart" : relaxed.settled ? ": but objects cross exactly" : ": overlap left");
  pg.detail = detail;
  s.observer.progress(pg);
  *relaxed_out = relaxed.state;
  return apart;
}

// The box footprint × [0, top].
Mesh strip_box(const Footprint& footprint, double top) {
  return geometry::make_box(Vec3::Zero(), Vec3(footprint.width, footprint.depth, top));
}

// Certifies the latest of `accepted` (lowest height last) that passes the
// exact check in the box of its own height.
void certify_best(const Problem& problem, const std::vector<State>& accepted, const Footprint& footprint,
                  StripResult* result) {
  ValidateOptions options;
  options.clearance = problem.clearance;
  options.wall_clearance = problem.wall_clearance;
  options.check_rotation = true;
  for (auto it = accepted.rbegin(); it != accepted.rend(); ++it) {
    const double height = layout_height(problem, *it);
    const double top = height + problem.solver_wall_clearance();
    Mesh box = strip_box(footprint, top);
    ValidationReport report = validate_items(box, validate_items_of(problem, *it), options);
    if (!report.certified && std::next(it) != accepted.rend()) continue;
    result->state = *it;
    result->container = std::move(box);
    result->top = top;
    result->certificate = std::move(report);
    result->height = height;
    double volume = 0.0;
    for (const ObjectState& o : it->objects) volume += problem.shapes[o.shape].volume;
    result->density = height > 0.0 ? volume / (footprint.width * footprint.depth * height) : 0.0;
    return;
  }
}

StripResult search(const Problem& problem, const State& start, const Footprint& footprint, const Params& params,
                   Observer& observer) {
  StripResult result;
  const OverlapRelaxation relaxation(problem, params.relax.voxels_per_radius, params.relax.sample_spacing,
                                     params.relax.margin, &observer);
  Search s{problem, params, observer, relaxation, geometry::Rng(params.seed), std::vector<char>(start.objects.size(), 1)};
  std::vector<State> accepted{start};
  double best_height = layout_height(problem, start);
  result.curve.push_back({observer.seconds(), best_height});
  double step = kFirstStep;
  while (relaxation.ready() && !observer.should_stop() && (observer.has_budget() || step >= kFinalStep)) {
    step = std::max(step, kFinalStep);
    const double ceiling = best_height * (1.0 - step);
    ++result.lowerings;
    State trial = lowered(problem, accepted.back(), ceiling, best_height - ceiling, s.rng);
    bool kept = false;
    for (int strike = 0; strike < kStrikes && !observer.should_stop(); ++strike) {
      State relaxed;
      ++result.relaxations;
      const bool apart = relax_apart(s, trial, ceiling, &relaxed, result.relaxations, best_height);
      const double height = apart ? layout_height(problem, relaxed) : best_height;
      if (apart && height < best_height) {
        accepted.push_back(std::move(relaxed));
        best_height = height;
        result.curve.push_back({observer.seconds(), best_height});
        ++result.accepted;
        char line[160];
        std::snprintf(line, sizeof line, "strip: height %.4f at %.1f s (ceiling %.4f, step %.4f)", best_height,
                      observer.seconds(), ceiling, step);
        observer.on_message(line);
        kept = true;
        break;
      }
      if (observer.should_stop()) break;
      trial = disturbed(s, relaxed, footprint, ceiling);
    }
    // A kept lowering tries a larger one next; a failed one a smaller one.
    step = kept ? std::min(kFirstStep, 1.5 * step) : 0.5 * step;
    if (!observer.has_budget() && !kept && step < kFinalStep) break;
  }
  result.stop_reason = observer.stop_reason();
  result.work = observer.work();
  certify_best(problem, accepted, footprint, &result);
  return result;
}

}  // namespace

void apply_strip_defaults(Params& params) {
  const RelaxParams defaults;
  if (params.relax.margin == defaults.margin) params.relax.margin = 0.06;
  if (params.relax.max_evaluations == defaults.max_evaluations) params.relax.max_evaluations = 500;
  params.lod.edge_ratios.clear();  // only growth reads the coarser levels
  if (params.screen_voxels_per_radius == Params{}.screen_voxels_per_radius) params.screen_voxels_per_radius = 16.0;
}

double layout_height(const Problem& problem, const State& state) {
  double top = -std::numeric_limits<double>::infinity();
  for (const ValidateItem& item : validate_items_of(problem, state))
    for (const Vec3& v : item.mesh->vertices) top = std::max(top, item.pose.apply(v).z());
  return top;
}

StripResult minimize_height(const Problem& problem, const State& start, const Footprint& footprint,
                            const Params& params, Observer& observer) {
  if (params.threads <= 0) return search(problem, start, footprint, params, observer);
  tbb::task_arena arena(params.threads);
  return arena.execute([&] { return search(problem, start, footprint, params, observer); });
}

}  // namespace ipack::engine
