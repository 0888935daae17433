#include "engine/validate.h"
#include "geometry/mesh_io.h"
#include "geometry/random.h"
#include "geometry/shapes.h"
#include "support/exact_check.h"
#include "support/arena_workers.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

using namespace ipack;
using namespace ipack::engine;
using ipack::test::has_violation;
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

// 64 randomly turned cubes and balls (alternating) on the unit grid 4 x 4 x 4 (seed 7).
std::vector<ValidateItem> grid_items(const Mesh& cube, const Mesh& ball) {
  geometry::Rng rng(7);
  std::vector<ValidateItem> items;
  for (int i = 0; i < 64; ++i)
    items.push_back(item(i % 2 ? cube : ball, Vec3(i % 4, (i / 4) % 4, i / 16), random_rotation(rng)));
  return items;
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
  CHECK(has_violation(overlap, ViolationKind::kSurfaceIntersection, 0, 1));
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
    CHECK(has_violation(r, ViolationKind::kNested, 0, 1));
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
  CHECK(has_violation(poke, ViolationKind::kContainerCrossing, 1, -1));
  CHECK(poke.violations[0].penetration == Approx(1e-6).margin(1e-9));

  const ValidationReport inside = validate_items(container, {item(cube, Vec3(10 - 0.5 - 1e-6, 5, 5))}, {});
  CHECK(inside.certified);

  const ValidationReport away = validate_items(container, {item(cube, Vec3(5, 5, 5)), item(cube, Vec3(20, 5, 5))}, {});
  CHECK_FALSE(away.certified);
  REQUIRE(away.violations.size() == 1);
  CHECK(has_violation(away, ViolationKind::kOutsideContainer, 1, -1));
  CHECK(away.violations[0].penetration == Approx(10.5));  // farthest vertex 20.5, wall at 10

  // Container nested inside a big item: no crossing, yet not inside.
  const Mesh huge = geometry::make_cube(40.0);
  const ValidationReport swallowed = validate_items(container, {item(huge, Vec3(5, 5, 5))}, {});
  CHECK(has_violation(swallowed, ViolationKind::kOutsideContainer, 0, -1));
}

TEST_CASE("validate: 45-degree cube edge 1e-4 into a neighbour, and 1e-4 away", "[validate]") {
  const Mesh cube = geometry::make_cube(1.0);
  const Mesh slab = geometry::make_box(Vec3(0, -1, -1), Vec3(1, 1, 1));
  const double edge_x = (rot_z(M_PI / 4) * Vec3(0.5, -0.5, 0.5)).x();
  const ValidationReport in =
      validate_items(big_box(), {item(cube, Vec3::Zero(), rot_z(M_PI / 4)), item(slab, Vec3(edge_x - 1e-4, 0, 0))}, {});
  CHECK_FALSE(in.certified);
  REQUIRE(in.violations.size() == 1);
  CHECK(has_violation(in, ViolationKind::kSurfaceIntersection, 0, 1));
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
  std::vector<ValidateItem> items = grid_items(cube, ball);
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
  CHECK(has_violation(bad, ViolationKind::kSurfaceIntersection, 20, 21));
}

TEST_CASE("validate: item in the hole of a torus container", "[validate]") {
  const Mesh torus = geometry::make_torus(2.0, 1.0);
  const Mesh cube = geometry::make_cube(0.5);
  const ValidationReport in_tube = validate_items(torus, {item(cube, Vec3(2, 0, 0)), item(cube, Vec3(-2, 0, 0))}, {});
  CHECK(in_tube.certified);
  const ValidationReport in_hole = validate_items(torus, {item(cube, Vec3(2, 0, 0)), item(cube, Vec3::Zero())}, {});
  CHECK_FALSE(in_hole.certified);
  REQUIRE(in_hole.violations.size() == 1);
  CHECK(has_violation(in_hole, ViolationKind::kOutsideContainer, 1, -1));
}

