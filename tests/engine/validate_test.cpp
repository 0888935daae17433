#include "engine/validate.h"
#include "geometry/mesh_io.h"
#include "geometry/random.h"
#include "geometry/shapes.h"
#include "support/arena_workers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Mesh;
using geometry::Vec3;

namespace {

ValidateItem item(const Mesh& m, const Vec3& t, const Mat3& r = Mat3::Identity()) {
  return ValidateItem{&m, geometry::RigidTransform{r, t}, 0.0};
}

Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

Mat3 random_rotation(geometry::Rng& rng) {
  auto g = [&] { return geometry::standard_normal(rng); };
  Eigen::Quaterniond q(g(), g(), g(), g());
  return q.normalized().toRotationMatrix();
}

bool has(const ValidationReport& r, ViolationKind kind, int a, int b) {
  for (const Violation& v : r.violations)
    if (v.kind == kind && v.item_a == a && v.item_b == b) return true;
  return false;
}

const Mesh& big_box() {
  static const Mesh m = geometry::make_box(Vec3(-5, -5, -5), Vec3(5, 5, 5));
  return m;
}

}  // namespace

TEST_CASE("validate: unit cubes 1e-9 apart certified, 1e-9 overlap not", "[validate]") {
  const Mesh cube = geometry::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const ValidationReport gap = validate_items(big_box(), {item(cube, Vec3::Zero()), item(cube, Vec3(1 + 1e-9, 0, 0))}, {});
  CHECK(gap.certified);
  CHECK(gap.violations.empty());
  CHECK(gap.min_clearance == Approx(1e-9).margin(1e-12));
  CHECK(gap.coverage == Approx(2.0 / 1000.0));
  const ValidationReport overlap =
      validate_items(big_box(), {item(cube, Vec3::Zero()), item(cube, Vec3(1 - 1e-9, 0, 0))}, {});
  CHECK_FALSE(overlap.certified);
  REQUIRE(overlap.violations.size() == 1);
  CHECK(has(overlap, ViolationKind::kSurfaceIntersection, 0, 1));
}

TEST_CASE("validate: sphere nested in a big cube item is an overlap", "[validate]") {
  const Mesh big = geometry::make_cube(4.0);
  const Mesh ball = geometry::make_sphere(0.5);
  for (int order = 0; order < 2; ++order) {
    std::vector<ValidateItem> items = {item(big, Vec3::Zero()), item(ball, Vec3(0.4, -0.3, 0.2))};
    if (order) std::swap(items[0], items[1]);
    const ValidationReport r = validate_items(big_box(), items, {});
    CHECK_FALSE(r.certified);
    REQUIRE(r.violations.size() == 1);
    CHECK(has(r, ViolationKind::kNested, 0, 1));
    CHECK(r.violations[0].penetration > 0.5);  // the ball's vertices are ≥ 1 deep
  }
}

TEST_CASE("validate: container crossing by 1e-6 and item entirely outside", "[validate]") {
  const Mesh container = geometry::make_box(Vec3(0, 0, 0), Vec3(10, 10, 10));
  const Mesh cube = geometry::make_cube(1.0);
  const ValidationReport poke = validate_items(
      container, {item(cube, Vec3(5, 5, 5)), item(cube, Vec3(10 - 0.5 + 1e-6, 5, 5), rot_z(0.0))}, {});
  CHECK_FALSE(poke.certified);
  REQUIRE(poke.violations.size() == 1);
  CHECK(has(poke, ViolationKind::kContainerCrossing, 1, -1));
  CHECK(poke.violations[0].penetration == Approx(1e-6).margin(1e-9));

  const ValidationReport inside = validate_items(container, {item(cube, Vec3(10 - 0.5 - 1e-6, 5, 5))}, {});
  CHECK(inside.certified);

  const ValidationReport away = validate_items(container, {item(cube, Vec3(5, 5, 5)), item(cube, Vec3(20, 5, 5))}, {});
  CHECK_FALSE(away.certified);
  REQUIRE(away.violations.size() == 1);
  CHECK(has(away, ViolationKind::kOutsideContainer, 1, -1));
  CHECK(away.violations[0].penetration == Approx(10.5));  // farthest vertex 20.5, wall at 10

  // Container nested inside a big item: no crossing, yet not inside.
  const Mesh huge = geometry::make_cube(40.0);
  const ValidationReport swallowed = validate_items(container, {item(huge, Vec3(5, 5, 5))}, {});
  CHECK(has(swallowed, ViolationKind::kOutsideContainer, 0, -1));
}

