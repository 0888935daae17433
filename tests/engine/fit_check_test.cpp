#include "engine/fit_check.h"
#include "engine/problem.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

geometry::Mesh unit_box() { return geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)); }

std::optional<Misfit> misfit_of(const geometry::Mesh& shape, RotationMode mode, double wall_clearance = 0.0) {
  const geometry::Mesh container = unit_box();
  const geometry::PlacedMesh placed = geometry::make_placed_mesh(container, container.vertices);
  const geometry::MeshQuery query(placed);
  const ContainerReach reach = container_reach(container, &query, 1.0);
  const Vec3 c = geometry::volume_centroid(shape);
  double radius = 0.0;
  for (const Vec3& v : shape.vertices) radius = std::max(radius, (v - c).norm());
  return cannot_fit(shape, geometry::signed_volume(shape), radius, mode, reach, wall_clearance);
}

geometry::Mesh scaled(geometry::Mesh mesh, double s) {
  for (Vec3& v : mesh.vertices) v *= s;
  return mesh;
}

}  // namespace

TEST_CASE("a part longer than the container's diameter cannot fit, one that fits diagonally can", "[fit_check]") {
  // 1.6 long fits along the unit box's space diagonal (1.732) when free to turn.
  const geometry::Mesh rod = geometry::make_box(Vec3::Zero(), Vec3(1.6, 0.05, 0.05));
  CHECK_FALSE(misfit_of(rod, RotationMode::kFree));
  // Upright or unturned it is longer than the box's side.
  const std::optional<Misfit> upright = misfit_of(rod, RotationMode::kZ);
  REQUIRE(upright);
  CHECK(upright->reason.find("across in the xy plane") != std::string::npos);
  const std::optional<Misfit> fixed = misfit_of(rod, RotationMode::kNone);
  REQUIRE(fixed);
  CHECK(fixed->reason.find("along x") != std::string::npos);
  CHECK(fixed->max_scale == Approx(1.0 / 1.6));

  const geometry::Mesh long_rod = geometry::make_box(Vec3::Zero(), Vec3(3.0, 0.1, 0.1));
  const std::optional<Misfit> m = misfit_of(long_rod, RotationMode::kFree);
  REQUIRE(m);
  CHECK(m->reason.find("3 long") != std::string::npos);
  CHECK(m->max_scale == Approx(std::sqrt(3.0) / 3.0));
  // The scale it gives fits for certain, and is below the bound.
  REQUIRE(m->fit_scale > 0.0);
  CHECK(m->fit_scale <= m->max_scale);
  CHECK_FALSE(misfit_of(scaled(long_rod, m->fit_scale), RotationMode::kFree));
  CHECK_FALSE(misfit_of(scaled(long_rod, 0.99 * m->max_scale), RotationMode::kFree));
  // The wall's clearance takes room on both sides.
  CHECK(misfit_of(geometry::make_cube(0.95), RotationMode::kNone, 0.05));
  CHECK_FALSE(misfit_of(geometry::make_cube(0.95), RotationMode::kNone, 0.02));
}

TEST_CASE("a part of more volume than the container cannot fit, whatever its shape", "[fit_check]") {
  // A flat plate 1.5 x 1.5 x 0.6: no longer than the diagonal, but 1.35 in volume.
  const std::optional<Misfit> plate = misfit_of(geometry::make_box(Vec3::Zero(), Vec3(1.5, 1.5, 0.6)), RotationMode::kFree);
  REQUIRE(plate);
  CHECK(plate->reason.find("volume 1.35 exceeds the container's 1") != std::string::npos);
  CHECK(plate->max_scale <= std::cbrt(1.0 / 1.35) + 1e-12);
  CHECK_FALSE(misfit_of(geometry::make_sphere(0.45), RotationMode::kFree));
}

TEST_CASE("build_problem leaves misfits out with their count, and fails only when nothing fits", "[fit_check]") {
  const Params params = test::box_scene_params();
  std::vector<ShapeInput> shapes;
  shapes.push_back({"cube.off", geometry::make_cube(0.2), 3});
  shapes.push_back({"rod.off", geometry::make_box(Vec3::Zero(), Vec3(3.0, 0.1, 0.1)), 2});
  auto problem = build_problem("box.off", unit_box(), std::move(shapes), params);
  REQUIRE(problem.ok());
  CHECK((*problem)->shapes.size() == 1);
  CHECK((*problem)->candidates.size() == 3);
  REQUIRE((*problem)->misfits.size() == 1);
  CHECK((*problem)->misfits[0].source == "rod.off");
  CHECK((*problem)->misfits[0].count == 2);
  CHECK((*problem)->requested() == 5);

  std::vector<ShapeInput> none_fit;
  none_fit.push_back({"rod.off", geometry::make_box(Vec3::Zero(), Vec3(3.0, 0.1, 0.1)), 2});
  auto refused = build_problem("box.off", unit_box(), std::move(none_fit), params);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().kind == ErrorKind::kInvalidArgument);
  CHECK(refused.error().message.find("rod.off: it is 3 long") != std::string::npos);
  CHECK(refused.error().message.find("scaled below 0.577") != std::string::npos);
}
