// ipack grow: the largest scale at which one object fits in a container, with
// free rotation — the growth core of the solver (paper §4.2) run on a single
// object with no barrier, for comparison with single-item solvers.

#include "apps/cli_parse.h"
#include "apps/commands.h"
#include "apps/param_table.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/orientation_choice.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/fit_check.h"
#include "engine/object_geometry.h"
#include "engine/layout_io.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/samples.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

namespace ipack::apps {
using geometry::Vec3;

namespace {
// Random turns among the start orientations, and how often a stalled object
// may be turned to a better orientation before growth ends.
constexpr int kRandomTurns = 16;
constexpr int kMaxRestarts = 3;
}  // namespace

int run_grow(int argc, char** argv) {
  CLI::App app{
      "Grow one object inside a container to the largest scale at which it fits, with free rotation:\n"
      "the solver's growth step (samples -> Delaunay -> CAT cells -> SLSQP -> exact guard) repeated\n"
      "from the container's deepest interior point, in the best of a few orientations (the shape's axes\n"
      "and principal axes along the container's axes and diagonals, random turns; again when it stalls),\n"
      "until the scale gain per iteration falls below --tolerance for 3 iterations in a row.\n"
      "The scale may exceed 1. Prints scale, rotation, translation (x = scale*R*v + t for\n"
      "v as read from the object's file) and wall time. With --out, writes DIR/grown.off (the object\n"
      "at its final pose, world coordinates), DIR/container.off and DIR/layout.json (ipack.layout/1,\n"
      "one item grown.off with the identity transform), so `ipack validate DIR/layout.json`\n"
      "certifies the result.\n\n"
      "Example:\n"
      "  ipack shapes sphere --radius 0.5 --out sphere.off && ipack shapes torus --out torus.off\n"
      "  ipack grow --container sphere.off --object torus.off --out out/grow\n",
      "ipack grow"};
  std::string container_path, object_path, out_dir;
  engine::Params params;
  params.lod.edge_ratios = {};
  int iterations = 100;
  double tolerance = 1e-4;
  app.add_option("--container,-c", container_path, "container mesh (closed)")->required();
  app.add_option("--object", object_path, "object mesh (closed)")->required();
  app.add_option("--out,-o", out_dir, "directory for grown.off, container.off and layout.json");
  // The settings pack also has are checked against pack's ranges.
  const std::vector<ParamField> fields = param_fields(params);
  app.add_option("--seed", params.seed, "seed of the tetrahedralization jitter")
      ->capture_default_str()
      ->check(unsigned_64());
  app.add_option("--max-rotation", params.growth.max_rotation, "rotation bound per step, radians")
      ->capture_default_str()
      ->check(value_in(value_range(*find_param(fields, "max-rotation"))));
  app.add_option("--iterations", iterations, "iteration limit")
      ->capture_default_str()
      ->check(value_in({1.0, 1e6, true}));
  app.add_option("--tolerance", tolerance, "stop when the relative scale gain of an iteration is below this")
      ->capture_default_str()
      ->check(value_in({0.0, 1.0, false}));
  app.add_option("--sample-spacing", params.growth.sample_spacing,
                 "object surface sample spacing, times its bounding radius")
      ->capture_default_str()
      ->check(value_in(value_range(*find_param(fields, "sample-spacing"))));
  if (const std::optional<int> exit_code = parse_arguments(app, argc, argv)) return *exit_code;
  const auto t0 = std::chrono::steady_clock::now();

  auto container = geometry::load_checked_mesh(container_path);
  if (!container) {
    std::fprintf(stderr, "ipack grow: %s\n", container.error().message.c_str());
    return kExitBadInput;
  }
  auto object = geometry::load_checked_mesh(object_path);
  if (!object) {
    std::fprintf(stderr, "ipack grow: %s\n", object.error().message.c_str());
    return kExitBadInput;
  }

  // The problem is built by hand rather than with build_problem: one object,
  // no LOD chain (always the original), and the object may be larger than the
  // container (its answer is then a scale below 1).
  engine::Problem problem;
  problem.container_source = container_path;
  problem.container = std::move(container.value());
  problem.container_volume = geometry::signed_volume(problem.container);
  problem.container_box = geometry::bounding_box(problem.container);
  problem.container_placed = std::make_unique<geometry::PlacedMesh>(
      geometry::make_placed_mesh(problem.container, problem.container.vertices));
  problem.container_query = std::make_unique<geometry::MeshQuery>(*problem.container_placed);
  {
    engine::Shape shape;
    shape.source = object_path;
    shape.mesh = std::move(object.value());
    shape.volume = geometry::signed_volume(shape.mesh);
    shape.centroid = geometry::volume_centroid(shape.mesh);
    for (const Vec3& v : shape.mesh.vertices) shape.radius = std::max(shape.radius, (v - shape.centroid).norm());
    shape.lods.push_back({shape.mesh, 1.0});
    shape.lod_samples.push_back(geometry::surface_samples(shape.mesh, params.growth.sample_spacing * shape.radius));
    problem.shapes.push_back(std::move(shape));
    problem.candidates.push_back(0);
  }
  const engine::Shape& shape = problem.shapes[0];

  double depth = 0.0;
  const Vec3 start = engine::deepest_point(*problem.container_query, problem.container_box, &depth);
  if (!(depth > 0.0)) {
    std::fprintf(stderr, "ipack grow: %s: no interior point found on a 16^3 grid (container too thin?)\n",
                 container_path.c_str());
    return kExitBadInput;
  }
  engine::State state;
  engine::ObjectState grown;
  grown.candidate = 0;
  grown.shape = 0;
  grown.pose = {0.5 * depth / shape.radius, geometry::Mat3::Identity(), start};
  state.objects.push_back(grown);
  for (int k = 0; k < 60 && !engine::inside_container(problem, engine::placed_object(problem, state.objects[0]));
       ++k)
    state.objects[0].pose.scale *= 0.5;
  // A global orientation choice first (orientation_choice.h): growth turns
  // at most --max-rotation per step, and from the identity a long part
  // stays along the axis it started on. The scale bound is where the
  // shape's thinnest box side would span the container's diagonal.
  geometry::Rng rng(params.seed);
  const std::vector<geometry::Mat3> turns = engine::orientation_candidates(problem, shape, kRandomTurns, rng);
  const engine::FreeSpace space(problem, {});
  const geometry::Box3 shape_box = geometry::bounding_box(shape.mesh);
  const double scale_bound = problem.container_box.size().norm() / std::max(shape_box.size().minCoeff(), 1e-300);
  auto reorient = [&] {
    const engine::OrientationScore best = engine::choose_orientation(space, state.objects[0], turns, scale_bound);
    const bool better = best.scale > state.objects[0].pose.scale;
    state.objects[0].pose.rotation = best.rotation;
    state.objects[0].pose.scale = best.scale;
    state.objects[0].contacts.clear();
    return better;
  };
  reorient();
  const double initial_scale = state.objects[0].pose.scale;

  engine::Observer observer;
  engine::GrowthStepOptions options;
  options.barrier = std::numeric_limits<double>::max();
  options.finest_lod = true;
  // One iteration without gain is not the end: the guard may have undone a
  // step and recorded the contact that blocked it, so the next one differs.
  constexpr int kPatience = 3;
  int restarts = 0;
  int done = 0;
  int stalled = 0;
  for (; done < iterations; ++done) {
    engine::GrowthStats stats;
    const double before = state.objects[0].pose.scale;
    state = engine::grow_step(problem, state, options, params, observer, &stats);
    if (stats.tetrahedralize_failed) break;
    stalled = state.objects[0].pose.scale / before - 1.0 < tolerance ? stalled + 1 : 0;
    // Stalled: another orientation may be free at a larger scale where the
    // object stands now; growth goes on from there.
    if (stalled >= kPatience && restarts < kMaxRestarts && reorient()) {
      ++restarts;
      stalled = 0;
    }
    if (stalled >= kPatience) {
      ++done;
      break;
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const geometry::ScaledPose& pose = state.objects[0].pose;
  const geometry::Mat3 r = pose.rotation;
  const Vec3 t = pose.position - pose.scale * (r * shape.centroid);
  std::printf("scale        %.9g\n", pose.scale);
  std::printf("rotation     [[%.9f, %.9f, %.9f], [%.9f, %.9f, %.9f], [%.9f, %.9f, %.9f]]\n", r(0, 0), r(0, 1),
              r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  std::printf("translation  [%.9g, %.9g, %.9g]\n", t.x(), t.y(), t.z());
  std::printf("volume ratio %.6g\n", std::pow(pose.scale, 3) * shape.volume / problem.container_volume);
  std::printf("start        [%.6g, %.6g, %.6g], depth %.6g, initial scale %.6g\n", start.x(), start.y(), start.z(),
              depth, initial_scale);
  std::printf("iterations   %d\n", done);
  std::printf("seconds      %.3f\n", seconds);

  if (!out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) {
      std::fprintf(stderr, "ipack grow: cannot create %s: %s\n", out_dir.c_str(), ec.message().c_str());
      return kExitBadInput;
    }
    // The grown mesh holds exactly the points the guard certified.
    const geometry::PlacedMesh placed = engine::placed_object(problem, state.objects[0]);
    geometry::Mesh grown{placed.points, shape.mesh.faces};
    const std::string dir = out_dir + "/";
    for (auto [path, mesh] : {std::pair{dir + "grown.off", &grown}, std::pair{dir + "container.off", &problem.container}}) {
      const Status written = geometry::write_mesh(path, *mesh);
      if (!written) {
        std::fprintf(stderr, "ipack grow: %s\n", written.error().message.c_str());
        return kExitBadInput;
      }
    }
    engine::Layout layout;
    layout.container_mesh = "container.off";
    layout.items.push_back({0, "grown.off", {}});
    layout.stats.container_volume = problem.container_volume;
    layout.stats.packed_volume = std::pow(pose.scale, 3) * shape.volume;
    layout.stats.coverage = layout.stats.packed_volume / problem.container_volume;
    layout.stats.seconds = seconds;
    layout.stats.seed = params.seed;
    const Status written = engine::write_layout(dir + "layout.json", layout);
    if (!written) {
      std::fprintf(stderr, "ipack grow: %s\n", written.error().message.c_str());
      return kExitBadInput;
    }
    std::printf("wrote        %slayout.json, grown.off, container.off\n", dir.c_str());
  }
  return kExitOk;
}

}  // namespace ipack::apps
