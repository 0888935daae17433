// ipack validate: certify a layout file with exact predicates.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "engine/layout_io.h"
#include "engine/validate.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

namespace ipack::apps {
namespace {

constexpr std::size_t kMaxListed = 50;  // a broken layout can have thousands of violations

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string item_label(int index, const engine::Layout& layout) {
  if (index < 0) return "container";
  const int id = index < int(layout.items.size()) ? layout.items[index].id : index;
  return "item " + std::to_string(index) + " (id " + std::to_string(id) + ")";
}

void print_summary(const std::string& path, const engine::Layout& layout, const engine::ValidationReport& r,
                   double clearance) {
  std::printf("layout:          %s\n", path.c_str());
  std::printf("items:           %zu\n", layout.items.size());
  std::printf("coverage:        %.4f %%  (packed %.6g / container %.6g)\n", 100.0 * r.coverage, r.packed_volume,
              r.container_volume);
  if (clearance > 0.0) std::printf("clearance:       %.6g required\n", clearance);
  if (std::isfinite(r.min_clearance))
    std::printf("min clearance:   %.6g (smallest gap over all pairs and the wall; double precision, +-%.2g)\n",
                r.min_clearance, r.distance_tolerance);
  else
    std::printf("min clearance:   more than %.6g (every gap; gaps are measured up to that distance)\n",
                r.measured_up_to);
  std::map<std::string, int> counts;
  for (const engine::Violation& v : r.violations) ++counts[engine::violation_kind_name(v.kind)];
  std::printf("violations:      %zu", r.violations.size());
  const char* sep = "  (";
  for (const auto& [kind, count] : counts) {
    std::printf("%s%s %d", sep, kind.c_str(), count);
    sep = ", ";
  }
  std::printf("%s\n", counts.empty() ? "" : ")");
  for (std::size_t k = 0; k < r.violations.size() && k < kMaxListed; ++k) {
    const engine::Violation& v = r.violations[k];
    const std::string other = v.kind == engine::ViolationKind::kBadRotation ? "" : " - " + item_label(v.item_b, layout);
    const char* what = v.kind == engine::ViolationKind::kBadRotation ? "defect"
                       : v.kind == engine::ViolationKind::kClearance ? "shortfall"
                                                                     : "penetration";
    const std::string amount = std::isnan(v.penetration) ? "not measured (no vertex inside the other)"
                                                          : format_number(v.penetration);
    std::printf("  %-21s %s%s  %s %s\n", engine::violation_kind_name(v.kind), item_label(v.item_a, layout).c_str(),
                other.c_str(), what, amount.c_str());
  }
  if (r.violations.size() > kMaxListed) std::printf("  ... and %zu more\n", r.violations.size() - kMaxListed);
  std::printf("time:            %.3f s\n", r.seconds);
  std::printf("%s\n", r.certified ? "CERTIFIED" : "NOT CERTIFIED");
}

std::string json_report(const std::string& path, const engine::Layout& layout, const engine::ValidationReport& r,
                        double clearance) {
  nlohmann::json j;
  j["format"] = "ipack.validate-report/1";
  j["layout"] = path;
  j["certified"] = r.certified;
  j["items"] = layout.items.size();
  j["clearance"] = clearance;
  j["min_clearance"] = number_or_null(r.min_clearance);  // null: every gap exceeds measured_up_to
  j["measured_up_to"] = r.measured_up_to;
  j["distance_tolerance"] = r.distance_tolerance;
  j["container_volume"] = r.container_volume;
  j["packed_volume"] = r.packed_volume;
  j["coverage"] = r.coverage;
  j["seconds"] = r.seconds;
  nlohmann::json list = nlohmann::json::array();
  for (const engine::Violation& v : r.violations) {
    nlohmann::json e;
    e["kind"] = engine::violation_kind_name(v.kind);
    e["a"] = v.item_a;
    e["b"] = v.item_b;  // -1: the container (or none, for a rotation defect)
    e["id_a"] = v.item_a >= 0 ? nlohmann::json(layout.items[v.item_a].id) : nlohmann::json(nullptr);
    e["id_b"] = v.item_b >= 0 ? nlohmann::json(layout.items[v.item_b].id) : nlohmann::json(nullptr);
    e["penetration"] = number_or_null(v.penetration);
    list.push_back(std::move(e));
  }
  j["violations"] = std::move(list);
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace

int run_validate(int argc, char** argv) {
  CLI::App app{"Certify a layout with exact predicates (CGAL) on the coordinates it defines (R·v + t in double):\n"
               "no two items' surfaces meet (touching counts), no part of an item inside another, every part of\n"
               "every item strictly inside the container and no shell of the container (an obstacle: a reversed\n"
               "inner shell) inside an item, optional clearance, proper rotations.\n\n"
               "What is exact and what is not: intersection and containment are decided exactly. Distances\n"
               "(--clearance, min clearance, penetration depths) are computed in double precision, triangle to\n"
               "triangle (vertex-face and edge-edge); the report gives their rounding bound, and a gap passes\n"
               "--clearance only when it exceeds it by that bound (the check errs toward refusing).",
               "ipack validate"};
  std::string layout_path, json_path;
  double clearance = 0.0;
  int threads = 0;
  app.add_option("layout", layout_path, "layout file (ipack.layout/1)")->required();
  app.add_option("--clearance", clearance, "required gap between items and to the container wall (mesh units)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", json_path, "also write a machine-readable report here");
  app.add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  app.footer(
      "example:\n"
      "  ipack validate result/layout.json --clearance 0.001 --json result/validate.json\n\n"
      "exit codes: 0 certified, 1 violations found, 2 bad input (unreadable layout, missing or defective mesh)");
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  // Read once here for the ids in the summary; validate_layout_file re-reads
  // it so that the library call stays self-contained.
  Result<engine::Layout> layout = engine::read_layout(layout_path);
  if (!layout) {
    std::fprintf(stderr, "ipack validate: %s\n", layout.error().message.c_str());
    return kExitBadInput;
  }
  engine::ValidateOptions options;
  options.clearance = clearance;
  options.threads = threads;
  Result<engine::ValidationReport> report = engine::validate_layout_file(layout_path, options);
  if (!report) {
    std::fprintf(stderr, "ipack validate: %s\n", report.error().message.c_str());
    return kExitBadInput;
  }
  print_summary(layout_path, *layout, *report, clearance);
  if (!json_path.empty()) {
    Status written = engine::write_file_atomically(json_path, json_report(layout_path, *layout, *report, clearance));
    if (!written) {
      std::fprintf(stderr, "ipack validate: %s\n", written.error().message.c_str());
      return kExitBadInput;
    }
  }
  return report->certified ? kExitOk : kExitViolations;
}

}  // namespace ipack::apps
