// ipack validate: certify a layout file, or a 3MF build as written, with
// exact predicates.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "engine/layout_io.h"
#include "engine/validate.h"
#include "engine/validate_build.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ipack::apps {
namespace {

constexpr std::size_t kMaxListed = 50;  // a broken layout can have thousands of violations

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// What was certified and how its items are named: a layout's items by
/// their ids, a 3MF build's items by the mesh object each places.
struct Subject {
  std::string kind;  ///< "layout" or "build"
  std::string path;
  std::string container;          ///< the container mesh, for a build
  std::vector<int> item_numbers;  ///< per item: its id (layout) or its object index (build)
  std::string number_name;        ///< "id" or "object"
};

std::string item_label(int index, const Subject& subject) {
  if (index < 0) return "container";
  const int number = index < int(subject.item_numbers.size()) ? subject.item_numbers[std::size_t(index)] : index;
  return "item " + std::to_string(index) + " (" + subject.number_name + " " + std::to_string(number) + ")";
}

void print_summary(const Subject& subject, const engine::ValidationReport& r, const engine::ValidateOptions& options) {
  const double clearance = options.clearance;
  std::printf("%-17s%s\n", (subject.kind + ":").c_str(), subject.path.c_str());
  if (!subject.container.empty()) std::printf("container:       %s\n", subject.container.c_str());
  std::printf("items:           %zu\n", subject.item_numbers.size());
  std::printf("coverage:        %.4f %%  (packed %.6g / container %.6g)\n", 100.0 * r.coverage, r.packed_volume,
              r.container_volume);
  if (clearance > 0.0) std::printf("clearance:       %.6g required\n", clearance);
  if (options.wall_clearance >= 0.0) std::printf("wall clearance:  %.6g required\n", options.wall_clearance);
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
    const bool rotation = v.kind == engine::ViolationKind::kBadRotation || v.kind == engine::ViolationKind::kRotationMode;
    const std::string other = rotation ? "" : " - " + item_label(v.item_b, subject);
    const char* what = rotation ? "defect"
                       : v.kind == engine::ViolationKind::kClearance ? "shortfall"
                                                                     : "penetration";
    const std::string amount = std::isnan(v.penetration) ? "not measured (no vertex inside the other)"
                                                          : format_number(v.penetration);
    std::printf("  %-21s %s%s  %s %s\n", engine::violation_kind_name(v.kind), item_label(v.item_a, subject).c_str(),
                other.c_str(), what, amount.c_str());
  }
  if (r.violations.size() > kMaxListed) std::printf("  ... and %zu more\n", r.violations.size() - kMaxListed);
  std::printf("time:            %.3f s\n", r.seconds);
  std::printf("%s\n", r.certified ? "CERTIFIED" : "NOT CERTIFIED");
}

std::string json_report(const Subject& subject, const engine::ValidationReport& r,
                        const engine::ValidateOptions& options) {
  nlohmann::json j;
  j["format"] = "ipack.validate-report/1";
  j[subject.kind] = subject.path;
  if (!subject.container.empty()) j["container"] = subject.container;
  j["certified"] = r.certified;
  j["items"] = subject.item_numbers.size();
  j["clearance"] = options.clearance;
  j["wall_clearance"] = options.wall_clearance >= 0.0 ? options.wall_clearance : options.clearance;
  j["min_clearance"] = number_or_null(r.min_clearance);  // null: every gap exceeds measured_up_to
  j["measured_up_to"] = r.measured_up_to;
  j["distance_tolerance"] = r.distance_tolerance;
  j["container_volume"] = r.container_volume;
  j["packed_volume"] = r.packed_volume;
  j["coverage"] = r.coverage;
  j["seconds"] = r.seconds;
  auto number_of = [&](int index) {
    return index >= 0 ? nlohmann::json(subject.item_numbers[std::size_t(index)]) : nlohmann::json(nullptr);
  };
  nlohmann::json list = nlohmann::json::array();
  for (const engine::Violation& v : r.violations) {
    nlohmann::json e;
    e["kind"] = engine::violation_kind_name(v.kind);
    e["a"] = v.item_a;
    e["b"] = v.item_b;  // -1: the container (or none, for a rotation defect)
    e[subject.number_name + "_a"] = number_of(v.item_a);
    e[subject.number_name + "_b"] = number_of(v.item_b);
    e["penetration"] = number_or_null(v.penetration);
    list.push_back(std::move(e));
  }
  j["violations"] = std::move(list);
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

bool is_3mf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".3mf";
}

int failed(const Error& error) {
  std::fprintf(stderr, "ipack validate: %s\n", error.message.c_str());
  return exit_code_of(error);
}

}  // namespace