TEST_CASE("validate: 45-degree cube edge 1e-4 into a neighbour, and 1e-4 away", "[validate]") {
  const Mesh cube = geometry::make_cube(1.0);
  const Mesh slab = geometry::make_box(Vec3(0, -1, -1), Vec3(1, 1, 1));
  const double edge_x = (rot_z(M_PI / 4) * Vec3(0.5, -0.5, 0.5)).x();
  const ValidationReport in =
      validate_items(big_box(), {item(cube, Vec3::Zero(), rot_z(M_PI / 4)), item(slab, Vec3(edge_x - 1e-4, 0, 0))}, {});
  CHECK_FALSE(in.certified);
  REQUIRE(in.violations.size() == 1);
  CHECK(has(in, ViolationKind::kSurfaceIntersection, 0, 1));
  CHECK(in.violations[0].penetration == Approx(1e-4).epsilon(1e-6));
  const ValidationReport out =
      validate_items(big_box(), {item(cube, Vec3::Zero(), rot_z(M_PI / 4)), item(slab, Vec3(edge_x + 1e-4, 0, 0))}, {});
  CHECK(out.certified);
  CHECK(out.min_clearance == Approx(1e-4).epsilon(1e-6));
}

TEST_CASE("validate: clean grid of 64 randomly rotated cubes and spheres", "[validate]") {
  const Mesh cube = geometry::make_cube(0.5);
  const Mesh ball = geometry::make_sphere(0.45, 16, 8);
  const Mesh container = geometry::make_box(Vec3(-1, -1, -1), Vec3(4, 4, 4));
  geometry::Rng rng(7);
  std::vector<ValidateItem> items;
  for (int i = 0; i < 64; ++i)
    items.push_back(item(i % 2 ? cube : ball, Vec3(i % 4, (i / 4) % 4, i / 16), random_rotation(rng)));
  const ValidationReport r = validate_items(container, items, {});
  CHECK(r.certified);
  CHECK(r.violations.empty());
  // Sphere to sphere is at least 1 - 0.9, cube corners reach 0.433.
  ValidateOptions loose;
  loose.clearance = 0.09;
  CHECK(validate_items(container, items, loose).certified);
  ValidateOptions tight;
  tight.clearance = 0.3;
  tight.threads = 1;
  const ValidationReport t = validate_items(container, items, tight);
  CHECK_FALSE(t.certified);
  CHECK(t.min_clearance >= 0.1 - 1e-9);
  CHECK(t.min_clearance < 0.3);
  for (const Violation& v : t.violations) CHECK(v.kind == ViolationKind::kClearance);
  // One planted overlap among the 64 is found, and only it.
  items[21].pose.translation = items[20].pose.translation + Vec3(0.6, 0, 0);
  const ValidationReport bad = validate_items(container, items, {});
  CHECK_FALSE(bad.certified);
  REQUIRE(bad.violations.size() == 1);
  CHECK(has(bad, ViolationKind::kSurfaceIntersection, 20, 21));
}

TEST_CASE("validate: item in the hole of a torus container", "[validate]") {
  const Mesh torus = geometry::make_torus(2.0, 1.0);
  const Mesh cube = geometry::make_cube(0.5);
  const ValidationReport in_tube = validate_items(torus, {item(cube, Vec3(2, 0, 0)), item(cube, Vec3(-2, 0, 0))}, {});
  CHECK(in_tube.certified);
  const ValidationReport in_hole = validate_items(torus, {item(cube, Vec3(2, 0, 0)), item(cube, Vec3::Zero())}, {});
  CHECK_FALSE(in_hole.certified);
  REQUIRE(in_hole.violations.size() == 1);
  CHECK(has(in_hole, ViolationKind::kOutsideContainer, 1, -1));
}

TEST_CASE("validate: clearance between items and to the wall", "[validate]") {
  const Mesh cube = geometry::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const std::vector<ValidateItem> items = {item(cube, Vec3::Zero()), item(cube, Vec3(1.01, 0, 0))};
  ValidateOptions wide;
  wide.clearance = 0.02;
  const ValidationReport fail = validate_items(big_box(), items, wide);
  CHECK_FALSE(fail.certified);
  REQUIRE(fail.violations.size() == 1);
  CHECK(has(fail, ViolationKind::kClearance, 0, 1));
  CHECK(fail.violations[0].penetration == Approx(0.01).epsilon(1e-6));
  CHECK(fail.min_clearance == Approx(0.01).epsilon(1e-6));
  ValidateOptions narrow;
  narrow.clearance = 0.005;
  CHECK(validate_items(big_box(), items, narrow).certified);

  const ValidationReport wall = validate_items(big_box(), {item(cube, Vec3(4 - 0.01, 0, 0))}, wide);
  CHECK(has(wall, ViolationKind::kClearance, 0, -1));
  CHECK(validate_items(big_box(), {item(cube, Vec3(4 - 0.01, 0, 0))}, narrow).certified);
}

