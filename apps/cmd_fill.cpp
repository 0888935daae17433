// ipack fill: new objects into the holes of an existing layout. Validates the
// layout exactly first, runs the fill driver (engine/fill/fill_layout.h; with
// --move near, items near a hole may shift and turn to make room),
// certifies old and new items together and writes the outputs as pack does.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "apps/fit_report.h"
#include "apps/scene_file.h"
#include "engine/build_file.h"
#include "engine/fill/fill_layout.h"
#include "engine/layout_io.h"
#include "engine/validate.h"
#include "geometry/file_io.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

namespace ipack::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFillFiles[] = {"layout.json", "packed.ply", "packed.3mf", "report.json"};
constexpr std::size_t kMaxListed = 20;

volatile std::sig_atomic_t g_fill_signal = 0;
extern "C" void on_fill_signal(int signal_number) {
  if (g_fill_signal != 0) _exit(128 + signal_number);
  g_fill_signal = signal_number;
}

// SIGINT / SIGTERM stop the insertion loop at its next safe point; the
// previous handlers come back when the run is over.
class FillSignals {
 public:
  FillSignals() {
    struct sigaction action {};
    action.sa_handler = on_fill_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~FillSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  FillSignals(const FillSignals&) = delete;
  FillSignals& operator=(const FillSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Progress on stderr: the phases as they begin and, during the insertion
// loop, holes left, objects inserted, rate and ETA at most once a second.
class FillPrinter : public engine::FillObserver {
 public:
  explicit FillPrinter(bool quiet) : quiet_(quiet) {}
  void on_message(const std::string& m) override { line(m); }
  void on_fill_progress(const engine::FillProgress& p) override {
    char text[256];
    const std::string eta = p.eta >= 0.0 ? format("%.0f s", p.eta) : "?";
    std::snprintf(text, sizeof text, "fill%s: %6d holes left  %5d inserted  %4d candidates left  %5.2f /s  ETA %s",
                  p.near_pass ? " (moving items)" : "", p.holes_left, p.inserted, p.unplaced, p.rate, eta.c_str());
    line(text);
  }
  void line(const std::string& text) {
    if (quiet_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    char clock[64];
    if (has_time_limit())
      std::snprintf(clock, sizeof clock, "[%7.1f s, %4.0f s left] ", seconds(), std::max(0.0, time_limit() - seconds()));
    else
      std::snprintf(clock, sizeof clock, "[%7.1f s] ", seconds());
    std::fprintf(stderr, "%s%s\n", clock, text.c_str());
  }

 private:
  static std::string format(const char* spec, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, spec, v);
    return buf;
  }
  bool quiet_;
  std::mutex mutex_;
};

long long peak_rss() {
  struct rusage usage {};
  return getrusage(RUSAGE_SELF, &usage) == 0 ? static_cast<long long>(usage.ru_maxrss) * 1024 : 0;
}

// The meshes of the job: the layout's (one shape per distinct file, its
// items' count) first, then the new objects'.
struct Job {
  std::string layout_path;
  engine::Layout layout;
  std::string container_path;
  std::vector<std::string> item_paths;  // resolved, per item
  std::vector<SceneObject> objects;     // resolved mesh paths
};

// With `item_modes` (--move near) one shape per file and rotation mode, so
// that a moved item turns only as its layout entry allows.
Result<std::unique_ptr<engine::Problem>> build_fill_problem(const Job& job, const engine::Params& params, bool item_modes,
                                                             std::vector<int>* shape_of_item, int* old_shapes,
                                                             std::vector<std::string>* warnings) {
  auto container = geometry::load_checked_mesh(job.container_path, warnings);
  if (!container) return container.error();
  std::vector<engine::ShapeInput> shapes;
  std::map<std::string, int> index_of;
  for (std::size_t i = 0; i < job.item_paths.size(); ++i) {
    const std::string& path = job.item_paths[i];
    const engine::RotationMode mode = item_modes ? job.layout.items[i].rotation_mode : engine::RotationMode::kFree;
    const std::string key = fs::weakly_canonical(path).string() + "|" + std::to_string(static_cast<int>(mode));
    auto [it, fresh] = index_of.try_emplace(key, static_cast<int>(shapes.size()));
    if (fresh) {
      auto mesh = geometry::load_checked_mesh(path, warnings);
      if (!mesh) return mesh.error();
      shapes.push_back({path, std::move(mesh.value()), 0, mode});
    }
    ++shapes[it->second].count;
    shape_of_item->push_back(it->second);
  }
  *old_shapes = static_cast<int>(shapes.size());
  for (const SceneObject& o : job.objects) {
    auto mesh = geometry::load_checked_mesh(o.mesh, warnings);
    if (!mesh) return mesh.error();
    shapes.push_back({o.mesh, std::move(mesh.value()), o.count, o.rotation});
  }
  auto problem = engine::build_problem(job.container_path, std::move(container.value()), std::move(shapes), params);
  if (!problem) return problem.error();
  // Shape indices of the items assume every layout mesh is among the shapes: a placed item fits.
  const auto placed_misfit = [&](const engine::Misfit& m) {
    return std::find(job.item_paths.begin(), job.item_paths.end(), m.source) != job.item_paths.end();
  };
  if (std::any_of(problem.value()->misfits.begin(), problem.value()->misfits.end(), placed_misfit))
    return make_error(ErrorKind::kInternal, job.layout_path + ": a placed item's mesh was judged unable to fit the container");
  return problem;
}

std::string relative_to(const fs::path& out_dir, const std::string& path) {
  return fs::relative(fs::absolute(path), fs::absolute(out_dir)).generic_string();
}

// The output layout: the input's items exactly as read (poses, ids, rotation
// modes; paths relative to --out) except the poses of those --move near
// moved, then the newcomers.
engine::Layout output_layout(const Job& job, const engine::Problem& problem, const engine::FillLayoutResult& result,
                             const fs::path& out_dir, double seconds, std::uint64_t seed) {
  engine::Layout out;
  out.container_mesh = relative_to(out_dir, job.container_path);
  int next_id = 0;
  double packed = 0.0;
  for (std::size_t i = 0; i < job.layout.items.size(); ++i) {
    engine::LayoutItem item = job.layout.items[i];
    item.mesh = relative_to(out_dir, job.item_paths[i]);
    if (result.moved[i]) item.pose = engine::item_pose(problem, result, {}, i);
    next_id = std::max(next_id, item.id + 1);
    packed += problem.shapes[result.state.objects[i].shape].volume;
    out.items.push_back(item);
  }
  for (std::size_t j = job.layout.items.size(); j < result.state.objects.size(); ++j) {
    const engine::ObjectState& o = result.state.objects[j];
    const engine::Shape& shape = problem.shapes[o.shape];
    out.items.push_back({next_id++, relative_to(out_dir, shape.source), o.pose.rigid(shape.centroid), shape.rotation});
    packed += shape.volume;
  }
  std::map<int, int> unplaced;
  for (int c : result.state.unplaced) ++unplaced[problem.candidates[c]];
  for (const auto& [shape, count] : unplaced) out.unplaced.push_back({relative_to(out_dir, problem.shapes[shape].source), count});
  for (const engine::Misfit& m : problem.misfits) out.unplaced.push_back({relative_to(out_dir, m.source), m.count});
  out.stats = {packed / problem.container_volume, problem.container_volume, packed, seconds, seed};
  return out;
}

std::vector<geometry::Mesh> placed_meshes(const engine::Problem& problem, const engine::FillLayoutResult& result,
                                          const std::vector<geometry::RigidTransform>& fixed_poses) {
  std::vector<geometry::Mesh> meshes;
  for (std::size_t j = 0; j < result.state.objects.size(); ++j) {
    const engine::ObjectState& o = result.state.objects[j];
    const engine::Shape& shape = problem.shapes[o.shape];
    meshes.push_back({geometry::transformed_vertices(shape.mesh, engine::item_pose(problem, result, fixed_poses, j)),
                      shape.mesh.faces});
  }
  return meshes;
}

struct Timings {
  double validate = 0.0, load = 0.0, certify = 0.0;
};

// How the run was bounded and how far it went.
struct RunSettings {
  std::string move;
  double time_limit = 0.0;
  long long work_limit = 0;
  long long work = 0;  // units used
  bool stopped_by_signal = false;
};

// The ids (input layout's) of the fixed items that moved.
nlohmann::json moved_ids(const engine::FillLayoutResult& result, const engine::Layout& input) {
  nlohmann::json ids = nlohmann::json::array();
  for (std::size_t i = 0; i < result.moved.size(); ++i)
    if (result.moved[i]) ids.push_back(input.items[i].id);
  return ids;
}

nlohmann::json fill_report(const engine::Problem& problem, const engine::FillLayoutResult& result,
                           const engine::ValidationReport& certificate, const engine::Layout& layout,
                           const engine::Layout& input, const Timings& t, int dropped, double clearance,
                           std::uint64_t seed, const RunSettings& run) {
  nlohmann::json per = nlohmann::json::array();
  std::vector<double> seconds;
  int grown = 0, near = 0;
  for (const engine::InsertionRecord& r : result.insertions) {
    per.push_back({{"mesh", problem.shapes[problem.candidates[r.candidate]].source},
                   {"seconds", r.seconds},
                   {"hole_radius", r.hole_radius},
                   {"grown", r.grown},
                   {"items_moved", r.moved.size()}});
    seconds.push_back(r.seconds);
    grown += r.grown;
    near += r.near;
  }
  const nlohmann::json moved = moved_ids(result, input);
  std::sort(seconds.begin(), seconds.end());
  const int inserted = static_cast<int>(result.insertions.size());
  const char* stopped = run.stopped_by_signal ? "signal" : engine::stop_reason_name(result.stop_reason);
  return {
      {"format", "ipack.fill-report/1"},
      {"certified", certificate.certified},
      {"fixed_items", result.fixed},
      {"holes_found", result.holes_found},  // pairwise apart, able to take the smallest candidate, at the start
      {"holes_tried", result.holes_tried},
      {"objects_inserted", inserted},
      {"inserted_at_once", inserted - grown - near},
      {"inserted_by_growth", grown},
      {"inserted_by_moving_items", near},  // --move near: after items near the hole moved
      {"growth_attempts", result.growth_attempts},
      {"move", run.move},
      {"near_attempts", result.near_attempts},  // relaxations tried with items near a hole moving
      {"near_settled", result.near_settled},    // ... that reached no overlap (the exact test then decided)
      {"near_rescued", result.near_rescued},    // ... kept after widening rounds (the first exact test refused them)
      {"items_moved", moved.size()},            // input items whose pose changed (the others are bit for bit)
      {"moved_item_ids", moved},
      {"dropped_by_certificate", dropped},
      {"candidates_left", result.state.unplaced.size()},
      {"volume_added", result.volume_added},
      {"coverage", layout.stats.coverage},
      {"container_volume", layout.stats.container_volume},
      {"packed_volume", layout.stats.packed_volume},
      {"seconds_per_insertion", inserted > 0 ? nlohmann::json(result.seconds_inserting / inserted) : nlohmann::json(nullptr)},
      {"median_seconds_per_insertion", inserted > 0 ? nlohmann::json(seconds[seconds.size() / 2]) : nlohmann::json(nullptr)},
      {"seconds",
       {{"total", layout.stats.seconds},
        {"validate_input", t.validate},
        {"load", t.load},
        {"holes", result.seconds_holes},
        {"inserting", result.seconds_inserting},
        {"certify", t.certify}}},
      {"clearance", clearance},  // the gap certified between items: the written files' margin, or 0 when the input's items are closer
      {"min_clearance", std::isfinite(certificate.min_clearance) ? nlohmann::json(certificate.min_clearance) : nlohmann::json(nullptr)},
      {"seed", seed},
      {"time_limit", run.time_limit},
      {"work_limit", run.work_limit},
      {"work_units", run.work},
      {"stopped", *stopped ? nlohmann::json(stopped) : nlohmann::json(nullptr)},
      {"peak_rss_bytes", peak_rss()},
      {"insertions", per},
  };
}

// Lists what the input layout's certificate found (it is refused).
void print_refusal(const std::string& path, const engine::ValidationReport& r) {
  std::fprintf(stderr, "ipack fill: %s is not a clean layout (%zu violations); nothing written. Check it with `ipack validate %s`:\n",
               path.c_str(), r.violations.size(), path.c_str());
  for (std::size_t k = 0; k < r.violations.size() && k < kMaxListed; ++k) {
    const engine::Violation& v = r.violations[k];
    const std::string b = v.item_b < 0 ? "container" : "item " + std::to_string(v.item_b);
    std::fprintf(stderr, "  %-21s item %d - %s\n", engine::violation_kind_name(v.kind), v.item_a, b.c_str());
  }
  if (r.violations.size() > kMaxListed) std::fprintf(stderr, "  ... and %zu more\n", r.violations.size() - kMaxListed);
}

// LAYOUT.json or a fill scene {"layout": ..., "objects": [...]}: a layout has "format".
Result<bool> is_layout_file(const std::string& path) {
  Result<std::string> text = geometry::read_input_file(path, geometry::kMaxJsonFileBytes, "layout or scene file");
  if (!text) return text.error();
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return make_error(ErrorKind::kParse, path + ": not valid JSON");
  return j.is_object() && j.contains("format");
}

Status clear_fill_outputs(const fs::path& dir) {
  std::error_code ec;
  for (const char* name : kFillFiles) {
    fs::remove(dir / name, ec);
    if (ec) return make_error(ErrorKind::kIo, (dir / name).string() + ": cannot remove the earlier run's file (" + ec.message() + ")");
  }
  return Ok{};
}

Status write_outputs(const fs::path& dir, const engine::Layout& layout, const std::vector<geometry::Mesh>& parts,
                     const engine::Problem& problem, const engine::State& state, const nlohmann::json& report) {
  Status written = engine::write_layout((dir / "layout.json").string(), layout);
  if (written && !parts.empty()) written = geometry::write_mesh((dir / "packed.ply").string(), geometry::merge_meshes(parts));
  if (written && !parts.empty())
    written = geometry::write_3mf_build((dir / "packed.3mf").string(), engine::build_of(problem, state, "millimeter"));
  if (written) written = engine::write_file_atomically((dir / "report.json").string(), report.dump(2) + "\n");
  return written;
}

int fail(const Error& error) {
  std::fprintf(stderr, "ipack fill: %s\n", error.message.c_str());
  return exit_code_of(error);
}

constexpr const char* kHelp =
    "Fill the holes of an existing layout with new objects. By default the layout's items do not\n"
    "move: they come back in the output bit for bit (same poses, ids and rotation modes; mesh paths\n"
    "rewritten relative to --out). With --move near, items next to a hole may shift and turn.\n\n"
    "  ipack fill LAYOUT.json --object MESH[:COUNT][:rot=free|z|none] ... --out DIR\n"
    "  ipack fill SCENE.json --out DIR      SCENE: {\"layout\": \"LAYOUT.json\", \"objects\": [...],\n"
    "                                        \"seed\": 1, \"time_limit\": 60, \"work_limit\": 3000}\n"
    "                                        (paths relative to it; a flag wins over the file)\n\n"
    "LAYOUT.json is any ipack.layout/1 file (from pack, or written by another tool); its container and\n"
    "meshes are the paths in it. It is first certified with the exact validator (as `ipack validate`);\n"
    "if it has violations, fill lists them and exits 1 without writing anything.\n\n"
    "How it fills (a fast loop, not the pack pipeline):\n"
    "  1. holes: the medial balls of the free-space distance field (container minus every item; voxel\n"
    "     --field-voxel times the smallest new object's radius), largest first, each measured exactly\n"
    "     when it comes up (--holes probes: a probe grid, spacing --probe-spacing times that radius,\n"
    "     the largest probe measured exactly and moved uphill on its distance)\n"
    "  2. the largest unplaced shapes that could fit it (ball of their volume no wider than the hole)\n"
    "     go at full size at the hole's centre, at the first of --turns random turns that the exact\n"
    "     check against the neighbours passes (broad phase over old and new items)\n"
    "  3. if no turn fits, the largest shape grows alone in its cell among its neighbours (up to\n"
    "     --growth-iterations steps of the growth program) and is kept only at full size\n"
    "  3b. with --move near, once no hole is left: the holes that took nothing are offered again,\n"
    "     largest first (a newcomer that fits at once still goes in at once). The largest shape that\n"
    "     could fit (ball of its volume up to --near-size-ratio times the hole's radius) goes at full\n"
    "     size at the hole's centre and\n"
    "     the items within reach (box within the hole's radius plus its bounding radius; at most\n"
    "     --near-movers, the closest) shift and turn rigidly with it to minimize their overlap (the\n"
    "     overlap relaxation of pack, --near-evaluations L-BFGS steps), the rest held. Kept only when\n"
    "     the exact test finds the newcomer and every moved item clear of all others and inside the\n"
    "     container. Items never leave and never shrink; a rot=z/none item turns only as allowed.\n"
    "  4. the probes around a newcomer are measured again; a hole that took nothing is not offered\n"
    "     again. Repeated while holes, candidates and time remain.\n"
    "  5. the finish certifies old and new items together exactly (dropping a newcomer it refuses).\n\n"
    "Outputs in --out DIR, each written to a temporary file and renamed: layout.json (old items then\n"
    "new ones; \"unplaced\" lists the new objects left over), packed.ply (all items merged), packed.3mf\n"
    "(the build, in mm), report.json (holes found and tried, objects inserted and how: at once, by\n"
    "growth, by moving items; the ids of the items that moved, volume added, time per insertion and\n"
    "each insertion's time, phase times, work units, peak memory). Progress on stderr: holes left,\n"
    "objects inserted, rate and the time until the holes left are tried at that rate (ETA).\n\n"
    "--move none (the default) keeps every item still. --move near lets the items near a hole move\n"
    "(3b): slower per hole, it fills holes slightly too small for a newcomer; the items it did not move\n"
    "still come back bit for bit, and report.json lists the ids of those it moved.\n\n"
    "Budgets: --time-limit (seconds, clock) or --work-limit (work units: exact checks of a newcomer's\n"
    "pose, growth steps, relaxation steps; the same run stops at the same point on every machine and\n"
    "thread count, use it with --threads 1 for benchmarks).\n\n"
    "Exit codes: 0 done (also when --time-limit or --work-limit ended it), 1 the input layout has\n"
    "violations, 2 bad input (the message names the file and the defect), 3 internal error, 130 / 143\n"
    "stopped by SIGINT / SIGTERM (the objects inserted so far are certified and written).\n\n"
    "Examples:\n"
    "  ipack pack -c data/scenes/box.off --object data/scenes/torus.off:8 -o out/first --time-limit 30\n"
    "  ipack fill out/first/layout.json --object data/scenes/cube.off:40 -o out/filled --time-limit 30\n"
    "  ipack fill out/first/layout.json --object data/scenes/cube.off:40 -o out/near --move near --work-limit 3000\n"
    "  ipack validate out/filled/layout.json\n"
    "  bench/make_fill_scene.py out/grid && ipack fill out/grid/fill.json -o out/grid-filled --time-limit 120\n";

}  // namespace

int run_fill(int argc, char** argv) {
  CLI::App app{kHelp, "ipack fill"};
  std::string input;
  std::vector<std::string> objects;
  std::string out_dir;
  double time_limit = 0.0;
  long long work_limit = 0;
  int threads = 0;
  std::string move = "none";
  bool quiet = false;
  engine::Params params;
  engine::FillLayoutParams fill;
  app.add_option("layout", input, "LAYOUT.json (ipack.layout/1) or a fill scene file (JSON with \"layout\")")->required();
  app.add_option("--object", objects,
                 "new object mesh with optional copy count and rotation, MESH[:COUNT][:rot=free|z|none] (repeatable)");
  app.add_option("--out,-o", out_dir, "output directory (created)")->required();
  app.add_option("--seed", params.seed, "random seed of the turns and the probes' jitter")->capture_default_str()->check(unsigned_64());
  app.add_option("--time-limit", time_limit, "seconds after which the insertions stop (0 = none); the finish still certifies")
      ->capture_default_str()
      ->check(value_in(kNonNegative));
  app.add_option("--work-limit", work_limit,
                 "work units after which the insertions stop (0 = none): the reproducible budget; the finish still certifies")
      ->capture_default_str()
      ->check(value_in(kWholeNonNegative));
  app.add_option("--threads", threads, "worker threads (0 = all cores)")->capture_default_str()->check(value_in(kThreadCount));
  app.add_option("--move", move,
                 "none: placed items do not move (default); near: items near a hole shift and turn rigidly to make room")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "near"}));
  app.add_option("--turns", fill.turns, "random turns tried at full size at a hole's centre, per shape")
      ->capture_default_str()
      ->check(value_in({1, 10000, true}));
  app.add_option("--growth-iterations", fill.growth_iterations,
                 "growth steps of a newcomer in its cell when no turn fits at once (0 = never grow)")
      ->capture_default_str()
      ->check(value_in({0, 1000, true}));
  app.add_option("--probe-spacing", fill.probe_spacing,
                 "hole probes' grid step, times the smallest new object's bounding radius (smaller: finer holes, slower start)")
      ->capture_default_str()
      ->check(value_in({0.05, 100.0, false}));
  std::string hole_finder = "field";
  app.add_option("--holes", hole_finder,
                 "where holes come from: field (the free-space distance field's medial balls, refined exactly) or "
                 "probes (a probe grid, exact at the top)")
      ->capture_default_str()
      ->check(CLI::IsMember({"field", "probes"}));
  app.add_option("--field-voxel", fill.field_voxel, "the free-space field's voxel, times the smallest new object's bounding radius")
      ->capture_default_str()
      ->check(value_in({0.05, 10.0, false}));
  app.add_option("--near-size-ratio", fill.near_size_ratio,
                 "--move near: a shape is tried in a hole when the ball of its volume is at most this times the hole's radius")
      ->capture_default_str()
      ->check(value_in({0.1, 10.0, false}));
  app.add_option("--near-movers", fill.near_movers, "--move near: at most this many items move per insertion, the closest to the hole")
      ->capture_default_str()
      ->check(value_in({1, 1000, true}));
  app.add_option("--near-evaluations", fill.near_evaluations, "--move near: energy evaluations (L-BFGS) per relaxation")
      ->capture_default_str()
      ->check(value_in({1, 100000, true}));
  app.add_flag("--quiet,-q", quiet, "no progress on stderr");
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  Job job;
  auto layout_file = is_layout_file(input);
  if (!layout_file) return fail(layout_file.error());
  if (*layout_file) {
    job.layout_path = input;
    auto scene = scene_from_arguments("-", objects);
    if (!scene) return fail(scene.error());
    job.objects = scene.value().objects;
  } else {
    if (!objects.empty()) return fail(make_error(ErrorKind::kInvalidArgument, "give either a fill scene file or --object, not both"));
    auto scene = read_scene(input, params, &time_limit, &work_limit, [&](const std::string& flag) { return app.count(flag) > 0; });
    if (!scene) return fail(scene.error());
    if (scene.value().layout.empty())
      return fail(make_error(ErrorKind::kInvalidArgument, input + ": a fill scene needs \"layout\" (the layout to fill), not \"container\""));
    job.layout_path = scene.value().layout;
    job.objects = scene.value().objects;
  }
  fill.move_near = move == "near";
  fill.seed = params.seed;
  fill.holes = hole_finder == "probes" ? engine::HoleSourceKind::kProbes : engine::HoleSourceKind::kField;

  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0) thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  params.threads = threads;
  FillPrinter printer(quiet);
  printer.set_time_limit(time_limit);
  printer.set_work_limit(work_limit);
  g_fill_signal = 0;
  const FillSignals signals;
  printer.watch_flag(&g_fill_signal);

  // New objects first: a missing mesh is named before the layout's check runs.
  for (const SceneObject& o : job.objects)
    if (auto mesh = geometry::read_mesh(o.mesh); !mesh) return fail(mesh.error());
  auto layout = engine::read_layout(job.layout_path);
  if (!layout) return fail(layout.error());
  job.layout = std::move(layout.value());
  job.container_path = engine::resolve_relative(job.layout_path, job.layout.container_mesh);
  for (const engine::LayoutItem& item : job.layout.items) job.item_paths.push_back(engine::resolve_relative(job.layout_path, item.mesh));

  Timings t;
  printer.line("validating " + job.layout_path + " (" + std::to_string(job.layout.items.size()) + " items)");
  engine::ValidateOptions check;
  check.threads = threads;
  auto input_report = engine::validate_layout(job.layout, job.layout_path, check);
  if (!input_report) return fail(input_report.error());
  t.validate = printer.seconds();
  if (!input_report.value().certified) {
    print_refusal(job.layout_path, input_report.value());
    return kExitViolations;
  }

  printer.line("loading meshes");
  std::vector<std::string> warnings;
  std::vector<int> shape_of_item;
  int old_shapes = 0;
  auto problem = build_fill_problem(job, params, fill.move_near, &shape_of_item, &old_shapes, &warnings);
  if (!problem) return fail(problem.error());
  const engine::Problem& pb = *problem.value();
  if (!quiet) {
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    for (const engine::Misfit& m : pb.misfits) std::fprintf(stderr, "warning: %s cannot fit: %s\n", m.source.c_str(), m.reason.c_str());
  }
  const fs::path dir(out_dir);
  std::error_code ec;
  if (fs::equivalent(dir / "layout.json", job.layout_path, ec))
    return fail(make_error(ErrorKind::kInvalidArgument, "--out " + out_dir + " holds the input layout: its layout.json would be replaced; choose another directory"));
  fs::create_directories(dir, ec);
  if (ec) return fail(make_error(ErrorKind::kIo, out_dir + ": cannot create the output directory (" + ec.message() + ")"));
  if (Status cleared = clear_fill_outputs(dir); !cleared) return fail(cleared.error());

  // The layout's items, each a candidate of its mesh's shape, at its exact pose.
  std::vector<engine::ObjectState> fixed;
  std::vector<geometry::RigidTransform> fixed_poses;
  std::vector<int> next_candidate(pb.shapes.size(), -1), unplaced;
  for (int c = int(pb.candidates.size()) - 1; c >= 0; --c) next_candidate[pb.candidates[c]] = c;
  for (std::size_t i = 0; i < job.layout.items.size(); ++i) {
    engine::ObjectState o;
    o.shape = shape_of_item[i];
    o.candidate = next_candidate[o.shape]++;
    const geometry::RigidTransform& pose = job.layout.items[i].pose;
    o.pose.rotation = pose.rotation;
    o.pose.position = pose.translation + pose.rotation * pb.shapes[o.shape].centroid;
    fixed.push_back(o);
    fixed_poses.push_back(pose);
  }
  for (int c = 0; c < int(pb.candidates.size()); ++c)
    if (pb.candidates[c] >= old_shapes) unplaced.push_back(c);
  t.load = printer.seconds() - t.validate;

  printer.line("finding holes");
  engine::FillLayoutResult result = engine::fill_layout(pb, fixed, fixed_poses, unplaced, fill, params, printer);

  printer.line("certifying " + std::to_string(result.state.objects.size()) + " items");
  const double certify_start = printer.seconds();
  engine::ValidateOptions final_check;
  final_check.threads = threads;
  final_check.clearance = pb.clearance;
  final_check.wall_clearance = pb.wall_clearance;
  int dropped = 0;
  engine::ValidationReport certificate = engine::certify_fill(pb, result, fixed_poses, final_check, &dropped);
  if (!certificate.certified) {
    // The input's own gaps are below the written files' margin: certify what it promised (no contact).
    final_check.clearance = 0.0;
    final_check.wall_clearance = -1.0;
    certificate = engine::certify_fill(pb, result, fixed_poses, final_check, &dropped);
    if (!quiet) std::fprintf(stderr, "note: the input's items are closer than packed.3mf's rounding allows; certified without clearance\n");
  }
  t.certify = printer.seconds() - certify_start;
  if (!certificate.certified) {
    std::fprintf(stderr, "ipack fill: internal error: the filled layout is not certified; nothing written\n");
    return kExitInternal;
  }
  const engine::Layout out = output_layout(job, pb, result, dir, printer.seconds(), params.seed);
  const RunSettings run{move, time_limit, work_limit, printer.work(), g_fill_signal != 0};
  const nlohmann::json report = fill_report(pb, result, certificate, out, job.layout, t, dropped, final_check.clearance,
                                             params.seed, run);
  if (Status written = write_outputs(dir, out, placed_meshes(pb, result, fixed_poses), pb, result.state, report); !written)
    return fail(written.error());
  const int inserted = static_cast<int>(result.insertions.size());
  const char* stopped = g_fill_signal != 0 ? "signal" : engine::stop_reason_name(result.stop_reason);
  const long long moved = std::count(result.moved.begin(), result.moved.end(), 1);
  std::printf("%s: %d objects inserted into %d holes tried (%d found) among %d fixed items (%lld moved), volume +%.6g, "
              "coverage %.2f %%, certified (exact), %.1f s%s%s%s\n",
              (dir / "layout.json").string().c_str(), inserted, result.holes_tried, result.holes_found, result.fixed,
              moved, result.volume_added, 100.0 * out.stats.coverage, printer.seconds(), *stopped ? " (stopped: " : "", stopped,
              *stopped ? ")" : "");
  if (g_fill_signal != 0) return 128 + g_fill_signal;
  return kExitOk;
}

}  // namespace ipack::apps