int run_validate(int argc, char** argv) {
  CLI::App app{
      "Certify a layout with exact predicates (CGAL) on the coordinates it defines (R·v + t in double):\n"
      "no two items' surfaces meet (touching counts), no part of an item inside another, every part of\n"
      "every item strictly inside the container and no shell of the container (an obstacle: a reversed\n"
      "inner shell) inside an item, optional clearance, proper rotations.\n\n"
      "What is exact and what is not: intersection and containment are decided exactly. Distances\n"
      "(--clearance, min clearance, penetration depths) are computed in double precision, triangle to\n"
      "triangle (vertex-face and edge-edge); the report gives their rounding bound, and a gap passes\n"
      "--clearance only when it exceeds it by that bound (the check errs toward refusing).\n\n"
      "A 3MF build (FILE.3mf, e.g. pack's packed.3mf) is certified as written, which is what a printer\n"
      "gets: its items are the build items, each the mesh object it places at the item's transform\n"
      "(world = L·v + t with the file's numbers read as single-precision floats, as a printer reads\n"
      "them, widened to double exactly; a linear part L farther than 1e-5 from a proper rotation, as a\n"
      "scaling or mirror is, is a bad-rotation violation: 6 significant digits hold a rotation to about\n"
      "2e-6). Give the container with --container.",
      "ipack validate"};
  std::string input_path, container_path, json_path;
  double clearance = 0.0;
  double wall_clearance = -1.0;
  int threads = 0;
  bool check_rotation = false;
  app.add_option("input", input_path, "layout file (ipack.layout/1), or a 3MF build (.3mf) with --container")
      ->required();
  app.add_option("--container,-c", container_path, "container mesh of a 3MF build (a layout names its own)");
  app.add_option("--clearance", clearance, "required gap between items and to the container wall (mesh units)")
      ->check(value_in(kNonNegative));
  app.add_option("--wall-clearance", wall_clearance,
                 "required gap between items and the container wall instead (default: --clearance)")
      ->check(value_in(kNonNegative));
  app.add_flag("--check-rotation", check_rotation,
              "also refuse an item whose rotation is not of its layout's rotation_mode (z: about the z axis only, "
              "third row and column (0, 0, 1); none: the identity), as pack's MESH:rot=z|none asked");
  app.add_option("--json", json_path, "also write a machine-readable report here");
  app.add_option("--threads", threads, "worker threads (0 = all cores)")
      ->capture_default_str()
      ->check(value_in(kThreadCount));
  app.footer(
      "examples:\n"
      "  ipack validate result/layout.json --clearance 0.001 --json result/validate.json\n"
      "  ipack validate result/layout.json --clearance 0.02 --wall-clearance 0.05\n"
      "  ipack validate result/packed.3mf --container data/scenes/box.off\n"
      "  ipack validate result/layout.json --check-rotation\n\n"
      "exit codes: 0 certified, 1 violations found, 2 bad input (unreadable layout or build, missing or\n"
      "defective mesh), 3 internal error");
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  engine::ValidateOptions options;
  options.clearance = clearance;
  options.wall_clearance = wall_clearance;
  options.check_rotation = check_rotation;
  options.threads = threads;
  Subject subject;
  subject.path = input_path;
  engine::ValidationReport report;
  if (is_3mf(input_path)) {
    if (container_path.empty()) return failed(make_error(ErrorKind::kInvalidArgument, input_path + ": a 3MF build needs --container MESH"));
    Result<engine::BuildValidation> checked = engine::validate_3mf_file(input_path, container_path, options);
    if (!checked) return failed(checked.error());
    subject = {"build", input_path, container_path, checked->item_objects, "object"};
    report = std::move(checked->report);
  } else {
    if (!container_path.empty())
      return failed(make_error(ErrorKind::kInvalidArgument,
                               "--container is for 3MF builds; the layout " + input_path + " names its own container"));
    // Read once: the report's item indices must index this very layout.
    Result<engine::Layout> layout = engine::read_layout(input_path);
    if (!layout) return failed(layout.error());
    Result<engine::ValidationReport> checked = engine::validate_layout(*layout, input_path, options);
    if (!checked) return failed(checked.error());
    subject = {"layout", input_path, "", {}, "id"};
    for (const engine::LayoutItem& item : layout->items) subject.item_numbers.push_back(item.id);
    report = std::move(checked).value();
  }
  print_summary(subject, report, options);
  if (!json_path.empty()) {
    Status written = engine::write_file_atomically(json_path, json_report(subject, report, options));
    if (!written) return failed(written.error());
  }
  return report.certified ? kExitOk : kExitViolations;
}

}  // namespace ipack::apps