TEST_CASE("validate: clearance between items and to the wall", "[validate]") {
  const Mesh cube = geometry::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const std::vector<ValidateItem> items = {item(cube, Vec3::Zero()), item(cube, Vec3(1.01, 0, 0))};
  ValidateOptions wide;
  wide.clearance = 0.02;
  const ValidationReport fail = validate_items(big_box(), items, wide);
  CHECK_FALSE(fail.certified);
  REQUIRE(fail.violations.size() == 1);
  CHECK(has_violation(fail, ViolationKind::kClearance, 0, 1));
  CHECK(fail.violations[0].penetration == Approx(0.01).epsilon(1e-6));
  CHECK(fail.min_clearance == Approx(0.01).epsilon(1e-6));
  ValidateOptions narrow;
  narrow.clearance = 0.005;
  CHECK(validate_items(big_box(), items, narrow).certified);

  const ValidationReport wall = validate_items(big_box(), {item(cube, Vec3(4 - 0.01, 0, 0))}, wide);
  CHECK(has_violation(wall, ViolationKind::kClearance, 0, -1));
  CHECK(validate_items(big_box(), {item(cube, Vec3(4 - 0.01, 0, 0))}, narrow).certified);
}

TEST_CASE("validate: improper rotations are flagged", "[validate]") {
  const Mesh cube = geometry::make_cube(1.0);
  Mat3 mirror = Mat3::Identity();
  mirror(2, 2) = -1.0;
  const ValidationReport m = validate_items(big_box(), {item(cube, Vec3::Zero(), mirror)}, {});
  CHECK_FALSE(m.certified);
  CHECK(has_violation(m, ViolationKind::kBadRotation, 0, -1));
  const Mat3 stretched = 1.001 * rot_z(0.3);
  CHECK(has_violation(validate_items(big_box(), {item(cube, Vec3::Zero(), stretched)}, {}), ViolationKind::kBadRotation, 0, -1));
  Mat3 sheared = rot_z(0.3);
  sheared(0, 1) += 1e-6;
  CHECK(has_violation(validate_items(big_box(), {item(cube, Vec3::Zero(), sheared)}, {}), ViolationKind::kBadRotation, 0, -1));
  CHECK(validate_items(big_box(), {item(cube, Vec3::Zero(), rot_z(0.3))}, {}).certified);
}

