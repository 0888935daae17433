// ipack pack: the main job. Reads and checks meshes, runs the engine's
// driver, and writes a certified layout, the packed mesh and a report.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "apps/fit_report.h"
#include "apps/param_table.h"
#include "apps/progress_printer.h"
#include "apps/repair_inputs.h"
#include "apps/scene_file.h"
#include "engine/build_file.h"
#include "engine/layout_io.h"
#include "engine/object_geometry.h"
#include "engine/pack.h"
#include "engine/strip/strip_search.h"
#include "engine/work_units.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace ipack::apps {

namespace {

namespace fs = std::filesystem;
using engine::Params;

// The first SIGINT or SIGTERM asks the engine to stop at its next safe point
// (the observer watches the flag); a second one exits at once, leaving the
// last checkpoint on disk. Only async-signal-safe operations here.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal_number) {
  if (g_stop_signal != 0) _exit(128 + signal_number);
  g_stop_signal = signal_number;
}

// Restores the previous handlers when the run is over.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// The files pack writes into --out, removed before a run so that none is
// left from an earlier one beside the new ones.
constexpr const char* kOwnedFiles[] = {"layout.json", "packed.ply", "packed.3mf", "packed.stl", "grown.ply",
                                       "report.json", "strip_box.off"};

// An `ipack validate --json` report: the README's workflow writes it as
// certificate.json into the output directory, where it describes the layout
// pack is about to replace.
bool is_validate_report(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec) || fs::file_size(path, ec) > (64u << 20)) return false;
  std::FILE* f = std::fopen(path.string().c_str(), "rb");
  if (!f) return false;
  std::string text;
  char buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
  std::fclose(f);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  return j.is_object() && j.value("format", "") == "ipack.validate-report/1";
}

// Removes pack's own outputs from `dir`, the temporary files a killed run may
// have left of them, and certificate.json when it is a validate report.
Status clear_outputs(const fs::path& dir, bool quiet) {
  std::vector<fs::path> doomed;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    for (const char* owned : kOwnedFiles) {
      const std::string o = owned;
      // write_file_atomically: NAME.tmp.PID.N; the mesh writers: .NAME.tmpPID_N
      if (name == o || name.rfind(o + ".tmp.", 0) == 0 || name.rfind("." + o + ".tmp", 0) == 0)
        doomed.push_back(entry.path());
    }
  }
  if (ec) return make_error(ErrorKind::kIo, dir.string() + ": cannot list the output directory (" + ec.message() + ")");
  const fs::path certificate = dir / "certificate.json";
  if (is_validate_report(certificate)) {
    doomed.push_back(certificate);
    if (!quiet) std::fprintf(stderr, "removing %s: it certifies the layout being replaced\n", certificate.string().c_str());
  }
  for (const fs::path& path : doomed) {
    fs::remove(path, ec);
    if (ec) return make_error(ErrorKind::kIo, path.string() + ": cannot remove the earlier run's file (" + ec.message() + ")");
  }
  return Ok{};
}

// Peak resident set size of this process, in bytes (Linux: ru_maxrss in KiB).
long long peak_rss_bytes() {
  struct rusage usage {};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<long long>(usage.ru_maxrss) * 1024;
}

void add_param_flags(CLI::App& app, Params& p) {
  for (const ParamField& f : param_fields(p))
    std::visit(
        [&](auto* field) {
          app.add_option(std::string("--") + f.name, *field, f.help)
              ->capture_default_str()
              ->check(value_in(value_range(f)));
        },
        f.field);
}

// Loads every mesh, checking it; a defect is a one-line error naming the file.
// With `repair`, what the checks refuse is repaired and queued in `repaired`
// (written into the output directory later; the layout refers to it).
Result<std::unique_ptr<engine::Problem>> load_problem(const Scene& scene, const Params& params, bool quiet,
                                                      bool repair, const std::string& out_dir,
                                                      std::vector<RepairedFile>* repaired) {
  std::vector<std::string> warnings;
  std::string container_source;
  auto container = load_input_mesh(scene.container, repair, out_dir, &container_source, repaired, &warnings);
  if (!container) return container.error();
  std::vector<engine::ShapeInput> shapes;
  for (const SceneObject& o : scene.objects) {
    std::string source;
    auto mesh = load_input_mesh(o.mesh, repair, out_dir, &source, repaired, &warnings);
    if (!mesh) return mesh.error();
    shapes.push_back({source, std::move(mesh.value()), o.count, o.rotation});
  }
  if (!quiet)
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return engine::build_problem(container_source, std::move(container.value()), std::move(shapes), params);
}

