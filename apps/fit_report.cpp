#include "apps/fit_report.h"

#include "engine/object_geometry.h"

#include <algorithm>
#include <cstdio>

namespace ipack::apps {

namespace {

std::string format(const char* spec, double value) {
  char buf[48];
  std::snprintf(buf, sizeof buf, spec, value);
  return buf;
}

std::string copies(int count) { return count == 1 ? "1 copy" : std::to_string(count) + " copies"; }

}  // namespace

double reachable_coverage(const engine::Problem& problem) {
  double volume = 0.0;
  for (int shape : problem.candidates) volume += problem.shapes[std::size_t(shape)].volume;
  return volume / problem.container_volume;
}

std::vector<std::string> fit_warnings(const engine::Problem& problem) {
  std::vector<std::string> lines;
  for (const engine::Misfit& m : problem.misfits) {
    std::string line = m.source + " (" + copies(m.count) + ") left out: it cannot fit the container at full size: " +
                       m.reason + ". It could fit only scaled below " + format("%.3g", m.max_scale);
    if (m.fit_scale > 0.0) line += "; scaled by " + format("%.3g", m.fit_scale) + " it fits for certain";
    if (m.max_scale < 0.1) line += " (check the units: mm and m?)";
    lines.push_back(line);
  }
  const double reach = reachable_coverage(problem);
  if (reach < kLowReachableCoverage) {
    double largest = 0.0;
    for (const engine::Shape& s : problem.shapes) largest = std::max(largest, bounding_box(s.mesh).size().norm());
    const double across = problem.container_box.size().norm() / largest;
    const std::size_t n = problem.candidates.size();
    std::string line = (n == 1 ? std::string("the object") : "the " + std::to_string(n) + " objects") +
                       (problem.misfits.empty() ? " asked for" : " that can fit") + (n == 1 ? " fills" : " fill") +
                       " at most " +
                       format("%.3g", 100.0 * reach) + " % of the container, so the coverage cannot exceed that " +
                       "(the container is " + format("%.3g", across) +
                       " times the largest object's size across): give more copies (MESH:COUNT) or a smaller container";
    if (across > 20.0) line += ", or check the units (mm and m?)";
    lines.push_back(line);
  }
  return lines;
}

nlohmann::json misfits_json(const engine::Problem& problem) {
  nlohmann::json list = nlohmann::json::array();
  for (const engine::Misfit& m : problem.misfits)
    list.push_back({{"mesh", m.source},
                    {"count", m.count},
                    {"reason", m.reason},
                    {"max_scale", m.max_scale},
                    {"fit_scale", m.fit_scale > 0.0 ? nlohmann::json(m.fit_scale) : nlohmann::json(nullptr)}});
  return list;
}

nlohmann::json solver_proxies_json(const engine::Problem& problem) {
  nlohmann::json list = nlohmann::json::array();
  for (const engine::Shape& shape : problem.shapes) {
    const std::size_t solver = shape.lods.back().mesh.vertices.size();
    if (solver == shape.mesh.vertices.size()) continue;
    list.push_back({{"mesh", shape.source}, {"vertices", shape.mesh.vertices.size()}, {"solver_vertices", solver}});
  }
  return list;
}

std::string finish_note(const engine::Problem& problem, const engine::PackResult& result) {
  if (result.below_full_size == 0 && result.dropped_by_certificate == 0) return "";
  const double live = engine::coverage(problem, result.grown);
  std::string note = "finish: the live coverage " + format("%.2f", 100.0 * live) + " %";
  if (result.below_full_size > 0)
    note += " counted " + std::to_string(result.below_full_size) +
            (result.below_full_size == 1 ? " object" : " objects") +
            " stalled below full size at the scale reached; the finish keeps objects at full size only";
  if (result.dropped_by_certificate > 0)
    note += std::string(result.below_full_size > 0 ? ", and " : " included ") +
            std::to_string(result.dropped_by_certificate) + " the exact certificate refused, dropped";
  return note + ": the layout's coverage is " + format("%.2f", 100.0 * engine::full_size_coverage(problem, result.state)) +
         " %";
}

}  // namespace ipack::apps
