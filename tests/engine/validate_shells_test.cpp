// Ground truth for containers with inner shells (obstacles) and items of
// several parts: every component decides containment on its own.

#include "engine/validate.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mesh;
using geometry::Vec3;
using test::box_with_obstacle;
using test::reversed;

namespace {

ValidateItem at(const Mesh& m, const Vec3& t) { return ValidateItem{&m, geometry::RigidTransform{geometry::Mat3::Identity(), t}, 0.0}; }

ViolationKind only_kind(const ValidationReport& r) {
  REQUIRE(r.violations.size() == 1);
  return r.violations[0].kind;
}

}  // namespace

TEST_CASE("validate shells: an item wrapping the container's obstacle is refused", "[validate]") {
  const Mesh container = box_with_obstacle(0.3);
  const Mesh cube = geometry::make_cube(0.6);
  const ValidationReport r = validate_items(container, {at(cube, Vec3::Zero())}, {});
  CHECK_FALSE(r.certified);
  CHECK(only_kind(r) == ViolationKind::kContainerInside);
  CHECK(r.violations[0].item_a == 0);
  CHECK(r.violations[0].penetration == Approx(0.15));  // obstacle corners 0.15 from the cube's faces
  // Off-centre but still around it, and with a rotation.
  ValidateItem turned = at(cube, Vec3(0.02, -0.01, 0.01));
  turned.pose.rotation = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  CHECK(only_kind(validate_items(container, {turned}, {})) == ViolationKind::kContainerInside);
}

TEST_CASE("validate shells: an item inside the obstacle is outside the container", "[validate]") {
  const Mesh container = box_with_obstacle(0.3);
  const Mesh small = geometry::make_cube(0.1);
  const ValidationReport r = validate_items(container, {at(small, Vec3(0.02, 0, 0))}, {});
  CHECK(only_kind(r) == ViolationKind::kOutsideContainer);
}

TEST_CASE("validate shells: items beside the obstacle are clean", "[validate]") {
  const Mesh container = box_with_obstacle(0.3);
  const Mesh cube = geometry::make_cube(0.6);
  const ValidationReport r =
      validate_items(container, {at(cube, Vec3(0.46, 0, 0)), at(cube, Vec3(-0.62, 0, 0)), at(cube, Vec3(0, 0.62, 0))}, {});
  CHECK(r.certified);
  // The nearest gap is cube to obstacle: 0.46 - 0.3 - 0.15.
  CHECK(r.min_clearance == Approx(0.01));
}

TEST_CASE("validate shells: a two-part item whose second part lies outside is refused", "[validate]") {
  const Mesh box = geometry::make_box(Vec3::Constant(-1.0), Vec3::Constant(1.0));
  const Mesh two = geometry::merge_meshes({geometry::make_cube(0.2), geometry::make_cube(0.2)});
  Mesh apart = two;
  for (std::size_t v = two.vertices.size() / 2; v < two.vertices.size(); ++v) apart.vertices[v] += Vec3(3, 0, 0);
  CHECK(only_kind(validate_items(box, {at(apart, Vec3::Zero())}, {})) == ViolationKind::kOutsideContainer);
  Mesh inside = two;
  for (std::size_t v = two.vertices.size() / 2; v < two.vertices.size(); ++v) inside.vertices[v] += Vec3(0.5, 0, 0);
  CHECK(validate_items(box, {at(inside, Vec3::Zero())}, {}).certified);
  // Its second part inside another item, surfaces apart: nested.
  const Mesh big = geometry::make_cube(0.6);
  // inside's parts span x in [-0.6, -0.4] and [-0.1, 0.1]; big spans [-0.3, 0.3].
  const ValidationReport nested = validate_items(box, {at(inside, Vec3(-0.5, 0, 0)), at(big, Vec3::Zero())}, {});
  CHECK(only_kind(nested) == ViolationKind::kNested);
}