engine::Layout make_layout(const engine::Problem& problem, const engine::State& state, const fs::path& out_dir,
                           double seconds, std::uint64_t seed) {
  auto relative_to_out = [&](const std::string& path) {
    return fs::relative(fs::absolute(path), fs::absolute(out_dir)).generic_string();
  };
  engine::Layout layout;
  layout.container_mesh = relative_to_out(problem.container_source);
  int id = 0;
  double packed = 0.0;
  for (const engine::ObjectState& o : state.objects) {
    const engine::Shape& shape = problem.shapes[o.shape];
    layout.items.push_back({id++, relative_to_out(shape.source), o.pose.rigid(shape.centroid), shape.rotation});
    packed += shape.volume;
  }
  std::vector<int> unplaced_per_shape(problem.shapes.size(), 0);
  for (int c : state.unplaced) ++unplaced_per_shape[problem.candidates[c]];
  for (size_t s = 0; s < problem.shapes.size(); ++s)
    if (unplaced_per_shape[s] > 0) layout.unplaced.push_back({relative_to_out(problem.shapes[s].source), unplaced_per_shape[s]});
  for (const engine::Misfit& m : problem.misfits) layout.unplaced.push_back({relative_to_out(m.source), m.count});
  layout.stats = {packed / problem.container_volume, problem.container_volume, packed, seconds, seed};
  return layout;
}

// What ended the stages: "signal", "time-limit", "work-limit", or null when they ran to their end.
nlohmann::json stopped_by(const engine::PackResult& result) {
  if (g_stop_signal != 0) return "signal";
  switch (result.stop_reason) {
    case engine::StopReason::kTimeLimit: return "time-limit";
    case engine::StopReason::kWorkLimit: return "work-limit";
    case engine::StopReason::kCancelled: return "signal";
    case engine::StopReason::kNone: break;
  }
  return nullptr;
}

struct Budgets {
  double time_limit = 0.0;
  long long work_limit = 0;
};

nlohmann::json make_report(const engine::Problem& problem, const engine::PackResult& result, Params p,
                           const engine::Layout& layout, int threads, const Budgets& budgets) {
  nlohmann::json params_json;
  for (const ParamField& f : param_fields(p)) std::visit([&](auto* field) { params_json[json_key(f)] = *field; }, f.field);
  nlohmann::json stages = nlohmann::json::array();
  for (const engine::StageRecord& s : result.stages)
    stages.push_back({{"stage", s.name},
                      {"seconds", s.seconds},
                      {"work", s.work},
                      {"full_size", {s.full_size_before, s.full_size_after}},
                      {"full_size_coverage", {s.full_size_coverage_before, s.full_size_coverage_after}},
                      {"coverage", {s.coverage_before, s.coverage_after}}});
  nlohmann::json runs = nlohmann::json::array();  // the first run, then the restarts (--restarts)
  for (const engine::RunRecord& r : result.runs)
    runs.push_back({{"seed", r.seed}, {"placed", r.placed}, {"coverage", r.coverage}, {"seconds", r.seconds},
                    {"kept", r.kept}});
  return {
      {"format", "ipack.report/1"},
      {"certified", result.certificate.certified},
      {"coverage", layout.stats.coverage},
      {"container_volume", layout.stats.container_volume},
      {"packed_volume", layout.stats.packed_volume},
      {"seconds", layout.stats.seconds},
      {"seed", p.seed},
      {"threads", threads},
      {"stopped_early", result.stopped_early || g_stop_signal != 0},
      {"stopped", stopped_by(result)},
      {"time_limit", budgets.time_limit},
      {"work_limit", budgets.work_limit},
      {"work", result.work},
      {"checkpoints", result.checkpoints},
      {"peak_rss_bytes", peak_rss_bytes()},
      {"counts",
       {{"requested", problem.requested()},
        {"cannot_fit", problem.requested() - int(problem.candidates.size())},
        {"candidates", problem.candidates.size()},
        {"selected", result.placement.selected},
        {"placed", result.state.objects.size()},
        {"unplaced", result.state.unplaced.size()},
        {"dropped_below_full_size", result.below_full_size},
        {"dropped_by_certificate", result.dropped_by_certificate}}},
      {"clearance", problem.clearance},  // certified gap between items: --clearance + written_margin
      {"wall_clearance", problem.wall_clearance},  // certified gap to the wall
      {"written_margin", problem.written_margin},  // what the float files (3MF, STL) need on top
      {"min_clearance", std::isfinite(result.certificate.min_clearance) ? nlohmann::json(result.certificate.min_clearance)
                                                                       : nlohmann::json(nullptr)},
      {"selection",
       {{"initial_coverage", result.placement.coverage_target},
        {"measure", result.placement.hull_measure ? "convex hull volume" : "volume"},
        {"order", p.placement.solid_first ? "most solid shapes first" : "random"},
        {"chosen_by", p.placement.initial_coverage > 0.0 ? "--initial-coverage" : "scene"},
        {"sparse_convex_scene", result.placement.sparse_convex}}},  // r = 0.4: all convex, candidates <= 0.6 of V(C)
      {"pipeline",
       {{"path", engine::pipeline_name(result.pipeline.pipeline)},
        {"chosen_by", result.pipeline.chosen_by_scene ? "scene" : "--pipeline"},
        {"growth_selection", result.pipeline.growth_selection},
        {"fill_above", engine::kFillPipelineSelection},
        {"least_solidity", result.pipeline.least_solidity},
        {"fill_from_solidity", engine::kFillPipelineSolidity}}},
      {"cannot_fit", misfits_json(problem)},  // parts left out: no pose fits them at full size
      {"solver_proxies", solver_proxies_json(problem)},  // high-resolution shapes the solver approximates
      {"reachable_coverage", reachable_coverage(problem)},  // every candidate at full size
      {"live_coverage", engine::coverage(problem, result.grown)},  // before the finish dropped objects below full size
      {"screen",  // hole filling's feasibility screen (README "report.json")
       {{"on", p.fill.screen != 0},
        {"pairs_checked", result.screen.pairs_checked},
        {"pairs_rejected", result.screen.pairs_rejected},
        {"trials_saved", result.screen.trials_saved},
        {"trials_made", result.screen.trials_made}}},
      {"stages", stages},
      {"runs", runs},
      {"params", params_json},
  };
}

