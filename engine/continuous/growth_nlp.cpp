#include "engine/continuous/growth_nlp.h"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ipack::engine {
namespace {

constexpr int kVars = 7;  // f, θx, θy, θz, τx, τy, τz with t = length_scale·τ

// Working set of constraints (see solve_growth_nlp).
constexpr int kWorkingSetMin = 400;     // below this, SLSQP gets every constraint
constexpr double kWorkingReach = 0.05;  // start: slack below this many length scales (+ scaling travel)
constexpr double kWorkingTouch = 0.01;  // added: constraints the answer violates or comes this close to
constexpr int kWorkingRounds = 6;       // solves at most; the λ check covers what is left

// ∂R/∂θ_k of R = Rx Ry Rz (paper's sign convention, geometry::paper_rotation).
std::array<Mat3, 3> rotation_derivatives(const Vec3& theta) {
  const double cx = std::cos(theta.x()), sx = std::sin(theta.x());
  const double cy = std::cos(theta.y()), sy = std::sin(theta.y());
  const double cz = std::cos(theta.z()), sz = std::sin(theta.z());
  Mat3 rx, ry, rz, drx, dry, drz;
  rx << 1, 0, 0, 0, cx, sx, 0, -sx, cx;
  ry << cy, 0, -sy, 0, 1, 0, sy, 0, cy;
  rz << cz, sz, 0, -sz, cz, 0, 0, 0, 1;
  drx << 0, 0, 0, 0, -sx, cx, 0, -cx, -sx;
  dry << -sy, 0, -cy, 0, 0, 0, cy, 0, -sy;
  drz << -sz, cz, 0, -cz, -sz, 0, 0, 0, 0;
  return {drx * ry * rz, rx * dry * rz, rx * ry * drz};
}

// Flattened constraints: g_c = n_c·t + f·s·n_c·(R(θ)u_i) − b_c, b_c = n_c·(q_c − p).
struct Packed {
  const GrowthNlpProblem* problem = nullptr;
  std::vector<int> sample;
  std::vector<Vec3> n;
  std::vector<double> b;
  /// Per constraint: solve for g >= margin so that the double check passes;
  /// never above the identity step's own g, so that the start stays feasible
  /// for the solver (a plane held at the guard's gap may lie closer to its
  /// sample than the margin — see keep_room in growth.cpp: from an infeasible
  /// start SLSQP ran off to f = 165, five iterations without growth).
  std::vector<double> margin;
  // Scratch per evaluation (one Packed per solve, so no sharing between threads).
  std::vector<Vec3> ru, d0, d1, d2;
  int evaluations = 0;
  nlopt_opt opt = nullptr;  // to force a stop at problem->observer->interrupted()
};

// Packs the constraints listed in `working` (indices into problem.constraints).
Packed pack(const GrowthNlpProblem& problem, const std::vector<int>& working) {
  Packed pk;
  pk.problem = &problem;
  const std::size_t m = working.size();
  pk.sample.resize(m);
  pk.n.resize(m);
  pk.b.resize(m);
  pk.margin.resize(m);
  const double margin = 2e-9 * problem.length_scale;
  for (std::size_t c = 0; c < m; ++c) {
    const SampleConstraint& sc = problem.constraints[working[c]];
    pk.sample[c] = sc.sample;
    pk.n[c] = sc.n;
    pk.b[c] = sc.n.dot(sc.q - problem.position);
    const double at_start = problem.scale * sc.n.dot(problem.samples[sc.sample]) - pk.b[c];
    pk.margin[c] = std::clamp(at_start, 0.0, margin);
  }
  const std::size_t k = problem.samples.size();
  pk.ru.resize(k);
  pk.d0.resize(k);
  pk.d1.resize(k);
  pk.d2.resize(k);
  return pk;
}

double objective(unsigned, const double* x, double* grad, void*) {
  if (grad) {
    grad[0] = 1.0;
    std::fill(grad + 1, grad + kVars, 0.0);
  }
  return x[0];
}

// Compaction: drift·τ (the translation in units of length_scale).
double drift_objective(unsigned, const double* x, double* grad, void* data) {
  const Vec3& d = *static_cast<const Vec3*>(data);
  if (grad) {
    std::fill(grad, grad + kVars, 0.0);
    grad[4] = d.x();
    grad[5] = d.y();
    grad[6] = d.z();
  }
  return d.x() * x[4] + d.y() * x[5] + d.z() * x[6];
}

// NLopt convention: result_c = margin − g_c <= 0.
void constraints(unsigned m, double* result, unsigned, const double* x, double* grad, void* data) {
  Packed& pk = *static_cast<Packed*>(data);
  const GrowthNlpProblem& pr = *pk.problem;
  ++pk.evaluations;
  if (pr.observer && pk.opt && pr.observer->interrupted()) nlopt_force_stop(pk.opt);
  const double f = x[0];
  const Vec3 theta(x[1], x[2], x[3]);
  const double len = pr.length_scale;
  const Vec3 t = len * Vec3(x[4], x[5], x[6]);
  const Mat3 r = geometry::paper_rotation(theta);
  const std::size_t k = pr.samples.size();
  for (std::size_t i = 0; i < k; ++i) pk.ru[i] = r * pr.samples[i];
  std::array<Mat3, 3> dr;
  if (grad) {
    dr = rotation_derivatives(theta);
    for (std::size_t i = 0; i < k; ++i) {
      pk.d0[i] = dr[0] * pr.samples[i];
      pk.d1[i] = dr[1] * pr.samples[i];
      pk.d2[i] = dr[2] * pr.samples[i];
    }
  }
  const double s = pr.scale;
  const double fs = f * s;
  for (unsigned c = 0; c < m; ++c) {
    const int i = pk.sample[c];
    const Vec3& n = pk.n[c];
    const double nru = n.dot(pk.ru[i]);
    result[c] = pk.margin[c] - (n.dot(t) + fs * nru - pk.b[c]);
    if (grad) {
      double* g = grad + static_cast<std::size_t>(c) * kVars;
      g[0] = -s * nru;
      g[1] = -fs * n.dot(pk.d0[i]);
      g[2] = -fs * n.dot(pk.d1[i]);
      g[3] = -fs * n.dot(pk.d2[i]);
      g[4] = -len * n.x();
      g[5] = -len * n.y();
      g[6] = -len * n.z();
    }
  }
}

geometry::ScaledPose pose_after(const GrowthNlpProblem& pr, double f, const Vec3& theta, const Vec3& t) {
  geometry::ScaledPose pose;
  pose.scale = f * pr.scale;
  pose.rotation = theta.isZero(0.0) ? pr.rotation : geometry::orthonormalize(geometry::paper_rotation(theta) * pr.rotation);
  pose.position = pr.position + t;
  return pose;
}

// Constraint values g_c = (p + t + f·s·R(θ)·u − q)·n of one step (f, θ, t),
// with the turned samples R(θ)·u computed once.
class ConstraintProbe {
 public:
  ConstraintProbe(const GrowthNlpProblem& pr, double f, const Vec3& theta, const Vec3& t)
      : pr_(pr), fs_(f * pr.scale), t_(t), ru_(pr.samples.size()) {
    const Mat3 r = geometry::paper_rotation(theta);
    for (std::size_t i = 0; i < ru_.size(); ++i) ru_[i] = r * pr.samples[i];
  }
  /// At the solver's variables x = (f, θ, τ), t = length_scale·τ.
  ConstraintProbe(const GrowthNlpProblem& pr, const double* x)
      : ConstraintProbe(pr, x[0], Vec3(x[1], x[2], x[3]), pr.length_scale * Vec3(x[4], x[5], x[6])) {}
  double operator()(int c) const {
    const SampleConstraint& sc = pr_.constraints[c];
    const Vec3 world = pr_.position + t_ + fs_ * ru_[sc.sample];
    return (world - sc.q).dot(sc.n);
  }

