#pragma once
// One object's growth program (paper §4.2.2, ALGORITHM.md "The growth
// program"): the largest scale factor f, with a small rotation θ and a free
// translation t, at which every sample stays on its side of its CAT facets.

#include "engine/observer.h"
#include "geometry/transform.h"

#include <limits>
#include <vector>

namespace ipack::engine {

using geometry::Mat3;
using geometry::Vec3;

/// Constraint (x_sample − q)·n ≥ 0 on the world position of one sample.
struct SampleConstraint {
  int sample = -1;  ///< index into GrowthNlpProblem::samples
  Vec3 q = Vec3::Zero();
  Vec3 n = Vec3::Zero();  ///< unit, toward the side the sample must stay on
};

/// The program of one object in its current state (s, R, p).
struct GrowthNlpProblem {
  std::vector<Vec3> samples;  ///< u_i = R·(v_i − c0): world-oriented, unscaled, about the pivot
  std::vector<SampleConstraint> constraints;
  double scale = 1.0;             ///< s, current scale
  Mat3 rotation = Mat3::Identity();  ///< R, current rotation
  Vec3 position = Vec3::Zero();   ///< p, current pivot position
  double f_max = 1.0;             ///< solver's bound of f; values <= 1 mean "no growth, still may not move"
  /// Cap applied to the answer (barrier / s, Algorithm 1): the solver looks
  /// for the largest copy up to f_max, and the step keeps its θ and t with f
  /// cut to this cap — so an object at its barrier still centres and turns
  /// in its cell, making room for its neighbours. Infinity: no cut.
  double f_cap = std::numeric_limits<double>::infinity();
  /// Compaction instead of growth when nonzero: the program keeps f = 1 and
  /// moves the object as far along this unit direction as its cell allows
  /// (maximizes drift·t), turning freely within the rotation bound.
  Vec3 drift = Vec3::Zero();
  double max_rotation = 0.2617993877991494;  ///< |θ_k| bound (π/12)
  /// Per angle θ_k: 1 to let it turn, 0 to hold it at 0 (turn_axes of the
  /// shape's RotationMode: z only keeps a turn about z a turn about z).
  Vec3 rotation_axes = Vec3::Ones();
  int max_evaluations = 200;      ///< NLopt evaluation cap (per solve of the working set)
  /// Solve with a working set of the constraints near the start, grown by
  /// those the answer violates (see solve_growth_nlp); false: all from the start.
  bool working_set = true;
  double length_scale = 1.0;      ///< typical size of the object now (s · radius): scales t for the solver
  /// Optional: the solver stops at its next evaluation once
  /// observer->interrupted() (the answer is then only what was verified so far).
  const Observer* observer = nullptr;
};

/// The step found and the pose it leads to.
struct GrowthNlpResult {
  double f = 1.0;                  ///< scale factor (>= 1)
  Vec3 theta = Vec3::Zero();       ///< rotation angles of the step
  Vec3 t = Vec3::Zero();           ///< translation of the pivot
  geometry::ScaledPose pose;       ///< {f·s, orthonormalize(R(θ)·R), p + t}
  double step_fraction = 0.0;      ///< λ of the verified step (1 = solver's answer, 0 = no move)
  int evaluations = 0;             ///< NLopt function evaluations
  bool solver_ok = false;          ///< NLopt returned a point (success or a stop criterion)
};

/// Minimum constraint value g = (p + t + f·s·R(θ)·u_i − q)·n over all
/// constraints for the step (f, θ, t); +inf without constraints.
double min_growth_constraint(const GrowthNlpProblem& problem, double f, const Vec3& theta, const Vec3& t);

/// Solves the program with NLopt SLSQP (analytic gradients, the constraints
/// as one vector constraint), starting at the identity step (f = 1, θ = 0,
/// t = 0). With problem.working_set, SLSQP first sees only the constraints
/// near the start, then those its answer violates or nearly touches, until
/// the answer keeps every constraint (at most a few solves). The answer is
/// verified in double against every constraint: if one fails, the step is
/// shrunk (bisection on λ, the interpolation from the identity step to the
/// solver's answer) until all hold. Solver failure gives the identity step.
/// Deterministic; thread-safe (one call per thread).
/// @param problem the object's samples, constraints, state and bounds
/// @return the verified step and the new pose
GrowthNlpResult solve_growth_nlp(const GrowthNlpProblem& problem);

}  // namespace ipack::engine