// Every object of `state` at its pose (scale 1 in a final state), as the checks saw it.
std::vector<geometry::Mesh> placed_meshes(const engine::Problem& problem, const engine::State& state) {
  std::vector<geometry::Mesh> meshes;
  for (const engine::ObjectState& o : state.objects)
    meshes.push_back({engine::placed_object(problem, o).points, problem.shapes[o.shape].mesh.faces});
  return meshes;
}

// Progress on stderr, and a certified layout.json whenever the driver has a
// new certified state: a run killed by a second signal leaves the last one.
class PackObserver : public ProgressPrinter {
 public:
  PackObserver(bool quiet, bool verbose, fs::path out_dir, std::uint64_t seed)
      : ProgressPrinter(quiet, verbose), out_dir_(std::move(out_dir)), seed_(seed) {}
  void set_problem(const engine::Problem* problem) { problem_ = problem; }
  bool wants_checkpoints() const override { return problem_ != nullptr; }
  void on_checkpoint(const engine::State& certified) override {
    const engine::Layout layout = make_layout(*problem_, certified, out_dir_, seconds(), seed_);
    const Status written = engine::write_layout((out_dir_ / "layout.json").string(), layout);
    if (!written) on_message("warning: checkpoint not written: " + written.error().message);
  }

 private:
  fs::path out_dir_;
  std::uint64_t seed_;
  const engine::Problem* problem_ = nullptr;
};


// ---- Strip packing (pack --minimize-height) ----

// What a strip run needs besides the scene: the footprint, the bound, the
// outputs and the budgets.
struct StripRun {
  engine::Footprint footprint;
  double max_height = 0.0;  // 0: no bound
  fs::path out_dir;
  std::string unit;
  bool write_stl = false;
  bool quiet = false;
  int threads = 0;
  Budgets budgets;
};

// The footprint's box is the container: the objects start on shelves in a
// box as tall as the shelves.
Result<std::unique_ptr<engine::Problem>> load_strip_problem(const Scene& scene, const StripRun& run,
                                                             const Params& params, engine::State* start) {
  std::vector<std::string> warnings;
  std::vector<engine::ShapeInput> shapes;
  double smallest = std::numeric_limits<double>::infinity();
  for (const SceneObject& o : scene.objects) {
    auto mesh = geometry::load_checked_mesh(o.mesh, &warnings);
    if (!mesh) return mesh.error();
    const geometry::Box3 box = geometry::bounding_box(mesh.value());
    smallest = std::min(smallest, 0.5 * box.size().minCoeff());
    shapes.push_back({o.mesh, std::move(mesh.value()), o.count, o.rotation});
  }
  if (!run.quiet)
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  // The shelves keep the asked gaps plus a share of the smallest object,
  // far above the margin the written files need.
  const double extra = 0.01 * smallest;
  const double wall_gap = (params.wall_clearance >= 0.0 ? params.wall_clearance : params.clearance) + extra;
  auto shelves = engine::shelf_layout(shapes, run.footprint, params.clearance + extra, wall_gap);
  if (!shelves) return shelves.error();
  const double top = std::max(shelves.value().height, run.max_height);
  geometry::Mesh box = geometry::make_box(geometry::Vec3::Zero(), geometry::Vec3(run.footprint.width, run.footprint.depth, top));
  auto problem = engine::build_problem((run.out_dir / "strip_box.off").string(), std::move(box), std::move(shapes), params);
  if (!problem) return problem.error();
  *start = engine::shelf_state(*problem.value(), shelves.value());
  return problem;
}

nlohmann::json curve_json(const std::vector<engine::HeightPoint>& curve) {
  nlohmann::json points = nlohmann::json::array();
  for (const engine::HeightPoint& p : curve) points.push_back({{"seconds", p.seconds}, {"height", p.height}});
  return points;
}

