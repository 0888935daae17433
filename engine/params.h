#pragma once
// Algorithm settings with the paper's defaults (STYLE.md rule 6). File paths
// and output choices live in apps/, not here.

#include <cstdint>
#include <vector>

namespace ipack::engine {

struct PlacementParams {
  /// r: select objects until Σ V(B) would pass r·V(C) (§4.1). 0: chosen
  /// from the scene (select_for_growth in initial_placement.h).
  double initial_coverage = 0.0;
  double initial_scale = 0.1;       ///< objects start shrunk to this scale (§4.1, "10 %")
  int samples_per_object = 200;     ///< interior points of the discrete power diagram per object
  int lloyd_rounds = 30;            ///< centroid (Lloyd) steps of the power diagram
  int grid_start = 1;               ///< 1: diagram sites start on a grid inside the container; 0: at random interior points
  double capacity_tolerance = 0.03; ///< relative error allowed on each cell's capacity
  /// Start orientation: uniformly random when >= π, otherwise the input
  /// orientation turned by at most this angle (radians) about a random axis —
  /// the "rotation disturbance" of the paper's Fig. 12 and 14 experiments.
  double initial_rotation = 3.141592653589793;
  /// 1: each object starts in the orientation, of its random start turn and
  /// its symmetry-aware ones (orientation_choice.h), that fits its power cell
  /// largest; 0: in the random start turn.
  int orient_start = 1;
  /// 1: the selection takes the most solid shapes first (volume over convex
  /// hull volume; random among copies of one shape): coverage counts volume,
  /// and a spindly part holds the room of its hull. 0: all in random order
  /// (the paper's scenes have one shape, where both are the same).
  int solid_first = 1;
};

struct GrowthParams {
  double barrier_step = 0.1;          ///< interval between scale barriers b_i (§4.2)
  int iterations_per_barrier = 6;     ///< itn_max: growth iterations per barrier
  int final_iterations = 40;          ///< iteration cap at the last barrier (1.0), which stops earlier when progress stalls
  double max_rotation = 0.2617993877991494;  ///< |θ_k| bound per step, π/12 (§4.2.2)
  int max_nlp_evaluations = 200;      ///< NLopt evaluation cap per object and step
  int backoff_halvings = 6;           ///< step halvings before an overlapping step is undone
  double sample_spacing = 0.3;        ///< surface sample spacing, times the object's bounding radius
  int regrow_rounds = 8;              ///< rounds of shrink-and-regrow for objects stalled below full size (N = 8 in the paper's outer loop); with a time or work limit, rounds in a row without improvement
  double regrow_shrink = 0.9;         ///< scale factor applied to stalled objects at the start of a round (paper §4.5: 0.9)
  /// With a time or work limit: share of the budget left at its start that the
  /// regrow rounds may use; past it they go on only while each round brings
  /// more objects to full size, so that a stage gaining little leaves the
  /// budget to the stages after it.
  double regrow_time_share = 0.5;
  int contact_life = 8;               ///< iterations a contact found by the exact guard keeps its separating plane
  double container_sample_spacing = 0.5; ///< container sample spacing, times the mean object sample spacing at current scale
  double jitter = 1e-7;               ///< relative jitter of tetrahedralization sites
};

struct FillParams {
  int max_failures = 3;    ///< rounds in a row without gain after which hole filling stops when there is no time or work limit (0 = no hole filling)
  int probes = 4000;       ///< interior points probed for the largest empty ball
  int max_rounds = 0;      ///< insertion rounds in all (0 = until max_failures or the time or work limit)
  int compaction_steps = 10;  ///< steps objects at full size settle downward before each round (0 = none)
  int batch = 1;           ///< holes filled per round, each with one object (0 = every hole found apart from the others)
  int hole_detector = 1;   ///< how holes are found (engine/combinatorial/hole_detection.h): 0 exact probes, 1 free-space field maxima, 2 Delaunay circumspheres
  double field_voxels = 8; ///< free-space field: voxels per smallest shape radius
  int screen = 1;          ///< 1: the feasibility screen (engine/combinatorial/feasibility.h) rejects shape-hole pairs before any trial
};

struct RelaxParams {
  int attempts = 30;              ///< insertions in a row that fail before insertion by relaxation stops (0 = no such stage)
  int max_evaluations = 1500;     ///< energy evaluations per relaxation (L-BFGS)
  int turns = 16;                 ///< random turns tried per newcomer; the least overlapping one starts
  double time_share = 0.6;        ///< with a time or work limit: share of the budget left at its start the stage may use (hole filling gets the rest)
  double margin = 0.01;           ///< clearance the relaxation asks between surfaces, times the smallest bounding radius
  double sample_spacing = 0.08;   ///< surface sample spacing of the relaxation, times the bounding radius
  double voxels_per_radius = 24;  ///< distance grid points per bounding radius
};

struct ReplaceParams {
  int trials = 4;       ///< random orientations per suitability score (paper Algorithm 2: 20; 0 = no replacement)
  int max_shapes = 3;   ///< unplaced shapes scored per stalled object, the closest in volume (0 = all)
};

struct SwapParams {
  int rounds = 8;             ///< outer loop (paper §4.3: N = 8): swapping then growth, until a round gains nothing (0 = no swapping)
  int trials = 2;             ///< random orientations per suitability score of a shape in another object's cell
  double time_share = 0.25;   ///< with a time or work limit: share of the budget left at its start the outer loop may use
};

struct LodParams {
  double alpha = 0.05;   ///< α of ρ(k) (§4.2.3)
  double beta = 0.5;     ///< β of ρ(k)
  std::vector<double> edge_ratios = {0.05, 0.07, 0.1, 0.16, 0.22, 0.35, 0.5, 0.75};  ///< precomputed levels besides the finest
  /// The finest level the solver works on (growth samples, relaxation
  /// samples) has at most this many vertices: a finer input is replaced there
  /// by a Lindstrom–Turk proxy, and only the exact checks (guard, hole
  /// distances, certificate) read the original (0 = always the original).
  int max_solver_vertices = 2000;
};

struct Params {
  PlacementParams placement;
  GrowthParams growth;
  LodParams lod;
  ReplaceParams replace;
  SwapParams swap;
  RelaxParams relax;
  FillParams fill;
  /// Gap kept between every two items, in mesh units (certified; the solver
  /// keeps it in every stage). 0: items may come as close as the written
  /// files allow (Problem::written_margin).
  double clearance = 0.0;
  /// Gap kept between every item and the container's wall; negative: the
  /// same as `clearance`.
  double wall_clearance = -1.0;
  /// Resolution of the overlap screen's level sets (Shape::level_set), in
  /// voxels per shape's bounding radius; the container's field gets a quarter
  /// of it per smallest shape radius. Coarser fields screen fewer close pairs
  /// (more exact tests) but build faster (strip packing: 16).
  double screen_voxels_per_radius = 48.0;
  /// Which pipeline pack() runs (engine/fill/fill_pack.h): 0 chosen from
  /// the scene, 1 growth from small scales (the paper's), 2 fill and settling.
  int pipeline = 0;
  /// With a time or work limit, when the stages end by themselves with
  /// candidates left out and the budget left holds the time the last run
  /// took to reach its result (Observer::gain_seconds), they run again from the start with another seed, at most this
  /// many times; the best certified result is kept (engine/pack.cpp).
  int restarts = 100;
  std::uint64_t seed = 1;  ///< every random choice derives from it
  int threads = 0;         ///< pack() and grow_step() run their parallel loops in a task arena of this many threads (0 = TBB's default: all cores, or what a tbb::global_control allows)
};

}  // namespace ipack::engine
