#include "apps/param_table.h"

#include <cmath>
#include <limits>
#include <cstdio>

namespace ipack::apps {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string bound_text(double v, bool integer) {
  char buf[40];
  if (integer && std::abs(v) < 9e18)
    std::snprintf(buf, sizeof buf, "%lld", (long long)v);
  else
    std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

bool ValueRange::contains(double value) const {
  return std::isfinite(value) && value >= lo && value <= hi && (!integer || value == std::floor(value));
}

std::string ValueRange::text() const {
  const std::string kind = integer ? "a whole number" : "a number";
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return integer ? kind + " from " + bound_text(lo, true) + " to " + bound_text(hi, true)
                   : kind + " in [" + bound_text(lo, false) + ", " + bound_text(hi, false) + "]";
  if (has_lo) return kind + " >= " + bound_text(lo, integer);
  if (has_hi) return kind + " <= " + bound_text(hi, integer);
  return integer ? kind : "a finite number";
}

std::vector<ParamField> param_fields(engine::Params& p) {
  return {
      {"initial-coverage", "r: objects are selected until their volume would pass r * V(container) (paper: 0.3); "
       "0 = from the scene: 0.3 counted on the objects' convex hull volumes, which starts fewer spindly or "
       "branching objects (report.json 'selection' says what was used)",
       &p.placement.initial_coverage, 0.0, 1.0},
      {"initial-scale", "start scale of every object (paper: 0.1)", &p.placement.initial_scale, 1e-4, 1.0},
      {"samples-per-object", "interior points per object of the discrete power diagram",
       &p.placement.samples_per_object, 8, 100000},
      {"lloyd-rounds", "centroid steps of the power diagram", &p.placement.lloyd_rounds, 0, 1000},
      {"grid-start", "1: power-diagram sites start at grid cell centres inside the container (orders equal "
       "objects into a lattice); 0: at random interior points", &p.placement.grid_start, 0, 1},
      {"initial-rotation",
       "start orientations: uniformly random when >= pi, else the mesh's own orientation turned by at most this "
       "many radians (the paper's 'rotation disturbance' of Fig. 12/14)",
       &p.placement.initial_rotation, 0.0, 3.2},
      {"orient-start",
       "1: each object starts in the orientation, of its random start turn and the turns that put its own or "
       "principal axes along the container's axes and diagonals, that fits its power cell largest; 0: the random turn",
       &p.placement.orient_start, 0, 1},
      {"solid-first",
       "1: the initial selection takes the most solid shapes first, "
       "volume / convex hull volume, random among copies of one shape (coverage counts volume; a spindly part "
       "holds the room of its hull); 0: all candidates in random order, as the paper",
       &p.placement.solid_first, 0, 1},
      {"barrier-step", "interval between scale barriers (paper: 0.1)", &p.growth.barrier_step, 0.01, 1.0},
      {"iterations", "itn_max: growth iterations per barrier", &p.growth.iterations_per_barrier, 1, 1000},
      {"final-iterations", "iteration cap at the last barrier (1.0); it stops earlier when progress stalls",
       &p.growth.final_iterations, 1, 100000},
      {"max-rotation", "rotation bound per step and axis, radians (paper: pi/12)", &p.growth.max_rotation, 0.0,
       3.14159},
      {"sample-spacing", "surface sample spacing, times each object's bounding radius", &p.growth.sample_spacing,
       0.005, 1.0},
      {"regrow-rounds", "rounds that shrink objects stalled below full size by --regrow-shrink and regrow them; with "
       "--time-limit, rounds go on until the limit or this many rounds in a row without improvement",
       &p.growth.regrow_rounds, 0, 1000},
      {"regrow-shrink", "scale factor of a regrow round (paper: 0.9)", &p.growth.regrow_shrink, 0.1, 0.999},
      {"regrow-time-share", "with --time-limit or --work-limit: share of the budget left at their start the regrow "
       "rounds may use; past it they go on only while each round brings more objects to full size",
       &p.growth.regrow_time_share, 0.0, 1.0},
      {"contact-life", "iterations a contact found by the exact overlap guard keeps its separating plane (0 = off)",
       &p.growth.contact_life, 0, 1000},
      {"replace-trials", "replacement (paper 4.5): random orientations per suitability score of an unplaced object "
       "in a stalled object's cell (paper: 20; 0 = no replacement)", &p.replace.trials, 0, 1000},
      {"replace-shapes", "replacement: unplaced shapes scored per stalled object, the closest in volume (0 = all)",
       &p.replace.max_shapes, 0, 100000},
      {"swap-rounds", "object swapping (paper 4.3): rounds of the outer loop, each a swapping pass and growth, "
       "until a round adds no full-size volume (paper: 8; 0 = no swapping)", &p.swap.rounds, 0, 1000},
      {"swap-trials", "swapping: random orientations per suitability score of a shape in another object's cell",
       &p.swap.trials, 1, 1000},
      {"swap-time-share", "with --time-limit or --work-limit: share of the budget left at its start the swapping "
       "rounds may use", &p.swap.time_share, 0.0, 1.0},
      {"fill-failures", "hole filling (paper 4.6): rounds in a row that place no unplaced object before it stops, "
       "without --time-limit (with one it runs until the limit or no hole is left; 0 = no hole filling)",
       &p.fill.max_failures, 0, 1000},
      {"fill-compaction", "hole filling: steps in which objects at full size settle downward (-z) before each "
       "round, gathering the free space into holes at the top (0 = none)", &p.fill.compaction_steps, 0, 1000},
      {"fill-batch", "hole filling: holes filled at once per round, one object each, the largest holes apart from "
       "one another (0 = all such holes, up to the unplaced count)", &p.fill.batch, 0, 100000},
      {"hole-detector", "hole filling: how holes are found: 0 exact distances at random interior probes, 1 maxima "
       "of the free-space distance field (OpenVDB), refined exactly, 2 Delaunay circumspheres of the surface "
       "samples, refined exactly", &p.fill.hole_detector, 0, 2},
      {"field-voxels", "free-space field: voxels per radius of the smallest shape", &p.fill.field_voxels, 2.0, 64.0},
      {"fill-screen", "hole filling: 1 rejects shape-hole pairs that cannot work (inscribed radius, overlap with the "
       "free-space field at the best of 8 turns) before any trial, 0 tries every pair", &p.fill.screen, 0, 1},
      {"relax-attempts", "insertion by relaxation (our addition): newcomers put at full size into the largest holes, "
       "all objects then shifting to remove the overlap; attempts in a row that fail before it stops "
       "(0 = no such stage)", &p.relax.attempts, 0, 100000},
      {"relax-evaluations", "insertion by relaxation: energy evaluations per attempt", &p.relax.max_evaluations, 1,
       1000000},
      {"relax-turns", "insertion by relaxation: random turns per newcomer, spread over the largest holes it has not failed in (at least 2 each); the least overlapping hole and turn start",
       &p.relax.turns, 1, 10000},
      {"relax-time-share", "insertion by relaxation: with --time-limit, the share of the time left at its start it "
       "may use before hole filling takes over", &p.relax.time_share, 0.0, 1.0},
      {"relax-margin", "insertion by relaxation: clearance asked between surfaces, times the smallest object's "
       "bounding radius", &p.relax.margin, 0.0, 0.5},
      {"clearance",
       "gap kept between every two items, in mesh units (certified, kept by every stage; e.g. 0.01 for 1 % "
       "of a unit object). report.json's clearance adds the written files' margin",
       &p.clearance, 0.0, kInfinity},
      {"wall-clearance",
       "gap kept between every item and the container's wall, in mesh units (negative: --clearance)",
       &p.wall_clearance, -1.0, kInfinity},
      {"lod-alpha", "alpha of the level-of-detail curve rho(k) (paper: 0.05)", &p.lod.alpha, 1e-4, 1.0},
      {"lod-beta", "beta of rho(k), in (0,1) (paper: 0.5)", &p.lod.beta, 0.01, 0.99},
      {"pipeline", "0: chosen from the scene (fill when growth's initial selection would exceed 100 objects "
       "or every shape is at least 0.55 solid, volume / convex hull volume, and no --initial-coverage is asked; "
       "report.json 'pipeline'), 1: growth from small scales (the paper's), 2: fill from the empty container, "
       "objects settling, then settling and fill rounds while a round adds 5 or more, then insertion by "
       "relaxation", &p.pipeline, 0, 2},
      {"restarts", "with --time-limit or --work-limit: when the stages end by themselves with candidates left "
       "out and the budget left holds the time the last run took to reach its result (its last new high of "
       "objects at full size), run them again from the empty container "
       "with another seed, at most this many times, and keep the best certified result (report.json 'runs'; "
       "0: never)", &p.restarts, 0, 1000000},
      {"solver-vertices", "an input mesh with more vertices is replaced in the solver's approximations by a "
       "decimated proxy of this many; the exact checks and the certificate use the original (0 = never)",
       &p.lod.max_solver_vertices, 0, 100000000},
  };
}

ValueRange value_range(const ParamField& field) {
  return {field.lo, field.hi, std::holds_alternative<int*>(field.field)};
}

const ParamField* find_param(const std::vector<ParamField>& fields, const std::string& name) {
  for (const ParamField& f : fields)
    if (name == f.name) return &f;
  return nullptr;
}

std::string json_key(const ParamField& field) {
  std::string key = field.name;
  for (char& c : key) c = c == '-' ? '_' : c;
  return key;
}

}  // namespace ipack::apps