nlohmann::json strip_report(const engine::Problem& problem, const engine::StripResult& result, const Params& p,
                            const engine::Layout& layout, const StripRun& run, bool fits) {
  nlohmann::json params_json;
  Params copy = p;
  for (const ParamField& f : param_fields(copy)) std::visit([&](auto* field) { params_json[json_key(f)] = *field; }, f.field);
  const char* stopped = g_stop_signal != 0 ? "signal" : engine::stop_reason_name(result.stop_reason);
  return {
      {"format", "ipack.report/1"},
      {"mode", "minimize-height"},
      {"certified", result.certificate.certified},
      {"footprint", {run.footprint.width, run.footprint.depth}},
      {"height", result.height},  // max z of the written vertices; the floor is z = 0
      {"density", result.density},  // Σ V / (W · D · height)
      {"container_top", result.top},  // strip_box.off's top: height + certified wall gap
      {"max_height", run.max_height > 0.0 ? nlohmann::json(run.max_height) : nlohmann::json(nullptr)},
      {"fits_max_height", fits},
      {"coverage", layout.stats.coverage},  // of strip_box.off
      {"container_volume", layout.stats.container_volume},
      {"packed_volume", layout.stats.packed_volume},
      {"seconds", layout.stats.seconds},
      {"seed", p.seed},
      {"threads", run.threads},
      {"stopped", *stopped ? nlohmann::json(stopped) : nlohmann::json(nullptr)},
      {"time_limit", run.budgets.time_limit},
      {"work_limit", run.budgets.work_limit},
      {"work", result.work},
      {"peak_rss_bytes", peak_rss_bytes()},
      {"counts",
       {{"candidates", problem.candidates.size()},
        {"placed", result.state.objects.size()},
        {"unplaced", result.state.unplaced.size()},
        {"lowerings", result.lowerings},
        {"relaxations", result.relaxations},
        {"accepted", result.accepted}}},
      {"clearance", problem.clearance},
      {"wall_clearance", problem.wall_clearance},
      {"written_margin", problem.written_margin},
      {"height_curve", curve_json(result.curve)},
      {"params", params_json},
  };
}

// Writes strip_box.off, layout.json, packed.ply, packed.3mf (packed.stl) and report.json.
Status write_strip_outputs(const engine::Problem& problem, const engine::StripResult& result, const Params& params,
                           const StripRun& run, double seconds, bool fits) {
  Status written = geometry::write_mesh((run.out_dir / "strip_box.off").string(), result.container);
  engine::Layout layout = make_layout(problem, result.state, run.out_dir, seconds, params.seed);
  layout.stats.container_volume = geometry::signed_volume(result.container);
  layout.stats.coverage = layout.stats.packed_volume / layout.stats.container_volume;
  if (written) written = engine::write_layout((run.out_dir / "layout.json").string(), layout);
  const std::vector<geometry::Mesh> parts = placed_meshes(problem, result.state);
  if (written) written = geometry::write_mesh((run.out_dir / "packed.ply").string(), geometry::merge_meshes(parts));
  if (written)
    written = geometry::write_3mf_build((run.out_dir / "packed.3mf").string(),
                                        engine::build_of(problem, result.state, geometry::unit_3mf(run.unit)));
  if (written && run.write_stl)
    written = geometry::write_mesh((run.out_dir / "packed.stl").string(), geometry::merge_meshes(parts));
  if (written)
    written = engine::write_file_atomically((run.out_dir / "report.json").string(),
                                            strip_report(problem, result, params, layout, run, fits).dump(2) + "\n");
  return written;
}

// What is wrong with a strip request ("" when nothing): --footprint belongs
// to --minimize-height, which a scene's "footprint" implies; a strip needs
// two sides > 0 and no container; --max-height belongs to a strip.
std::string strip_defect(const Scene& scene, bool minimize_height, bool footprint_flag, bool max_height_flag) {
  if (footprint_flag && !minimize_height) return "--footprint needs --minimize-height (strip packing)";
  const bool strip = minimize_height || !scene.footprint.empty();
  if (!strip) return max_height_flag ? "--max-height needs --minimize-height (strip packing)" : "";
  if (!scene.container.empty())
    return "--minimize-height: the scene has a container; a strip has a footprint instead (\"footprint\": [W, D])";
  if (scene.footprint.size() != 2)
    return "--minimize-height needs --footprint W D (or \"footprint\": [W, D] in the scene file)";
  if (!(scene.footprint[0] > 0.0) || !(scene.footprint[1] > 0.0))
    return "--footprint: both sides must be > 0 (got " + std::to_string(scene.footprint[0]) + " x " +
           std::to_string(scene.footprint[1]) + ")";
  if (max_height_flag && !(scene.max_height > 0.0)) return "--max-height must be > 0";
  return "";
}