// Eight items share one mesh file. (Whether it is read once is not observable
// here; the test checks what the certificate and the errors say.)
TEST_CASE("validate_layout_file: items sharing a mesh file, an overlap, a missing and an open mesh", "[validate]") {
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
  CHECK(has_violation(*bad, ViolationKind::kSurfaceIntersection, 2, 3));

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

namespace {

// `a` and `b` merged into one mesh with two components (faces of `b` reversed when `flip_b`).
Mesh two_shells(const Mesh& a, Mesh b, bool flip_b) {
  if (flip_b) geometry::flip_orientation(b);
  return geometry::merge_meshes({a, b});
}

test::ExactVerdict exact_check_of(const Mesh& container, const std::vector<ValidateItem>& items) {
  std::vector<test::ExactItem> exact;
  for (const ValidateItem& it : items) exact.push_back({it.mesh, it.pose});
  return test::exact_check(container, exact);
}

}  // namespace

TEST_CASE("validate agrees with a brute-force exact check on ground-truth scenes", "[validate]") {
  const Mesh unit = geometry::make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Mesh cube = geometry::make_cube(1.0);
  const Mesh small = geometry::make_cube(0.5);
  const Mesh slab = geometry::make_box(Vec3(0, -1, -1), Vec3(1, 1, 1));
  const Mesh ball = geometry::make_sphere(0.5);
  const Mesh speck = geometry::make_cube(0.2);
  const Mesh big = geometry::make_cube(4.0);
  const Mesh huge = geometry::make_cube(40.0);
  const Mesh box10 = geometry::make_box(Vec3(0, 0, 0), Vec3(10, 10, 10));
  const Mesh torus = geometry::make_torus(2.0, 1.0);
  const Mat3 turn = rot_z(M_PI / 4);
  const double edge_x = (turn * Vec3(0.5, -0.5, 0.5)).x();
  struct Scene {
    const char* name;
    const Mesh* container;
    std::vector<ValidateItem> items;
    bool clean;
  };
  const std::vector<Scene> scenes = {
      {"cubes 1e-9 apart", &big_box(), {item(unit, Vec3::Zero()), item(unit, Vec3(1 + 1e-9, 0, 0))}, true},
      {"cubes 1e-9 into each other", &big_box(), {item(unit, Vec3::Zero()), item(unit, Vec3(1 - 1e-9, 0, 0))}, false},
      {"cubes sharing a face", &big_box(), {item(unit, Vec3::Zero()), item(unit, Vec3(1, 0, 0))}, false},
      {"cubes sharing a corner", &big_box(), {item(unit, Vec3::Zero()), item(unit, Vec3(1, 1, 1))}, false},
      {"ball nested in a cube", &big_box(), {item(big, Vec3::Zero()), item(ball, Vec3(0.4, -0.3, 0.2))}, false},
      {"cube nested in a ball", &big_box(), {item(ball, Vec3::Zero()), item(speck, Vec3(0.1, 0, 0))}, false},
      {"cube 1e-6 through the wall", &box10, {item(cube, Vec3(10 - 0.5 + 1e-6, 5, 5))}, false},
      {"cube 1e-6 inside the wall", &box10, {item(cube, Vec3(10 - 0.5 - 1e-6, 5, 5))}, true},
      {"cube touching the wall", &box10, {item(cube, Vec3(10 - 0.5, 5, 5))}, false},
      {"cube outside the container", &box10, {item(cube, Vec3(20, 5, 5))}, false},
      {"container inside an item", &box10, {item(huge, Vec3(5, 5, 5))}, false},
      {"45-degree edge 1e-4 into a slab", &big_box(), {item(cube, Vec3::Zero(), turn), item(slab, Vec3(edge_x - 1e-4, 0, 0))}, false},
      {"45-degree edge 1e-4 from a slab", &big_box(), {item(cube, Vec3::Zero(), turn), item(slab, Vec3(edge_x + 1e-4, 0, 0))}, true},
      {"cube in the tube of a torus", &torus, {item(small, Vec3(2, 0, 0)), item(small, Vec3(-2, 0, 0))}, true},
      {"cube in the hole of a torus", &torus, {item(small, Vec3(2, 0, 0)), item(small, Vec3::Zero())}, false},
  };
  for (const Scene& s : scenes) {
    INFO(s.name);
    const test::ExactVerdict exact = exact_check_of(*s.container, s.items);
    INFO((exact.defects.empty() ? std::string("no defect") : exact.defects.front()));
    CHECK(exact.clean() == s.clean);
    CHECK(validate_items(*s.container, s.items, {}).certified == s.clean);
  }

  // Random close pairs of a turned cube and a ball, on both sides of contact.
  geometry::Rng pair_rng(11);
  // Centres 0.85 to 1.3 apart: the cube's surface is 0.5 to 0.87 from its centre.
  auto distance = [](geometry::Rng& rng) { return geometry::uniform(rng, 0.85, 1.3); };
  const Mesh pair_ball = geometry::make_sphere(0.4, 16, 8);
  int clean = 0, defective = 0;
  for (int k = 0; k < 100; ++k) {
    const Mat3 r = random_rotation(pair_rng);
    const Vec3 dir = random_rotation(pair_rng).col(0);
    const std::vector<ValidateItem> pair = {item(cube, Vec3::Zero(), r), item(pair_ball, distance(pair_rng) * dir)};
    const bool exact_clean = exact_check_of(big_box(), pair).clean();
    CHECK(exact_clean == validate_items(big_box(), pair, {}).certified);
    (exact_clean ? clean : defective)++;
  }
  CHECK(clean > 10);
  CHECK(defective > 10);

  // 64 randomly turned cubes and spheres on a grid, then one planted overlap.
  const Mesh grid_cube = geometry::make_cube(0.5);
  const Mesh grid_ball = geometry::make_sphere(0.45, 16, 8);
  const Mesh grid_box = geometry::make_box(Vec3(-1, -1, -1), Vec3(4, 4, 4));
  std::vector<ValidateItem> items = grid_items(grid_cube, grid_ball);
  CHECK(exact_check_of(grid_box, items).clean());
  CHECK(validate_items(grid_box, items, {}).certified);
  items[21].pose.translation = items[20].pose.translation + Vec3(0.6, 0, 0);
  const test::ExactVerdict planted = exact_check_of(grid_box, items);
  // Only the planted pair is found (a crossing, and maybe a vertex of one inside the other).
  REQUIRE_FALSE(planted.clean());
  for (const std::string& d : planted.defects) {
    INFO(d);
    CHECK(d.find("20") != std::string::npos);
    CHECK(d.find("21") != std::string::npos);
  }
  CHECK_FALSE(validate_items(grid_box, items, {}).certified);
}

// The multi-shell and multi-part cases of issue 10 §1: validate_items and the
// brute-force check agree with the ground truth.
TEST_CASE("validate agrees with the brute-force check on obstacle shells and multi-part items", "[validate]") {
  const Mesh room = two_shells(geometry::make_box(Vec3(0, 0, 0), Vec3(4, 4, 4)),
                               geometry::make_box(Vec3(1.5, 1.5, 1.5), Vec3(2.5, 2.5, 2.5)), true);
  const Mesh wrap = geometry::make_cube(2.0), tiny = geometry::make_cube(0.2), side = geometry::make_cube(0.8);
  const Mesh pair = two_shells(geometry::make_cube(0.5), geometry::make_box(Vec3(9, 0, 0), Vec3(9.5, 0.5, 0.5)), false);
  const Mesh hollow = two_shells(geometry::make_cube(1.2), geometry::make_cube(0.8), true);
  const Mesh ball = geometry::make_sphere(0.3, 12, 6);
  struct Case {
    const char* name;
    std::vector<ValidateItem> items;
    bool clean;
  };
  const std::vector<Case> cases = {
      {"wraps the obstacle", {item(wrap, Vec3(2, 2, 2))}, false},
      {"inside the obstacle", {item(tiny, Vec3(2, 2, 2))}, false},
      {"beside the obstacle", {item(side, Vec3(0.7, 2, 2)), item(side, Vec3(3.3, 2, 2))}, true},
      {"second part wholly outside", {item(pair, Vec3(0.7, 2, 2))}, false},
      {"ball in the cavity of a hollow item", {item(hollow, Vec3(0.7, 0.7, 0.7)), item(ball, Vec3(0.7, 0.7, 0.7))}, true},
      {"ball in the hollow item's wall", {item(hollow, Vec3(0.7, 0.7, 0.7)), item(ball, Vec3(0.7, 0.7, 1.2))}, false},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    CHECK(exact_check_of(room, c.items).clean() == c.clean);
    CHECK(validate_items(room, c.items, {}).certified == c.clean);
  }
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
  // The bounded run first: a worker of the control's loops that wakes late
  // (a loaded machine) would otherwise enter while the bounded run is watched.
  {
    ValidateOptions one;
    one.threads = 1;
    test::DefaultArenaWorkers workers;
    auto report = validate_layout_file(path, one);
    REQUIRE(report.ok());
    CHECK(report->certified);
    CHECK(workers.entries() == 0);
  }
  if (std::thread::hardware_concurrency() > 1) {  // the control: unbounded, workers join in
    // (On a loaded machine the calling thread may finish a loop before a
    // sleeping worker wakes: a few tries.)
    test::DefaultArenaWorkers workers;
    for (int k = 0; k < 5 && workers.entries() == 0; ++k) REQUIRE(validate_layout_file(path, {}).ok());
    CHECK(workers.entries() > 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("validate: an incremental check tests the flagged items' pairs and walls only", "[validate]") {
  // Items 0 and 1 overlap; item 2 pokes through the wall; item 3 is clean, 2.5 from 1.
  const Mesh container = geometry::make_box(Vec3(-5, -5, -5), Vec3(5, 5, 5));
  const Mesh cube = geometry::make_cube(1.0);
  const std::vector<ValidateItem> items = {item(cube, Vec3::Zero()), item(cube, Vec3(0.5, 0, 0)),
                                           item(cube, Vec3(4.75, 0, 0)), item(cube, Vec3(-3, 0, 0))};
  const ValidationReport all = validate_items(container, items, {});
  CHECK(all.violations.size() == 2);

  ValidateOptions options;
  options.tested = {0, 0, 0, 1};  // only item 3 changed since a certificate: nothing it touches is wrong
  const ValidationReport only_clean = validate_items(container, items, options);
  CHECK(only_clean.certified);
  options.tested = {0, 1, 0, 0};  // item 1 against everything: its pair with 0, not 2's wall
  const ValidationReport one = validate_items(container, items, options);
  REQUIRE(one.violations.size() == 1);
  CHECK(has_violation(one, ViolationKind::kSurfaceIntersection, 0, 1));
  options.tested = {0, 0, 1, 0};
  const ValidationReport wall = validate_items(container, items, options);
  REQUIRE(wall.violations.size() == 1);
  CHECK(has_violation(wall, ViolationKind::kContainerCrossing, 2, -1));
  options.tested = {1, 1, 1, 1};  // every item flagged: the full check
  CHECK(validate_items(container, items, options).violations.size() == 2);
}