TEST_CASE("validate: improper rotations are flagged", "[validate]") {
  const Mesh cube = geometry::make_cube(1.0);
  Mat3 mirror = Mat3::Identity();
  mirror(2, 2) = -1.0;
  const ValidationReport m = validate_items(big_box(), {item(cube, Vec3::Zero(), mirror)}, {});
  CHECK_FALSE(m.certified);
  CHECK(has(m, ViolationKind::kBadRotation, 0, -1));
  const Mat3 stretched = 1.001 * rot_z(0.3);
  CHECK(has(validate_items(big_box(), {item(cube, Vec3::Zero(), stretched)}, {}), ViolationKind::kBadRotation, 0, -1));
  Mat3 sheared = rot_z(0.3);
  sheared(0, 1) += 1e-6;
  CHECK(has(validate_items(big_box(), {item(cube, Vec3::Zero(), sheared)}, {}), ViolationKind::kBadRotation, 0, -1));
  CHECK(validate_items(big_box(), {item(cube, Vec3::Zero(), rot_z(0.3))}, {}).certified);
}

TEST_CASE("validate_layout_file: meshes loaded once, bad input is an error", "[validate]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ipack_validate_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  REQUIRE(geometry::write_mesh((dir / "meshes" / "box.off").string(), geometry::make_box(Vec3(0, 0, 0), Vec3(4, 4, 4))).ok());
  REQUIRE(geometry::write_mesh((dir / "meshes" / "cube.off").string(), geometry::make_cube(1.0)).ok());
  Layout layout;
  layout.container_mesh = "meshes/box.off";
  for (int i = 0; i < 8; ++i)
    layout.items.push_back({i, "meshes/cube.off", {rot_z(0.1 * i), Vec3(1 + 2 * (i % 2), 1 + 2 * ((i / 2) % 2), 1 + 2 * (i / 4))}});
  const std::string path = (dir / "layout.json").string();
  REQUIRE(write_layout(path, layout).ok());
  auto ok = validate_layout_file(path, {});
  REQUIRE(ok.ok());
  CHECK(ok->certified);
  CHECK(ok->coverage == Approx(8.0 / 64.0));

  layout.items[3].pose.translation = layout.items[2].pose.translation + Vec3(0.5, 0, 0);
  REQUIRE(write_layout(path, layout).ok());
  auto bad = validate_layout_file(path, {});
  REQUIRE(bad.ok());
  CHECK(has(*bad, ViolationKind::kSurfaceIntersection, 2, 3));

  layout.items[5].mesh = "meshes/missing.off";
  REQUIRE(write_layout(path, layout).ok());
  auto missing = validate_layout_file(path, {});
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind == ErrorKind::kIo);
  CHECK(missing.error().message.find("missing.off") != std::string::npos);
  CHECK(missing.error().message.find("items[5].mesh") != std::string::npos);

  // An open box (one face removed) is a defective mesh.
  Mesh open = geometry::make_cube(1.0);
  open.faces.pop_back();
  REQUIRE(geometry::write_mesh((dir / "meshes" / "open.off").string(), open).ok());
  layout.items[5].mesh = "meshes/open.off";
  REQUIRE(write_layout(path, layout).ok());
  auto defective = validate_layout_file(path, {});
  REQUIRE_FALSE(defective.ok());
  CHECK(defective.error().kind == ErrorKind::kOpenBoundary);
  CHECK(defective.error().message.find("open.off") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("validate_layout_file: --threads bounds the mesh checks while loading too", "[validate]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ipack_validate_threads_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Fine spheres: CGAL's self-intersection test of each has enough pairs to run in parallel.
  REQUIRE(geometry::write_mesh((dir / "box.off").string(), geometry::make_box(Vec3(0, 0, 0), Vec3(4, 4, 4))).ok());
  REQUIRE(geometry::write_mesh((dir / "ball.off").string(), geometry::make_sphere(0.4, 96, 48)).ok());
  Layout layout;
  layout.container_mesh = "box.off";
  for (int i = 0; i < 4; ++i) layout.items.push_back({i, "ball.off", {Mat3::Identity(), Vec3(1 + 2 * (i % 2), 1 + 2 * (i / 2), 2)}});
  const std::string path = (dir / "layout.json").string();
  REQUIRE(write_layout(path, layout).ok());
  if (std::thread::hardware_concurrency() > 1) {  // the control: unbounded, workers join in
    // (On a loaded machine the calling thread may finish a loop before a
    // sleeping worker wakes: a few tries.)
    test::DefaultArenaWorkers workers;
    for (int k = 0; k < 5 && workers.entries() == 0; ++k) REQUIRE(validate_layout_file(path, {}).ok());
    CHECK(workers.entries() > 0);
  }
  ValidateOptions one;
  one.threads = 1;
  test::DefaultArenaWorkers workers;
  auto report = validate_layout_file(path, one);
  REQUIRE(report.ok());
  CHECK(report->certified);
  CHECK(workers.entries() == 0);
  fs::remove_all(dir);
}