TEST_CASE("validate shells: a ball in the cavity of a hollow item is clean", "[validate]") {
  const Mesh box = geometry::make_box(Vec3::Constant(-1.0), Vec3::Constant(1.0));
  const Mesh hollow = geometry::merge_meshes({geometry::make_cube(1.0), reversed(geometry::make_cube(0.6))});
  const Mesh ball = geometry::make_sphere(0.2);
  CHECK(validate_items(box, {at(hollow, Vec3::Zero()), at(ball, Vec3::Zero())}, {}).certified);
  CHECK(validate_items(box, {at(ball, Vec3::Zero()), at(hollow, Vec3::Zero())}, {}).certified);
  // In the hollow item's wall, it is nested.
  const Mesh bead = geometry::make_sphere(0.05);
  CHECK(only_kind(validate_items(box, {at(hollow, Vec3::Zero()), at(bead, Vec3(0.4, 0, 0))}, {})) ==
        ViolationKind::kNested);
}

TEST_CASE("validate: min clearance does not depend on the clearance asked", "[validate]") {
  const Mesh box = geometry::make_box(Vec3::Constant(-1.0), Vec3::Constant(1.0));
  const Mesh cube = geometry::make_cube(0.5);
  // Gaps: 0.01 between the cubes (within the default screen, 2 % of the
  // cubes' diagonal), 0.49 to the wall.
  const std::vector<ValidateItem> items = {at(cube, Vec3(-0.255, 0, 0)), at(cube, Vec3(0.255, 0, 0))};
  const ValidationReport plain = validate_items(box, items, {});
  ValidateOptions small, large;
  small.clearance = 0.001;
  large.clearance = 0.1;
  const ValidationReport with_small = validate_items(box, items, small);
  const ValidationReport with_large = validate_items(box, items, large);
  CHECK(plain.min_clearance == Approx(0.01));
  CHECK(with_small.min_clearance == plain.min_clearance);
  CHECK(with_large.min_clearance == plain.min_clearance);
  CHECK(with_small.certified);
  CHECK(only_kind(with_large) == ViolationKind::kClearance);
  CHECK(with_large.violations[0].penetration == Approx(0.09));
  // Nothing within the screen: the report says how far it looked.
  const ValidationReport lone = validate_items(box, {at(cube, Vec3::Zero())}, {});
  CHECK(lone.min_clearance == std::numeric_limits<double>::infinity());
  CHECK(lone.measured_up_to > 0.0);
}

TEST_CASE("validate: a clearance met only within rounding is refused", "[validate]") {
  const Mesh box = geometry::make_box(Vec3::Constant(-1.0), Vec3::Constant(1.0));
  const Mesh cube = geometry::make_box(Vec3::Zero(), Vec3::Constant(0.5));
  // The cubes are exactly 0.25 apart in x, and the first 0.25 from the wall.
  const std::vector<ValidateItem> items = {at(cube, Vec3(-0.75, 0, 0)), at(cube, Vec3::Zero())};
  ValidateOptions exact;
  exact.clearance = 0.25;
  const ValidationReport r = validate_items(box, items, exact);
  CHECK(r.distance_tolerance > 0.0);
  CHECK_FALSE(r.certified);
  ValidateOptions below;
  below.clearance = 0.25 - 1e-9;
  CHECK(validate_items(box, items, below).certified);
}

TEST_CASE("validate: crossing edges with no vertex inside report no depth", "[validate]") {
  // Two long thin bars crossing like a plus sign: no vertex of either is inside the other.
  const Mesh box = geometry::make_box(Vec3::Constant(-1.0), Vec3::Constant(1.0));
  const Mesh bar_x = geometry::make_box(Vec3(-0.5, -0.05, -0.05), Vec3(0.5, 0.05, 0.05));
  const Mesh bar_y = geometry::make_box(Vec3(-0.05, -0.5, 0.0), Vec3(0.05, 0.5, 0.1));
  ValidateItem turned = at(bar_y, Vec3::Zero());
  turned.pose.rotation = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitY()).toRotationMatrix();
  const ValidationReport r = validate_items(box, {at(bar_x, Vec3::Zero()), turned}, {});
  CHECK(only_kind(r) == ViolationKind::kSurfaceIntersection);
  CHECK(std::isnan(r.violations[0].penetration));
}
