// ipack pack: the main job. Reads and checks meshes, runs the engine's
// driver, and writes a certified layout, the packed mesh and a report.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "apps/param_table.h"
#include "apps/progress_printer.h"
#include "apps/scene_file.h"
#include "engine/layout_io.h"
#include "engine/object_geometry.h"
#include "engine/pack.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace ipack::apps {

namespace {

namespace fs = std::filesystem;
using engine::Params;

engine::Observer* g_interrupt_target = nullptr;
extern "C" void on_interrupt(int) {
  if (g_interrupt_target) g_interrupt_target->cancel();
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
Result<std::unique_ptr<engine::Problem>> load_problem(const Scene& scene, const Params& params, bool quiet) {
  std::vector<std::string> warnings;
  auto container = geometry::load_checked_mesh(scene.container, &warnings);
  if (!container) return container.error();
  std::vector<engine::ShapeInput> shapes;
  for (const SceneObject& o : scene.objects) {
    auto mesh = geometry::load_checked_mesh(o.mesh, &warnings);
    if (!mesh) return mesh.error();
    shapes.push_back({o.mesh, std::move(mesh.value()), o.count});
  }
  if (!quiet)
    for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  return engine::build_problem(scene.container, std::move(container.value()), std::move(shapes), params);
}

engine::Layout make_layout(const engine::Problem& problem, const engine::PackResult& result, const fs::path& out_dir,
                           double seconds, std::uint64_t seed) {
  auto relative_to_out = [&](const std::string& path) {
    return fs::relative(fs::absolute(path), fs::absolute(out_dir)).generic_string();
  };
  engine::Layout layout;
  layout.container_mesh = relative_to_out(problem.container_source);
  int id = 0;
  double packed = 0.0;
  for (const engine::ObjectState& o : result.state.objects) {
    const engine::Shape& shape = problem.shapes[o.shape];
    layout.items.push_back({id++, relative_to_out(shape.source), o.pose.rigid(shape.centroid)});
    packed += shape.volume;
  }
  std::vector<int> unplaced_per_shape(problem.shapes.size(), 0);
  for (int c : result.state.unplaced) ++unplaced_per_shape[problem.candidates[c]];
  for (size_t s = 0; s < problem.shapes.size(); ++s)
    if (unplaced_per_shape[s] > 0) layout.unplaced.push_back({relative_to_out(problem.shapes[s].source), unplaced_per_shape[s]});
  layout.stats = {packed / problem.container_volume, problem.container_volume, packed, seconds, seed};
  return layout;
}

nlohmann::json make_report(const engine::Problem& problem, const engine::PackResult& result, Params p,
                           const engine::Layout& layout, int threads) {
  nlohmann::json params_json;
  for (const ParamField& f : param_fields(p)) std::visit([&](auto* field) { params_json[json_key(f)] = *field; }, f.field);
  nlohmann::json stages = nlohmann::json::array();
  for (const engine::StageTime& s : result.stages) stages.push_back({{"stage", s.name}, {"seconds", s.seconds}});
  return {
      {"format", "ipack.report/1"},
      {"certified", result.certificate.certified},
      {"coverage", layout.stats.coverage},
      {"container_volume", layout.stats.container_volume},
      {"packed_volume", layout.stats.packed_volume},
      {"seconds", layout.stats.seconds},
      {"seed", p.seed},
      {"threads", threads},
      {"stopped_early", result.stopped_early},
      {"counts",
       {{"candidates", problem.candidates.size()},
        {"selected", result.placement.selected},
        {"placed", result.state.objects.size()},
        {"unplaced", result.state.unplaced.size()},
        {"dropped_below_full_size", result.below_full_size},
        {"dropped_by_certificate", result.dropped_by_certificate}}},
      {"clearance", problem.clearance},  // certified gap between items and to the wall
      {"min_clearance", std::isfinite(result.certificate.min_clearance) ? nlohmann::json(result.certificate.min_clearance)
                                                                       : nlohmann::json(nullptr)},
      {"stages", stages},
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

geometry::Mesh merged(const std::vector<geometry::Mesh>& meshes) {
  geometry::Mesh out;
  for (const geometry::Mesh& m : meshes) {
    const int base = int(out.vertices.size());
    out.vertices.insert(out.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const geometry::Face& f : m.faces) out.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  }
  return out;
}

}  // namespace

int run_pack(int argc, char** argv) {
  CLI::App app{
      "Pack copies of closed meshes into a closed container mesh, as densely as possible, and certify the result.\n\n"
      "Pipeline (paper: Packing Irregular Objects in 3D Space via Hybrid Optimization):\n"
      "  1. select objects at random until their volume reaches r * V(container); place them at the\n"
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
      "     failures in a row end it; with --time-limit it takes --relax-time-share of the time left,\n"
      "     and after hole filling whatever time that leaves)\n"
      "  5. hole filling: objects at full size settle downward (-z), then the largest empty spaces\n"
      "     left are scored by how large an unplaced object grows in each alone (3 per round with\n"
      "     --fill-batch 1); the best takes it and it grows there with its neighbourhood, kept only\n"
      "     if it reaches full size (until --time-limit, or without one --fill-failures rounds in a\n"
      "     row without gain)\n"
      "  6. keep objects that reached full size, certify the layout exactly, write it\n\n"
      "Outputs in --out DIR: layout.json (ipack.layout/1), packed.ply (placed items merged),\n"
      "packed.3mf (one object per item, for printers), report.json (coverage, counts, stage times),\n"
      "grown.ply (every selected object at the scale growth reached, including those dropped; diagnostic).\n\n"
      "Examples:\n"
      "  ipack pack --container data/scenes/box.off --object data/scenes/cube.off:40 --out out/cubes\n"
      "  ipack pack data/scenes/demo.json --out out/demo --time-limit 120\n",
      "ipack pack"};
  std::string scene_path;
  std::string container;
  std::vector<std::string> objects;
  std::string out_dir;
  double time_limit = 0.0;
  int threads = 0;
  bool quiet = false;
  bool verbose = false;
  Params params;
  app.add_option("scene", scene_path, "scene file (JSON, see README 'Scene file') instead of --container/--object");
  app.add_option("--container,-c", container, "container mesh (OFF, OBJ, STL, PLY)");
  app.add_option("--object,-o", objects, "object mesh with optional copy count, MESH[:COUNT] (repeatable)");
  app.add_option("--out", out_dir, "output directory (created)")->required();
  app.add_option("--seed", params.seed, "random seed; same seed and thread count give the same layout")
      ->capture_default_str()
      ->check(unsigned_64());
  app.add_option("--time-limit", time_limit, "stop at the next safe point after this many seconds (0 = none)")
      ->check(value_in(kNonNegative));
  app.add_option("--threads", threads, "worker threads (0 = all cores)")->check(value_in(kThreadCount));
  app.add_flag("--quiet,-q", quiet, "no progress on stderr");
  app.add_flag("--verbose,-v", verbose, "also print where each growth iteration's time went");
  add_param_flags(app, params);
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;

  Scene scene;
  if (!scene_path.empty()) {
    if (!container.empty() || !objects.empty()) {
      std::fprintf(stderr, "ipack pack: give either a scene file or --container/--object, not both\n");
      return kExitBadInput;
    }
    auto loaded = read_scene(scene_path, params, &time_limit, [&](const std::string& flag) { return app.count(flag) > 0; });
    if (!loaded) {
      std::fprintf(stderr, "ipack pack: %s\n", loaded.error().message.c_str());
      return kExitBadInput;
    }
    scene = std::move(loaded.value());
  } else {
    auto parsed = scene_from_arguments(container, objects);
    if (!parsed) {
      std::fprintf(stderr, "ipack pack: %s\n", parsed.error().message.c_str());
      return kExitBadInput;
    }
    scene = std::move(parsed.value());
  }

  std::unique_ptr<tbb::global_control> thread_limit;
  if (threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  ProgressPrinter observer(quiet, verbose);
  observer.set_time_limit(time_limit);
  auto problem = load_problem(scene, params, quiet);
  if (!problem) {
    std::fprintf(stderr, "ipack pack: %s\n", problem.error().message.c_str());
    return exit_code_of(problem.error());
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "ipack pack: cannot create output directory %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return kExitBadInput;
  }

  g_interrupt_target = &observer;
  std::signal(SIGINT, on_interrupt);
  const engine::PackResult result = engine::pack(*problem.value(), params, observer);
  std::signal(SIGINT, SIG_DFL);
  g_interrupt_target = nullptr;

  if (!result.certificate.certified) {  // pack() only returns certified states; this guards the guarantee
    std::fprintf(stderr, "ipack pack: internal error: final layout not certified; nothing written\n");
    return kExitInternal;
  }
  const int used_threads = threads > 0 ? threads : int(tbb::global_control::active_value(
                                                       tbb::global_control::max_allowed_parallelism));
  const engine::Layout layout = make_layout(*problem.value(), result, out_dir, observer.seconds(), params.seed);
  const fs::path dir(out_dir);
  Status written = engine::write_layout((dir / "layout.json").string(), layout);
  const std::vector<geometry::Mesh> parts = placed_meshes(*problem.value(), result.state);
  if (written && !parts.empty()) written = geometry::write_mesh((dir / "packed.ply").string(), merged(parts));
  if (written && !parts.empty()) written = geometry::write_3mf((dir / "packed.3mf").string(), parts);
  const geometry::Mesh grown = merged(placed_meshes(*problem.value(), result.grown));
  if (written && !grown.faces.empty()) written = geometry::write_mesh((dir / "grown.ply").string(), grown);
  if (written)
    written = engine::write_file_atomically(
        (dir / "report.json").string(), make_report(*problem.value(), result, params, layout, used_threads).dump(2) + "\n");
  if (!written) {
    std::fprintf(stderr, "ipack pack: %s\n", written.error().message.c_str());
    return exit_code_of(written.error());
  }
  std::printf("%s: %zu of %zu candidates placed at full size, coverage %.2f %%, certified (exact), %.1f s%s\n",
              (dir / "layout.json").string().c_str(), result.state.objects.size(), problem.value()->candidates.size(),
              100.0 * layout.stats.coverage, observer.seconds(), result.stopped_early ? " (stopped early)" : "");
  return kExitOk;
}

}  // namespace ipack::apps