// Every object at full size in the footprint, as low as the budget allows.
int run_strip(const Scene& scene, const StripRun& run, const Params& params, PackObserver& observer) {
  engine::State start;
  auto problem = load_strip_problem(scene, run, params, &start);
  if (!problem) {
    std::fprintf(stderr, "ipack pack: %s\n", problem.error().message.c_str());
    return exit_code_of(problem.error());
  }
  std::error_code ec;
  fs::create_directories(run.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "ipack pack: cannot create output directory %s: %s\n", run.out_dir.c_str(), ec.message().c_str());
    return kExitBadInput;
  }
  if (Status cleared = clear_outputs(run.out_dir, run.quiet); !cleared) {
    std::fprintf(stderr, "ipack pack: %s\n", cleared.error().message.c_str());
    return kExitBadInput;
  }
  const engine::StripResult result = engine::minimize_height(*problem.value(), start, run.footprint, params, observer);
  if (!result.certificate.certified || !result.state.unplaced.empty() ||
      result.state.objects.size() != problem.value()->candidates.size()) {
    std::fprintf(stderr, "ipack pack: internal error: the strip layout is not certified; nothing written\n");
    return kExitInternal;
  }
  const bool fits = run.max_height <= 0.0 || result.height <= run.max_height;
  if (Status written = write_strip_outputs(*problem.value(), result, params, run, observer.seconds(), fits); !written) {
    std::fprintf(stderr, "ipack pack: %s\n", written.error().message.c_str());
    return exit_code_of(written.error());
  }
  const char* stopped = g_stop_signal != 0 ? "signal" : engine::stop_reason_name(result.stop_reason);
  std::printf("%s: all %zu objects at full size in %g x %g, height %.4f, density %.2f %%, certified (exact), %.1f s%s%s\n",
              (run.out_dir / "layout.json").string().c_str(), result.state.objects.size(), run.footprint.width,
              run.footprint.depth, result.height, 100.0 * result.density, observer.seconds(), *stopped ? " (stopped: " : "",
              *stopped ? (std::string(stopped) + ")").c_str() : "");
  if (g_stop_signal != 0) return 128 + g_stop_signal;
  if (!fits) {
    std::fprintf(stderr,
                 "ipack pack: did not fit under --max-height %g: the lowest layout found is %.4f high (written, exit %d)\n",
                 run.max_height, result.height, kExitDidNotFit);
    return kExitDidNotFit;
  }
  return kExitOk;
}

// `-o` was --object in pack before it became --out, as in every command: a
// mesh after -o is that old use, refused with a pointer to --object rather
// than taken as an output directory named after the mesh.
std::string old_object_flag(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "-o") != 0) continue;
    const std::string value = argv[i + 1];
    const std::string mesh = value.substr(0, value.find(':', value.size() > 2 && value[1] == ':' ? 2 : 0));
    std::string ext = fs::path(mesh).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    std::error_code ec;
    if (ext == ".off" || ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".3mf" ||
        fs::is_regular_file(mesh, ec))
      return "-o is --out (the output directory) in every ipack command; give object meshes with --object " + value;
  }
  return "";
}

}  // namespace

