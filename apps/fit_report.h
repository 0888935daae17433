#pragma once
// What pack tells a user about the scene before and after a run: parts that
// cannot fit (named, why, at what scale they would), a container far too
// large for what was asked, and why the final coverage is below the live one.

#include "engine/pack.h"
#include "engine/problem.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace ipack::apps {

/// Below this reachable coverage pack warns that the container is far too
/// large for the objects asked for.
inline constexpr double kLowReachableCoverage = 0.05;

/// Σ V over the candidates / V(container): the coverage if every object that
/// can fit were placed at full size, the most a run can reach.
double reachable_coverage(const engine::Problem& problem);

/// One warning line (no "warning: " prefix) per misfit, and one when the
/// reachable coverage is below kLowReachableCoverage.
std::vector<std::string> fit_warnings(const engine::Problem& problem);

/// report.json's "cannot_fit": one entry per misfit (mesh, count, reason,
/// max_scale, fit_scale).
nlohmann::json misfits_json(const engine::Problem& problem);

/// report.json's "solver_proxies": the shapes the solver works on through a
/// decimated proxy (LodParams::max_solver_vertices), with both vertex counts.
nlohmann::json solver_proxies_json(const engine::Problem& problem);

/// Why the final coverage is below the live coverage the progress showed, or
/// "" when the finish dropped nothing: objects stalled below full size, and
/// objects the exact certificate refused.
std::string finish_note(const engine::Problem& problem, const engine::PackResult& result);

}  // namespace ipack::apps