 private:
  const GrowthNlpProblem& pr_;
  double fs_;
  Vec3 t_;
  std::vector<Vec3> ru_;
};

// The working set starts with the constraints within reach of the start:
// slack below kWorkingReach length scales plus the sample's travel under the
// pure scaling SLSQP starts from. Problems with few constraints keep them all.
std::vector<int> initial_working_set(const GrowthNlpProblem& pr, double f_scale) {
  const int m = static_cast<int>(pr.constraints.size());
  std::vector<int> working;
  if (m <= kWorkingSetMin || !pr.working_set) {
    working.resize(m);
    for (int c = 0; c < m; ++c) working[c] = c;
    return working;
  }
  const double x0[kVars] = {1.0, 0, 0, 0, 0, 0, 0};
  const ConstraintProbe g(pr, x0);
  const double reach = kWorkingReach * pr.length_scale;
  const double travel = (f_scale - 1.0) * pr.scale;
  for (int c = 0; c < m; ++c)
    if (g(c) <= reach + travel * pr.samples[pr.constraints[c].sample].norm()) working.push_back(c);
  return working;
}

// Adds to `working` (kept sorted) every constraint the answer x violates or
// comes within kWorkingTouch length scales of; false if none.
bool extend_working_set(const GrowthNlpProblem& pr, const double* x, std::vector<int>& working) {
  const ConstraintProbe g(pr, x);
  const double touch = kWorkingTouch * pr.length_scale;
  std::vector<int> merged;
  merged.reserve(working.size());
  std::size_t w = 0;
  bool added = false;
  for (int c = 0; c < static_cast<int>(pr.constraints.size()); ++c) {
    if (w < working.size() && working[w] == c) {
      merged.push_back(c);
      ++w;
    } else if (g(c) < touch) {
      merged.push_back(c);
      added = true;
    }
  }
  working.swap(merged);
  return added;
}

struct SlsqpAnswer {
  double x[kVars] = {1.0, 0, 0, 0, 0, 0, 0};
  bool any = false;  ///< x is a step worth verifying
  /// The solver's last finite iterate, kept or not: where the working set
  /// falls short. A run that leaves the working set's feasible region (seen:
  /// f = 165 of a cube at 1.82 in its box, every far wall missing from the
  /// set) is not kept, but the constraints it violates join the set.
  double last[kVars] = {1.0, 0, 0, 0, 0, 0, 0};
  int evaluations = 0;
};

// SLSQP on the constraints in `working`, from the pure scaling f_scale
// (growth) or the identity step (compaction).
SlsqpAnswer run_slsqp(const GrowthNlpProblem& pr, const std::vector<int>& working, double f_max, double f_scale,
                      bool compact) {
  SlsqpAnswer answer;
  Packed pk = pack(pr, working);
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, kVars);
  if (!opt) return answer;
  pk.opt = opt;
  const Vec3 rot = pr.max_rotation * pr.rotation_axes;
  // The translation is bounded only to keep the line search sane: a cell is a
  // few object sizes wide at most.
  // Compaction moves at most one length scale per step, so that objects
  // settle together rather than one racing into its neighbour's half.
  const double tau = compact ? 1.0 : 1e3;
  const double lower[kVars] = {1.0, -rot.x(), -rot.y(), -rot.z(), -tau, -tau, -tau};
  const double upper[kVars] = {f_max, rot.x(), rot.y(), rot.z(), tau, tau, tau};
  nlopt_set_lower_bounds(opt, lower);
  nlopt_set_upper_bounds(opt, upper);
  Vec3 drift = pr.drift;
  if (compact) nlopt_set_max_objective(opt, drift_objective, &drift);
  else nlopt_set_max_objective(opt, objective, nullptr);
  // NLopt returns the best point it deems feasible: a zero tolerance rejects
  // the optimum for round-off in the tight constraints. tol < margin keeps g >= 0.
  std::vector<double> tol(working.size());
  for (std::size_t c = 0; c < working.size(); ++c) tol[c] = 0.5 * pk.margin[c];
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(working.size()), constraints, &pk, tol.data());
  nlopt_set_xtol_rel(opt, 1e-9);
  nlopt_set_ftol_rel(opt, 1e-10);

  // SLSQP stalls on this nearly linear program once its quasi-Newton model
  // has absorbed the rotation's curvature (measured: f = 1.95 of 3 on a box).
  // Restarting from the last iterate resets the model; a few restarts reach
  // the optimum. The evaluation cap is shared by all runs.
  // SLSQP starts from the best pure scaling about the pivot (closed form, so
  // a solver that gives up — NLopt's round-off stop after a stalled line
  // search, seen on a box in a sphere — still leaves that step).
  double x[kVars] = {f_scale, 0, 0, 0, 0, 0, 0};
  std::copy(x, x + kVars, answer.x);
  std::copy(x, x + kVars, answer.last);
  double best_f = f_scale;
  answer.any = f_scale > 1.0;
  const int budget = std::max(1, pr.max_evaluations);
  if (compact) {
    // One run from the identity step (feasible); the answer is verified later.
    nlopt_set_maxeval(opt, budget);
    double fval = 0.0;
    const nlopt_result rc = nlopt_optimize(opt, x, &fval);
    bool finite = true;
    for (double v : x) finite = finite && std::isfinite(v);
    answer.any = (rc > 0 || rc == NLOPT_ROUNDOFF_LIMITED) && finite && fval > 0.0;
    if (answer.any) std::copy(x, x + kVars, answer.x);
  }
  for (int run = 0; run < 8 && pk.evaluations < budget && !compact; ++run) {
    nlopt_set_maxeval(opt, budget - pk.evaluations);
    double fval = x[0];
    const nlopt_result rc = nlopt_optimize(opt, x, &fval);
    // Round-off and evaluation-cap stops still leave a usable iterate; it is verified later.
    const bool usable = rc > 0 || rc == NLOPT_ROUNDOFF_LIMITED;
    bool finite = true;
    for (double v : x) finite = finite && std::isfinite(v);
    if (!usable || !finite) break;
    std::copy(x, x + kVars, answer.last);
    if (x[0] < best_f) break;  // a failed run can hand back a worse point
    const double gain = x[0] - best_f;
    // Keep the restart only if it stays feasible up to the solver's tolerance.
    if (answer.any) {
      const ConstraintProbe g(pr, x);
      bool ok = true;
      for (int c : working) ok = ok && g(c) >= -1e-9 * pr.length_scale;
      if (!ok) break;
    }
    answer.any = true;
    std::copy(x, x + kVars, answer.x);
    best_f = x[0];
    if (gain <= 1e-7 * best_f || x[0] >= f_max) break;
  }
  nlopt_destroy(opt);
  answer.evaluations = pk.evaluations;
  return answer;
}

}  // namespace