int run_pack(int argc, char** argv) {
  CLI::App app{
      "Pack copies of closed meshes into a closed container mesh, as densely as possible, and certify the result.\n\n"
      "Pipeline (paper: Packing Irregular Objects in 3D Space via Hybrid Optimization):\n"
      "  1. select objects, the most solid shapes first (volume / convex hull volume; --solid-first 0:\n"
      "     at random, as the paper), until their convex hulls' volume reaches 0.3 * V(container) (with\n"
      "     --initial-coverage r: their volume, r * V(container), as the paper); place them at the\n"
      "     centroids of a capacity-constrained power diagram, randomly rotated, shrunk to 10 %\n"
      "  2. grow them inside Chordal-Axis-Transform cells of a Delaunay tetrahedralization of surface\n"
      "     samples (one small nonlinear program per object), under scale barriers 0.1, 0.2, ... 1.0\n"
      "  3. regrow rounds for stalled objects; enlargement: stalled objects grow in their CDT cells\n"
      "     up to neighbours that hold still; replacement: a stalled object makes way for the\n"
      "     unplaced shape that grows largest in its cell, or is deleted\n"
      "  4. insertion by relaxation (our addition): objects stalled below full size are set to it,\n"
      "     then unplaced objects go at full size into the largest empty spaces; each time every\n"
      "     object shifts and turns rigidly to minimize the overlap (signed distance grids, L-BFGS),\n"
      "     and the result is kept only if no overlap is left, checked exactly (--relax-attempts\n"
      "     failures in a row end it; with --time-limit or --work-limit it takes at most\n"
      "     --relax-time-share of the budget left)\n"
      "  5. hole filling: objects at full size settle downward (-z), then the largest empty spaces\n"
      "     left are scored by how large an unplaced object grows in each alone (3 per round with\n"
      "     --fill-batch 1); the best takes it and it grows there with its neighbourhood, kept only\n"
      "     if it reaches full size (until --fill-failures rounds in a row without gain; with a limit,\n"
      "     also when it has used 1 - --relax-time-share of the budget left)\n"
      "     4 and 5 take turns (\"relaxation 2\", \"hole filling 2\", ...) while they add objects; one whose\n"
      "     turn adds none sits out. With a time or work limit, what is left then goes to hole filling\n"
      "     until no hole is left (\"hole filling (rest)\") and to relaxation (\"relaxation again\")\n"
      "  6. keep objects that reached full size, certify the layout exactly, write it\n\n"
      "Outputs in --out DIR: layout.json (ipack.layout/1), packed.ply (placed items merged),\n"
      "strip_box.off (strip packing: the certified container),\n"
      "packed.3mf (the build for printers: one object per shape, named after its file, one build item\n"
      "per placed item with its transform, in --unit), packed.stl with --stl (placed items merged,\n"
      "binary), report.json (coverage, counts, stage times,\n"
      "what stopped the run, peak memory), grown.ply (every selected object at the scale growth\n"
      "reached, including those dropped; diagnostic). Each is written to a temporary file and renamed\n"
      "into place, never half-written. Before the run, pack removes these files from DIR, with the\n"
      "temporary files of a killed run and certificate.json when it is an `ipack validate --json`\n"
      "report (it described the layout being replaced); other files in DIR are left alone.\n"
      "layout.json is also written whenever a stage ends with a new certified set of full-size\n"
      "objects, so a killed run leaves its last certified layout.\n\n"
      "Stopping: the first SIGINT (Ctrl-C) or SIGTERM stops the run at its next safe point (within\n"
      "about a second, plus the final exact check); the best certified layout so far is written as\n"
      "usual, report.json says \"stopped\": \"signal\", and pack exits 130 (SIGINT) or 143 (SIGTERM).\n"
      "A second signal exits at once with the same code; the layout.json on disk is then the last\n"
      "certified checkpoint (possibly none yet) and the other outputs may be missing.\n\n"
      "Repeatable runs: the same inputs, options, --seed and --threads give the same layout bit for bit\n"
      "(with the same library versions), but only without --time-limit: a time limit ends stages and\n"
      "decides the restarts (--restarts) by the clock. --work-limit is the reproducible budget.\n\n"
      "Strip packing (--minimize-height --footprint W D, no --container): every object at full size in\n"
      "the footprint [0, W] x [0, D] on the floor z = 0, as low as possible. The objects start on\n"
      "shelves; then a ceiling is lowered over the best layout (5 % of its height, halved when it fails)\n"
      "and the overlap relaxation pushes the objects apart under it, kept when the exact test passes.\n"
      "It runs until --time-limit or --work-limit (without one, until the step is below 0.1 %). The\n"
      "result is certified in strip_box.off (the footprint's box up to the height reached, which\n"
      "layout.json names as its container); report.json and stdout give the height (max z of the\n"
      "written vertices) and the density (volume / (W * D * height)), report.json also the height at\n"
      "each improvement (height_curve). --max-height H: a lowest layout above H is still written, with\n"
      "\"did not fit\" on stderr and exit 1. A scene file takes \"footprint\": [W, D] and \"max_height\": H\n"
      "instead of \"container\". Here --relax-margin and --relax-evaluations default to 0.06 and 500\n"
      "(sharp parts cross between samples at 0.01; a failed lowering gives way sooner).\n\n"
      "Units: lengths (clearances, mesh coordinates) are in the meshes' own units, times in seconds,\n"
      "angles in radians. -o is --out, as in every ipack command (objects: --object).\n\n"
      "Parts that cannot fit: a shape that no pose fits at full size (more volume than the container,\n"
      "longer than any two of its points are apart, or with rot=z|none taller or wider than it) is left\n"
      "out at once with a warning naming it, why, and the scales at which it could and would fit;\n"
      "report.json lists it under \"cannot_fit\" and the layout under \"unplaced\". The run goes on with\n"
      "the others (exit 0); when no shape fits, pack exits 2. When the objects asked for could fill less\n"
      "than 5 % of the container even all placed, pack warns: coverage cannot exceed that.\n"
      "Live coverage (progress) counts objects at the scale they reached; the finish keeps those at full\n"
      "size, and says so when that lowers the coverage.\n\n"
      "Exit codes: 0 done (also when --time-limit or --work-limit ended it), 1 --max-height not met\n"
      "(did not fit), 2 bad input, 3 internal error, 130 / 143 stopped by SIGINT / SIGTERM.\n\n"
      "Examples:\n"
      "  ipack pack --container data/scenes/box.off --object data/scenes/cube.off:40 --out out/cubes\n"
      "  ipack pack data/scenes/demo.json --out out/demo --time-limit 120\n"
      "  ipack pack data/scenes/demo.json --out out/demo --unit inch --stl   # 3MF in inches, and an STL\n"
      "  ipack pack data/scenes/demo.json --out out/gap --clearance 0.01 --wall-clearance 0.02\n"
      "  ipack pack -c data/scenes/box.off --object data/scenes/cube.off:20:rot=z \\\n"
      "      --object data/scenes/torus.off:5:rot=none -o out/upright && ipack validate out/upright/layout.json --check-rotation\n"
      "  ipack validate out/gap/layout.json --clearance 0.01 --wall-clearance 0.02\n"
      "  ipack pack --minimize-height --footprint 1 1 --object data/scenes/cube.off:30 \\\n"
      "      --object data/scenes/torus.off:4:rot=z --time-limit 60 -o out/strip   # lowest build of all 34 parts\n"
      "  ipack pack --minimize-height --footprint 1 1 --max-height 0.2 --object data/scenes/cube.off:30 \\\n"
      "      -o out/low --time-limit 10               # exit 1, 'did not fit': 30 cubes of 0.008 need 0.24\n",
      "ipack pack"};
  std::string scene_path;
  std::string container;
  std::vector<std::string> objects;
  std::string out_dir;
  double time_limit = 0.0;
  long long work_limit = 0;
  int threads = 0;
  bool quiet = false;
  bool verbose = false;
  std::string unit = "mm";
  bool write_stl = false;
  bool repair = false;
  bool minimize_height = false;
  std::vector<double> footprint;
  double max_height = 0.0;
  Params params;
  app.add_option("scene", scene_path, "scene file (JSON, see README 'Scene file') instead of --container/--object");
  app.add_option("--container,-c", container, "container mesh (OFF, OBJ, STL, PLY, 3MF)");
  app.add_option("--object", objects,
                 "object mesh with optional copy count and rotation, MESH[:COUNT][:rot=free|z|none] (repeatable; "
                 "COUNT default 1, rot default free): z turns it about the container's z axis only (keeps its print "
                 "orientation), none not at all");
  app.add_option("--out,-o", out_dir, "output directory (created)")->required();
  app.add_option("--seed", params.seed,
                 "random seed; same seed and thread count give the same layout (unless --time-limit ends a stage or "
                 "decides the restarts)")
      ->capture_default_str()
      ->check(unsigned_64());
  app.add_option("--time-limit", time_limit,
                 "seconds after which the run stops at its next safe point (0 = none); stages share the time by the "
                 "clock, so the layout then depends on the machine's speed and load; progress shows the time left")
      ->capture_default_str()
      ->check(value_in(kNonNegative));
  app.add_option("--work-limit", work_limit,
                 "stop at the next safe point after this much work (0 = none): a budget that, unlike "
                 "--time-limit, gives the same layout on every run. Units: " +
                     std::to_string(engine::kWorkPerRelaxEvaluation) + " per energy evaluation of the relaxation, " +
                     std::to_string(engine::kWorkPerGrowthStep) +
                     " per growth step of any stage or search for holes (a unit is about 10 ms on 2 cores); "
                     "report.json gives the work a run used. Stages share it as they share a time limit")
      ->capture_default_str()
      ->check(value_in(kWholeNonNegative));
  app.add_option("--threads", threads, "worker threads, bounding every parallel loop (0 = all cores)")
      ->capture_default_str()
      ->check(value_in(kThreadCount));
  app.add_option("--unit", unit,
                 "unit of the meshes' numbers, written into packed.3mf (meshes carry none; slicers scale by it): "
                 "um|mm|cm|in|ft|m or micron|millimeter|centimeter|inch|foot|meter")
      ->capture_default_str()
      ->check([](const std::string& u) { return geometry::unit_3mf(u).empty() ? "unknown unit '" + u + "'" : ""; });
  app.add_flag("--stl", write_stl, "also write packed.stl, the placed items merged (binary STL, floats)");
  app.add_flag("--repair", repair,
               "repair meshes that `ipack info` refuses, in memory (as `ipack repair`); each repaired mesh is "
               "written into --out as STEM.repaired.off, and the layout refers to it");
  app.add_flag("--minimize-height", minimize_height,
               "strip packing: place every object at full size in the --footprint and minimize the height they "
               "reach (no --container: the footprint's box is the container); with --time-limit or --work-limit "
               "it searches until the budget ends");
  app.add_option("--footprint", footprint, "W D: the strip's footprint [0, W] x [0, D] at z = 0 (--minimize-height)")
      ->expected(2)
      ->check(value_in(kNonNegative));
  app.add_option("--max-height", max_height,
                 "with --minimize-height: the height the objects must stay under; a lowest layout above it is "
                 "still written, with \"did not fit\" on stderr and exit 1")
      ->check(value_in(kNonNegative));
  app.add_flag("--quiet,-q", quiet, "no progress on stderr");
  app.add_flag("--verbose,-v", verbose, "also print where each growth iteration's time went");
  add_param_flags(app, params);
  if (const std::string old = old_object_flag(argc, argv); !old.empty()) {
    std::fprintf(stderr, "ipack pack: %s\n", old.c_str());
    return kExitBadInput;
  }
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  Scene scene;
  if (!scene_path.empty()) {
    if (!container.empty() || !objects.empty()) {
      std::fprintf(stderr, "ipack pack: give either a scene file or --container/--object, not both\n");
      return kExitBadInput;
    }
    auto loaded = read_scene(scene_path, params, &time_limit, &work_limit, [&](const std::string& flag) { return app.count(flag) > 0; });
    if (!loaded) {
      std::fprintf(stderr, "ipack pack: %s\n", loaded.error().message.c_str());
      return kExitBadInput;
    }
    scene = std::move(loaded.value());
    if (!scene.layout.empty()) {
      std::fprintf(stderr, "ipack pack: %s: \"layout\" makes it a fill scene: run `ipack fill %s --out DIR`\n",
                   scene_path.c_str(), scene_path.c_str());
      return kExitBadInput;
    }
  } else {
    auto parsed = scene_from_arguments(container, objects, minimize_height || !footprint.empty());
    if (!parsed) {
      std::fprintf(stderr, "ipack pack: %s\n", parsed.error().message.c_str());
      return kExitBadInput;
    }
    scene = std::move(parsed.value());
  }

  if (!footprint.empty()) scene.footprint = footprint;
  if (app.count("--max-height") > 0) scene.max_height = max_height;
  if (const std::string defect =
          strip_defect(scene, minimize_height, !footprint.empty(), app.count("--max-height") > 0);
      !defect.empty()) {
    std::fprintf(stderr, "ipack pack: %s\n", defect.c_str());
    return kExitBadInput;
  }

  // The process-wide bound covers what runs outside the engine's own arena
  // (mesh checks while loading, the writers); params.threads bounds pack().
  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  params.threads = threads;

  // Signals from here on: loading can take a while too.
  g_stop_signal = 0;
  const StopSignals stop_signals;
  PackObserver observer(quiet, verbose, out_dir, params.seed);
  observer.set_time_limit(time_limit);
  observer.set_work_limit(work_limit);
  observer.watch_flag(&g_stop_signal);
  if (!scene.footprint.empty()) {
    if (repair) {
      std::fprintf(stderr, "ipack pack: --repair is not supported with --minimize-height yet: repair the meshes "
                           "first with `ipack repair IN OUT`\n");
      return kExitBadInput;
    }
    const StripRun run{{scene.footprint[0], scene.footprint[1]}, scene.max_height, out_dir, unit, write_stl, quiet,
                       threads, {time_limit, work_limit}};
    engine::apply_strip_defaults(params);
    return run_strip(scene, run, params, observer);
  }
  observer.enter_stage("loading meshes");
  std::vector<RepairedFile> repaired;
  auto problem = load_problem(scene, params, quiet, repair, out_dir, &repaired);
  if (!problem) {
    std::fprintf(stderr, "ipack pack: %s\n", problem.error().message.c_str());
    return exit_code_of(problem.error());
  }
  for (const std::string& w : fit_warnings(*problem.value())) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "ipack pack: cannot create output directory %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return kExitBadInput;
  }
  if (Status cleared = clear_outputs(out_dir, quiet); !cleared) {
    std::fprintf(stderr, "ipack pack: %s\n", cleared.error().message.c_str());
    return kExitBadInput;
  }
  if (Status written = write_repaired(repaired); !written) {
    std::fprintf(stderr, "ipack pack: %s\n", written.error().message.c_str());
    return exit_code_of(written.error());
  }

  observer.set_problem(problem.value().get());
  const engine::PackResult result = engine::pack(*problem.value(), params, observer);
  observer.enter_stage("writing files");

  if (!result.certificate.certified) {  // pack() only returns certified states; this guards the guarantee
    std::fprintf(stderr, "ipack pack: internal error: final layout not certified; nothing written\n");
    return kExitInternal;
  }
  const int used_threads = threads > 0 ? threads : int(tbb::global_control::active_value(
                                                       tbb::global_control::max_allowed_parallelism));
  const engine::Layout layout = make_layout(*problem.value(), result.state, out_dir, observer.seconds(), params.seed);
  const fs::path dir(out_dir);
  Status written = engine::write_layout((dir / "layout.json").string(), layout);
  const std::vector<geometry::Mesh> parts = placed_meshes(*problem.value(), result.state);
  if (written && !parts.empty()) written = geometry::write_mesh((dir / "packed.ply").string(), geometry::merge_meshes(parts));
  if (written && !parts.empty())
    written = geometry::write_3mf_build((dir / "packed.3mf").string(),
                                        engine::build_of(*problem.value(), result.state, geometry::unit_3mf(unit)));
  if (written && !parts.empty() && write_stl)
    written = geometry::write_mesh((dir / "packed.stl").string(), geometry::merge_meshes(parts));
  const geometry::Mesh grown = geometry::merge_meshes(placed_meshes(*problem.value(), result.grown));
  if (written && !grown.faces.empty()) written = geometry::write_mesh((dir / "grown.ply").string(), grown);
  if (written)
    written = engine::write_file_atomically(
        (dir / "report.json").string(),
        make_report(*problem.value(), result, params, layout, used_threads, {time_limit, work_limit}).dump(2) + "\n");
  if (!written) {
    std::fprintf(stderr, "ipack pack: %s\n", written.error().message.c_str());
    return exit_code_of(written.error());
  }
  if (const std::string note = finish_note(*problem.value(), result); !note.empty() && !quiet)
    std::fprintf(stderr, "%s\n", note.c_str());
  const nlohmann::json stopped = stopped_by(result);
  const std::string why = stopped.is_null() ? "" : " (stopped: " + stopped.get<std::string>() + ")";
  const int misfit_count = problem.value()->requested() - int(problem.value()->candidates.size());
  const std::string left_out = misfit_count > 0 ? " (" + std::to_string(misfit_count) + " cannot fit, see the warnings)" : "";
  std::printf("%s: %zu of %d requested placed at full size%s, coverage %.2f %%, certified (exact), %.1f s%s\n",
              (dir / "layout.json").string().c_str(), result.state.objects.size(), problem.value()->requested(),
              left_out.c_str(), 100.0 * layout.stats.coverage, observer.seconds(), why.c_str());
  // A stopped run is told apart from a finished one by the shell's 128 + signal convention.
  if (g_stop_signal != 0) return 128 + g_stop_signal;
  return kExitOk;
}

}  // namespace ipack::apps
