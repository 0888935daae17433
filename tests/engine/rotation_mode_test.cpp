// Orientation control: objects of a z-only shape turn about the z axis only,
// objects of a none shape keep their mesh's orientation, through every stage
// of pack (start rotations, growth's θ, guard back-off, relaxation turns,
// suitability trials, hole filling turns), exactly.

#include "engine/layout_io.h"
#include "engine/pack.h"
#include "engine/rotation_mode.h"
#include "engine/validate.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

namespace {

Params busy_params() {
  // Short, but every stage runs: growth, regrow, enlargement, replacement,
  // relaxation, compaction and hole filling.
  Params params;
  params.lod.edge_ratios = {};
  params.growth.iterations_per_barrier = 2;
  params.growth.regrow_rounds = 2;
  params.replace.trials = 2;
  params.relax.attempts = 2;
  params.relax.max_evaluations = 300;
  params.fill.max_rounds = 2;
  params.seed = 5;
  return params;
}

}  // namespace

TEST_CASE("restrict_rotation and random_turn give rotations of their mode, exactly", "[rotation_mode]") {
  geometry::Rng rng(3);
  const Mat3 tilted = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Mat3 z = restrict_rotation(tilted, RotationMode::kZ);
  CHECK(z.row(2) == Vec3::UnitZ().transpose());
  CHECK(z.col(2) == Vec3::UnitZ());
  CHECK(restrict_rotation(tilted, RotationMode::kNone) == Mat3::Identity());
  CHECK(restrict_rotation(tilted, RotationMode::kFree) == tilted);
  const Mat3 quarter = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  CHECK((restrict_rotation(quarter, RotationMode::kZ) - quarter).cwiseAbs().maxCoeff() < 1e-15);
  for (int k = 0; k < 20; ++k) {
    const Mat3 r = random_turn(RotationMode::kZ, rng, M_PI);
    CHECK(rotation_mode_defect(r, RotationMode::kZ) == 0.0);
    CHECK(std::abs(r.determinant() - 1.0) < 1e-15);
  }
  CHECK(random_turn(RotationMode::kNone, rng, M_PI) == Mat3::Identity());
  CHECK(rotation_mode_defect(tilted, RotationMode::kZ) > 0.1);
  CHECK(rotation_mode_of("z") == RotationMode::kZ);
  CHECK_FALSE(rotation_mode_of("xy").has_value());
}

TEST_CASE("pack keeps z-only parts turning about z and none parts unturned, through every stage", "[rotation_mode]") {
  const RotationMode mode = GENERATE(RotationMode::kZ, RotationMode::kNone);
  const Params params = busy_params();
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                               {{"l.off", geometry::make_l_piece(0.3, 0), 14, mode},
                                {"tet.off", geometry::make_tetrahedron(0.3), 10, mode},
                                {"cube.off", geometry::make_cube(0.2), 10, mode}},
                               params);
  REQUIRE(problem.ok());
  Observer observer;
  const PackResult result = pack(**problem, params, observer);
  INFO(rotation_mode_name(mode) << ": " << result.state.objects.size() << " placed");
  REQUIRE(result.certificate.certified);
  CHECK(result.state.objects.size() >= 8);
  // The dropped ones too: every object the stages produced.
  for (const State* s : {&result.state, &result.grown})
    for (const ObjectState& o : s->objects) {
      const Mat3& r = o.pose.rotation;
      if (mode == RotationMode::kZ) {
        CHECK(r.row(2) == Vec3::UnitZ().transpose());
        CHECK(r.col(2) == Vec3::UnitZ());
      } else {
        CHECK(r == Mat3::Identity());
      }
    }
}

TEST_CASE("the layout records rotation modes and validate --check-rotation holds items to them", "[rotation_mode]") {
  const test::TempDir dir("rotation_layout");
  REQUIRE(geometry::write_mesh(dir.file("box.off"), geometry::make_box(Vec3::Zero(), Vec3::Constant(2.0))).ok());
  REQUIRE(geometry::write_mesh(dir.file("cube.off"), geometry::make_cube(0.5)).ok());
  Layout layout;
  layout.container_mesh = "box.off";
  LayoutItem upright{0, "cube.off", {}, RotationMode::kZ};
  upright.pose.rotation = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  upright.pose.translation = Vec3(0.5, 0.5, 0.5);
  LayoutItem fixed{1, "cube.off", {}, RotationMode::kNone};
  fixed.pose.translation = Vec3(1.5, 1.5, 1.5);
  LayoutItem free{2, "cube.off", {}, RotationMode::kFree};
  free.pose.rotation = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix();
  free.pose.translation = Vec3(0.5, 1.5, 0.5);
  layout.items = {upright, fixed, free};
  REQUIRE(write_layout(dir.file("layout.json"), layout).ok());
  CHECK(test::read_text(dir.file("layout.json")).find("\"rotation_mode\": \"z\"") != std::string::npos);
  auto back = read_layout(dir.file("layout.json"));
  REQUIRE(back.ok());
  CHECK(back->items[0].rotation_mode == RotationMode::kZ);
  CHECK(back->items[1].rotation_mode == RotationMode::kNone);
  CHECK(back->items[2].rotation_mode == RotationMode::kFree);
  ValidateOptions check;
  check.check_rotation = true;
  auto clean = validate_layout(*back, dir.file("layout.json"), check);
  REQUIRE(clean.ok());
  CHECK(clean->certified);

  // Tilt the z-only item about x and turn the fixed one: both refused, only with the check.
  back->items[0].pose.rotation = Eigen::AngleAxisd(0.2, Vec3::UnitX()).toRotationMatrix() * back->items[0].pose.rotation;
  back->items[1].pose.rotation = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
  auto refused = validate_layout(*back, dir.file("layout.json"), check);
  REQUIRE(refused.ok());
  REQUIRE(refused->violations.size() == 2);
  CHECK(refused->violations[0].kind == ViolationKind::kRotationMode);
  CHECK(refused->violations[0].item_a == 0);
  CHECK(refused->violations[1].item_a == 1);
  auto unchecked = validate_layout(*back, dir.file("layout.json"), {});
  REQUIRE(unchecked.ok());
  CHECK(unchecked->certified);

  const std::string bad = dir.write("bad.json", "{\"format\": \"ipack.layout/1\", \"container\": {\"mesh\": \"box.off\"}, "
                                                "\"items\": [{\"id\": 0, \"mesh\": \"cube.off\", \"rotation\": "
                                                "[[1,0,0],[0,1,0],[0,0,1]], \"translation\": [1,1,1], "
                                                "\"rotation_mode\": \"xy\"}]}");
  auto refused_file = read_layout(bad);
  REQUIRE_FALSE(refused_file.ok());
  CHECK(refused_file.error().message.find("items[0].rotation_mode") != std::string::npos);
}
