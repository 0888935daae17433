#include "engine/problem.h"

#include "geometry/convex_hull.h"
#include "geometry/mesh_io.h"
#include "geometry/samples.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <optional>

namespace ipack::engine {

namespace {

// The container's field: this much coarser than the shapes' (12 voxels per
// smallest radius at Params::screen_voxels_per_radius's default 48).
constexpr double kContainerVoxelShare = 0.25;
constexpr double kContainerVoxelBudget = 2e6;  // bounds build time and memory on large containers
// Two parts written to a float file may each move by one shift toward the
// other; a quarter more keeps them apart after that.
constexpr double kWrittenShiftsApart = 2.5;

double max_distance_from(const Mesh& mesh, const Vec3& c) {
  double r = 0.0;
  for (const Vec3& v : mesh.vertices) r = std::max(r, (v - c).norm());
  return r;
}

// The LOD chain the solver reads. A high-resolution input (a 75,000-triangle
// scan) costs the growth programs and the relaxation in proportion to its
// vertices while adding little their approximations can use; above the cap
// the chain is built on a decimated proxy instead, and the exact checks still
// read the original (the guard's contacts, on the original, feed the growth
// samples where the proxy is off).
Result<std::vector<geometry::LodLevel>> solver_lod_chain(const Shape& shape, const LodParams& lod) {
  if (lod.max_solver_vertices <= 0 || int(shape.mesh.vertices.size()) <= lod.max_solver_vertices)
    return geometry::build_lod_chain(shape.mesh, lod.edge_ratios);
  Result<Mesh> proxy = geometry::simplify_mesh(shape.mesh, std::max(lod.max_solver_vertices, 4));
  if (!proxy) return proxy.error();
  return geometry::build_lod_chain(proxy.value(), lod.edge_ratios);
}

}  // namespace

RestSurface::RestSurface(const Mesh& m)
    : mesh(m), placed(geometry::make_placed_mesh(mesh, mesh.vertices)), query(placed) {}

Result<std::unique_ptr<Problem>> build_problem(std::string container_path, Mesh container,
                                               std::vector<ShapeInput> shapes, const Params& params) {
  auto problem = std::make_unique<Problem>();
  problem->container_source = std::move(container_path);
  problem->container = std::move(container);
  problem->container_volume = geometry::signed_volume(problem->container);
  problem->container_box = geometry::bounding_box(problem->container);
  if (!(problem->container_volume > 0.0))
    return make_error(ErrorKind::kZeroVolume, problem->container_source + ": container encloses no volume");
  if (shapes.empty()) return make_error(ErrorKind::kInvalidArgument, "no objects to pack");

  problem->container_placed = std::make_unique<geometry::PlacedMesh>(
      geometry::make_placed_mesh(problem->container, problem->container.vertices));
  problem->container_query = std::make_unique<geometry::MeshQuery>(*problem->container_placed);

  ContainerReach reach = container_reach(problem->container, nullptr, problem->container_volume);
  for (ShapeInput& input : shapes) {
    if (input.count < 1)
      return make_error(ErrorKind::kInvalidArgument,
                        input.path + ": object count must be at least 1 (got " + std::to_string(input.count) + ")");
    Shape shape;
    shape.source = input.path;
    shape.mesh = std::move(input.mesh);
    shape.rotation = input.rotation;
    shape.volume = geometry::signed_volume(shape.mesh);
    shape.hull_volume = std::max(shape.volume, geometry::convex_hull_volume(shape.mesh));
    shape.centroid = geometry::volume_centroid(shape.mesh);
    shape.radius = max_distance_from(shape.mesh, shape.centroid);
    shape.components = std::make_shared<const std::vector<int>>(geometry::component_representatives(shape.mesh));
    if (!(shape.volume > 0.0))
      return make_error(ErrorKind::kZeroVolume, shape.source + ": object encloses no volume");
    const double wall_gap = params.wall_clearance >= 0.0 ? params.wall_clearance : params.clearance;
    if (std::optional<Misfit> misfit = cannot_fit(shape.mesh, shape.volume, shape.radius, shape.rotation, reach, wall_gap)) {
      if (!(reach.depth > 0.0)) {  // the deepest point only for a misfit's fit_scale: it costs thousands of queries
        reach = container_reach(problem->container, problem->container_query.get(), problem->container_volume);
        misfit = cannot_fit(shape.mesh, shape.volume, shape.radius, shape.rotation, reach, wall_gap);
      }
      misfit->source = shape.source;
      misfit->count = input.count;
      problem->misfits.push_back(std::move(*misfit));
      continue;
    }

    auto lods = solver_lod_chain(shape, params.lod);
    if (!lods) return lods.error();
    shape.lods = std::move(lods.value());
    const double spacing = params.growth.sample_spacing * shape.radius;
    for (const geometry::LodLevel& level : shape.lods)
      shape.lod_samples.push_back(geometry::surface_samples(level.mesh, spacing));

    shape.level_set = std::make_shared<vdb::LevelSet>(shape.mesh, shape.radius / params.screen_voxels_per_radius);
    shape.rest_surface = std::make_shared<const RestSurface>(shape.mesh);

    const int shape_index = int(problem->shapes.size());
    problem->shapes.push_back(std::move(shape));
    for (int k = 0; k < input.count; ++k) problem->candidates.push_back(shape_index);
  }
  if (problem->shapes.empty()) {
    std::string all;
    for (const Misfit& m : problem->misfits) {
      char scale[64];
      std::snprintf(scale, sizeof scale, " (it could fit only scaled below %.3g)", m.max_scale);
      all += (all.empty() ? "" : "; ") + m.source + ": " + m.reason + scale;
    }
    return make_error(ErrorKind::kInvalidArgument, "no object can fit the container " + problem->container_source +
                                                       " at full size: " + all);
  }
  // Every item's centroid, the translation of its build item, is inside the container's box.
  const geometry::Box3& box = problem->container_box;
  double max_radius = 0.0;
  for (const Shape& shape : problem->shapes) max_radius = std::max(max_radius, shape.radius);
  problem->written_margin = kWrittenShiftsApart * geometry::written_build_shift(
                                                      max_radius, std::max(box.lo.cwiseAbs().maxCoeff(), box.hi.cwiseAbs().maxCoeff()));
  problem->clearance = params.clearance + problem->written_margin;
  problem->wall_clearance = (params.wall_clearance >= 0.0 ? params.wall_clearance : params.clearance) +
                            problem->written_margin;
  // The container's field resolves the smallest object at full size, within
  // a voxel budget for large containers (the band over its area).
  double min_radius = std::numeric_limits<double>::infinity();
  for (const Shape& shape : problem->shapes) min_radius = std::min(min_radius, shape.radius);
  const double area = geometry::surface_area(problem->container);
  const double voxel = std::max(min_radius / (kContainerVoxelShare * params.screen_voxels_per_radius), std::sqrt(2.0 * vdb::kHalfWidth * area / kContainerVoxelBudget));
  problem->container_level_set = std::make_unique<vdb::LevelSet>(problem->container, voxel);
  return problem;
}

}  // namespace ipack::engine