double min_growth_constraint(const GrowthNlpProblem& pr, double f, const Vec3& theta, const Vec3& t) {
  const ConstraintProbe g(pr, f, theta, t);
  double lo = std::numeric_limits<double>::infinity();
  for (int c = 0; c < static_cast<int>(pr.constraints.size()); ++c) lo = std::min(lo, g(c));
  return lo;
}

// Largest f <= f_max with θ = 0, t = 0 keeping every constraint: each is
// linear in f, (p + f·s·u − q)·n >= 0, so the bound is a minimum of ratios.
// A hair below it, so the point stays strictly feasible for the solver.
double scale_only_bound(const GrowthNlpProblem& pr, double f_max) {
  double f = f_max;
  for (const SampleConstraint& c : pr.constraints) {
    const double rate = pr.scale * pr.samples[c.sample].dot(c.n);
    const double slack = (pr.position - c.q).dot(c.n);
    if (rate < 0.0) f = std::min(f, -slack / rate);
  }
  return std::max(1.0, 1.0 + (f - 1.0) * (1.0 - 1e-6));
}

GrowthNlpResult solve_growth_nlp(const GrowthNlpProblem& pr) {
  GrowthNlpResult out;
  out.pose = {pr.scale, pr.rotation, pr.position};
  const bool compact = !pr.drift.isZero(0.0);
  const double f_max = compact ? 1.0 : std::max(1.0, pr.f_max);
  if ((f_max <= 1.0 && !compact) || pr.samples.empty()) return out;  // nothing to gain: keep still
  if (compact && pr.constraints.empty()) return out;                 // nothing to lean on
  if (pr.constraints.empty()) {
    // No facet bounds the object (a local step whose context holds nothing
    // near it): grow to the cap in place; the guard keeps it inside.
    out.f = std::min(f_max, std::max(1.0, pr.f_cap));
    out.step_fraction = 1.0;
    out.solver_ok = true;
    out.pose = pose_after(pr, out.f, out.theta, out.t);
    return out;
  }

  const double f_scale = compact ? 1.0 : scale_only_bound(pr, f_max);
  double x[kVars] = {f_scale, 0, 0, 0, 0, 0, 0};
  bool any = false;
  // Working set (constraint generation): SLSQP's cost grows with the number
  // of constraints, and a full-size object in a jam carries ~10^4 of them,
  // most far from active. Solve with the constraints a step can plausibly
  // reach, check every constraint at the answer, add those it violates or
  // nearly touches, and solve again. The answer is feasible for the whole set
  // once no constraint is added; whatever is left is cut by the λ check below.
  std::vector<int> working = initial_working_set(pr, f_scale);
  for (int round = 0; round < kWorkingRounds; ++round) {
    const SlsqpAnswer answer = run_slsqp(pr, working, f_max, f_scale, compact);
    out.evaluations += answer.evaluations;
    if (!answer.any) break;
    any = true;
    std::copy(answer.x, answer.x + kVars, x);
    if (pr.observer && pr.observer->interrupted()) break;
    if (working.size() == pr.constraints.size()) break;
    bool added = extend_working_set(pr, x, working);
    // The rejected iterate, when there was one, shows what the set lacks too.
    if (!std::equal(x, x + kVars, answer.last)) added = extend_working_set(pr, answer.last, working) || added;
    if (!added) break;
  }
  out.solver_ok = any;
  if (!any) return out;

  const Vec3 rot = pr.max_rotation * pr.rotation_axes;
  const double f_star = std::clamp(x[0], 1.0, f_max);
  const Vec3 th_star = Vec3(x[1], x[2], x[3]).cwiseMax(-rot).cwiseMin(rot);
  const Vec3 t_star = pr.length_scale * Vec3(x[4], x[5], x[6]);
  // The applied f is cut to the cap; the constraints are linear in f between
  // the pivot (inside the cell) and the solver's f, so the cut step is
  // feasible in exact arithmetic, and the check below confirms it in double.
  const double f_cap = std::max(1.0, pr.f_cap);
  auto applied_f = [&](double lam) { return std::min(1.0 + lam * (f_star - 1.0), f_cap); };
  auto feasible = [&](double lam) {
    return min_growth_constraint(pr, applied_f(lam), lam * th_star, lam * t_star) >= 0.0;
  };
  double lam = 1.0;
  if (!feasible(lam)) {
    // Halve until feasible, then bisect between the feasible and infeasible λ.
    double hi = 1.0;
    lam = 0.0;
    for (int k = 0; k < 30; ++k) {
      const double trial = hi * 0.5;
      if (feasible(trial)) {
        lam = trial;
        break;
      }
      hi = trial;
    }
    if (lam > 0.0) {
      for (int k = 0; k < 10; ++k) {
        const double mid = 0.5 * (lam + hi);
        if (feasible(mid)) lam = mid;
        else hi = mid;
      }
    }
  }
  if (lam <= 0.0) return out;
  out.step_fraction = lam;
  out.f = applied_f(lam);
  out.theta = lam * th_star;
  out.t = lam * t_star;
  out.pose = pose_after(pr, out.f, out.theta, out.t);
  return out;
}

}  // namespace ipack::engine
