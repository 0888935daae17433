#include "engine/validate_build.h"

#include "engine/validate.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

using namespace ipack;
using namespace ipack::engine;
using ipack::test::has_violation;
using geometry::Build3mf;
using geometry::Build3mfItem;
using geometry::Mat3;
using geometry::Mesh;
using geometry::Vec3;

namespace {

Mesh moved(Mesh m, const Vec3& t) {
  for (Vec3& v : m.vertices) v += t;
  return m;
}

Build3mfItem placed(int object, const Vec3& t, const Mat3& linear = Mat3::Identity()) {
  Build3mfItem item;
  item.object = object;
  item.linear = linear;
  item.translation = t;
  return item;
}

/// The box [0,4]^3 as a container file in `dir`.
std::string write_container(const test::TempDir& dir) {
  const std::string path = dir.file("box.off");
  REQUIRE(geometry::write_mesh(path, geometry::make_box(Vec3::Zero(), Vec3::Constant(4.0))).ok());
  return path;
}

}  // namespace

TEST_CASE("validate_3mf_file: pack's form (world coordinates, identity items), disjoint and overlapping",
          "[validate_build]") {
  const test::TempDir dir("validate_3mf_world");
  const std::string box = write_container(dir);
  const Mesh cube = geometry::make_cube(1.0);
  const std::string disjoint = dir.file("disjoint.3mf"), overlapping = dir.file("overlapping.3mf");
  REQUIRE(geometry::write_3mf(disjoint, {moved(cube, Vec3(1, 1, 1)), moved(cube, Vec3(3, 1, 1))}).ok());
  REQUIRE(geometry::write_3mf(overlapping, {moved(cube, Vec3(1, 1, 1)), moved(cube, Vec3(1.5, 1, 1))}).ok());

  Result<BuildValidation> clean = validate_3mf_file(disjoint, box, {});
  INFO((clean ? "" : clean.error().message));
  REQUIRE(clean.ok());
  CHECK(clean->report.certified);
  CHECK(clean->item_objects == std::vector<int>{0, 1});
  CHECK(clean->report.coverage == Approx(2.0 / 64.0));

  Result<BuildValidation> fused = validate_3mf_file(overlapping, box, {});
  REQUIRE(fused.ok());
  CHECK_FALSE(fused->report.certified);
  CHECK(has_violation(fused->report, ViolationKind::kSurfaceIntersection, 0, 1));
}

TEST_CASE("validate_3mf_file: one object placed twice by item transforms", "[validate_build]") {
  const test::TempDir dir("validate_3mf_transforms");
  const std::string box = write_container(dir);
  Mat3 quarter;  // exact in float: a quarter turn about z
  quarter << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  Build3mf build;
  build.objects = {geometry::make_box(Vec3::Zero(), Vec3(1.0, 0.5, 0.5))};
  build.items = {placed(0, Vec3(0.5, 0.5, 1)), placed(0, Vec3(3, 2, 1), quarter)};
  const std::string path = dir.file("two.3mf");
  REQUIRE(geometry::write_3mf_build(path, build).ok());
  Result<BuildValidation> clean = validate_3mf_file(path, box, {});
  INFO((clean ? "" : clean.error().message));
  REQUIRE(clean.ok());
  CHECK(clean->report.certified);
  CHECK(clean->item_objects == std::vector<int>{0, 0});

  // The turned copy spans [t.x - 0.5, t.x] x [t.y, t.y + 1]: at (1.7, 0.6) it reaches into the
  // first one, [0.5, 1.5] x [0.5, 1].
  build.items[1].translation = Vec3(1.7, 0.6, 1);
  REQUIRE(geometry::write_3mf_build(path, build).ok());
  Result<BuildValidation> fused = validate_3mf_file(path, box, {});
  REQUIRE(fused.ok());
  CHECK(has_violation(fused->report, ViolationKind::kSurfaceIntersection, 0, 1));

  // A transform that scales is not a placement of the object as made.
  build.items[1] = placed(0, Vec3(2, 2, 2), 1.5 * Mat3::Identity());
  REQUIRE(geometry::write_3mf_build(path, build).ok());
  Result<BuildValidation> scaled = validate_3mf_file(path, box, {});
  REQUIRE(scaled.ok());
  CHECK(has_violation(scaled->report, ViolationKind::kBadRotation, 1, -1));
}

TEST_CASE("validate_3mf_file: unreadable build, defective object or container are errors", "[validate_build]") {
  const test::TempDir dir("validate_3mf_bad");
  const std::string box = write_container(dir);
  Mesh open = moved(geometry::make_cube(1.0), Vec3::Constant(2.0));
  open.faces.pop_back();
  const std::string path = dir.file("open.3mf");
  REQUIRE(geometry::write_3mf(path, {moved(geometry::make_cube(1.0), Vec3::Constant(1.0)), open}).ok());
  Result<BuildValidation> defective = validate_3mf_file(path, box, {});
  REQUIRE_FALSE(defective.ok());
  CHECK(defective.error().kind == ErrorKind::kOpenBoundary);
  CHECK(defective.error().message.find(path + ": mesh object 1") == 0);

  Result<BuildValidation> no_container = validate_3mf_file(path, dir.file("nope.off"), {});
  REQUIRE_FALSE(no_container.ok());
  CHECK(no_container.error().message.find("nope.off") != std::string::npos);
  Result<BuildValidation> no_build = validate_3mf_file(dir.file("nope.3mf"), box, {});
  REQUIRE_FALSE(no_build.ok());
  CHECK(no_build.error().kind == ErrorKind::kIo);
}

TEST_CASE("validate_layout certifies the layout it is given, without reading the file again", "[validate_build]") {
  const test::TempDir dir("validate_layout_once");
  write_container(dir);
  REQUIRE(geometry::write_mesh(dir.file("cube.off"), geometry::make_cube(1.0)).ok());
  Layout layout;
  layout.container_mesh = "box.off";
  layout.items.push_back({7, "cube.off", {Mat3::Identity(), Vec3(1, 1, 1)}});
  layout.items.push_back({8, "cube.off", {Mat3::Identity(), Vec3(3, 1, 1)}});
  // The layout file on disk says something else (overlapping items, in another order): it must not matter.
  Layout on_disk = layout;
  on_disk.items = {layout.items[1], layout.items[0], layout.items[0]};
  const std::string path = dir.file("layout.json");
  REQUIRE(write_layout(path, on_disk).ok());
  Result<ValidationReport> report = validate_layout(layout, path, {});
  INFO((report ? "" : report.error().message));
  REQUIRE(report.ok());
  CHECK(report->certified);
  CHECK(report->coverage == Approx(2.0 / 64.0));
  Result<ValidationReport> from_file = validate_layout_file(path, {});
  REQUIRE(from_file.ok());
  CHECK(has_violation(*from_file, ViolationKind::kSurfaceIntersection, 1, 2));
}
