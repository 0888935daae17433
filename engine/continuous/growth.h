#pragma once
// Continuous growth (paper §4.2, Algorithm 1): objects grow, turn and move
// inside their CAT cells under a rising sequence of scale barriers. The state
// is intersection-free after every iteration (engine/continuous/overlap_guard.h).

#include "engine/observer.h"
#include "engine/params.h"
#include "engine/problem.h"
#include "engine/state.h"

namespace ipack::engine {

/// What one growth iteration did and where its time went.
struct GrowthStats {
  int points = 0;             ///< tetrahedralization sites (objects + container)
  int tets = 0;               ///< tetrahedra
  long constraints = 0;       ///< half-spaces over all solved objects
  int solved = 0;             ///< objects whose program was solved (all, or the active ones)
  int placed = 0;             ///< objects whose meshes the step placed (all, or the active ones and their context)
  int grown = 0;              ///< objects whose scale rose after the guard
  int backed_off = 0;         ///< objects whose step the guard halved at least once
  int reverted = 0;           ///< objects the guard put back to their old pose
  int contacts = 0;           ///< contact points the guard added as samples
  int guard_checks = 0;       ///< the guard's object/object and object/container checks
  int guard_screened = 0;     ///< of those, settled by the level-set screen
  double max_scale_gain = 0.0; ///< largest relative scale increase s_new/s_old − 1
  long nlp_evaluations = 0;   ///< NLopt evaluations over all solved objects
  double min_step_fraction = 1.0;  ///< smallest verified λ of a solved object (1 = solver's answer kept)
  bool tetrahedralize_failed = false;  ///< the state was returned unchanged
  double seconds_samples = 0.0;
  double seconds_tetrahedralize = 0.0;
  double seconds_constraints = 0.0;
  double seconds_nlp = 0.0;
  double seconds_guard = 0.0;
  double seconds_total = 0.0;
};

/// Options of one iteration beyond Params.
struct GrowthStepOptions {
  double barrier = 1.0;     ///< cap of s·f (the stage also caps at 1; `ipack grow` does not)
  bool finest_lod = false;  ///< always use the original mesh's samples (one-object growth)
  /// Objects solved this step (empty: all); the others keep their poses and
  /// only bound the solved ones. Objects far from every solved one (see
  /// kContextReach in growth.cpp) leave the tetrahedralization altogether,
  /// so a local step costs what its neighbourhood costs.
  std::vector<char> active;
  /// Growth in CDT cells (paper §4.4): near a neighbour, a solved object's
  /// samples may advance up to the neighbour's surface instead of halfway to
  /// it, with a wider reach. Meant for solved objects with no solved neighbour.
  bool cdt_cells = false;
  /// Compaction (nonzero unit vector): objects at the barrier move as far
  /// along it as their cells allow instead of centring (GrowthNlpProblem::drift);
  /// objects below it grow as usual.
  Vec3 drift = Vec3::Zero();
};

/// One iteration of Algorithm 1's inner loop: samples of every object's LOD
/// and of the container, Delaunay tetrahedralization, CAT constraints plus
/// exact planes near the wall and near neighbours, every object's program in
/// parallel (results independent of thread count), the step applied with the
/// scale capped at the barrier (objects at or above it keep their size but
/// may centre and turn), then the overlap guard (level-set screen, exact test).
/// @param problem the problem (shapes with LOD samples, container queries)
/// @param state an intersection-free state
/// @param options barrier and LOD choice; the barrier is used as given (no cap at 1)
/// @param params growth and LOD settings
/// @param observer unused except for messages
/// @param stats optional: what the iteration did
/// @return an intersection-free state (the input when tetrahedralization fails)
State grow_step(const Problem& problem, const State& state, const GrowthStepOptions& options, const Params& params,
                Observer& observer, GrowthStats* stats = nullptr);

/// grow_step with the scale capped at min(barrier, 1) and adaptive LOD.
/// @param barrier current scale barrier b_i
/// @param active objects solved (GrowthStepOptions::active; empty: all)
/// @return an intersection-free state
State grow_iteration(const Problem& problem, const State& state, double barrier, const Params& params,
                     Observer& observer, GrowthStats* stats = nullptr, const std::vector<char>& active = {});

/// The barrier schedule b = step, 2·step, …, 1: starts at the smallest
/// barrier above the current largest scale, runs up to
/// params.growth.iterations_per_barrier iterations per barrier (fewer when
/// every object has reached it or nothing moved), reports progress (stage
/// "growth") after every iteration and returns at observer.should_stop()
/// after a completed iteration.
/// @param state an intersection-free state
/// @param from_scale the schedule starts above this scale (default: the
///        largest object scale); objects above a barrier keep their size
/// @param active objects that grow (empty: all); the others hold still, and
///        barriers count as reached when every active object reached them
/// @return an intersection-free state
State continuous_growth(const Problem& problem, const State& state, const Params& params, Observer& observer,
                        double from_scale = -1.0, const std::vector<char>& active = {});

}  // namespace ipack::engine
