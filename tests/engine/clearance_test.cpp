// Clearance asked by the user (pack --clearance D --wall-clearance W): the
// certifier checks the two gaps separately, and the solver keeps them, so
// that the certificate has nothing to drop.

#include "engine/pack.h"
#include "engine/validate.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using ipack::test::has_violation;
using geometry::Mesh;
using geometry::Vec3;

TEST_CASE("validate: the wall clearance is checked apart from the clearance between items", "[clearance]") {
  // Two cubes 0.05 apart, each 0.1 from the wall.
  const Mesh box = geometry::make_box(Vec3::Zero(), Vec3(1.35, 0.8, 0.8));
  const Mesh a = geometry::make_box(Vec3::Constant(0.1), Vec3(0.7, 0.7, 0.7));
  const Mesh b = geometry::make_box(Vec3(0.75, 0.1, 0.1), Vec3(1.25, 0.7, 0.7));
  const std::vector<ValidateItem> items{{&a, {}, 0.0}, {&b, {}, 0.0}};
  ValidateOptions options;
  options.clearance = 0.04;
  options.wall_clearance = 0.2;
  ValidationReport walls = validate_items(box, items, options);
  CHECK(has_violation(walls, ViolationKind::kClearance, 0, -1));
  CHECK(has_violation(walls, ViolationKind::kClearance, 1, -1));
  CHECK_FALSE(has_violation(walls, ViolationKind::kClearance, 0, 1));
  options.clearance = 0.06;
  options.wall_clearance = 0.09;
  ValidationReport pair = validate_items(box, items, options);
  CHECK(pair.violations.size() == 1);
  CHECK(has_violation(pair, ViolationKind::kClearance, 0, 1));
  options.wall_clearance = -1.0;  // the same as between items: 0.06 < 0.1
  CHECK(validate_items(box, items, options).violations.size() == 1);
  options.clearance = 0.04;
  options.wall_clearance = 0.09;
  CHECK(validate_items(box, items, options).certified);
}

TEST_CASE("pack keeps the asked clearance between items and to the wall, nothing left for the certificate to drop",
          "[clearance]") {
  const double d = 0.02;
  Params params;
  params.lod.edge_ratios = {};
  params.growth.iterations_per_barrier = 3;
  params.fill.max_rounds = 2;
  params.relax.attempts = 2;
  params.seed = 4;
  params.clearance = d;
  params.wall_clearance = 2.0 * d;
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                               {{"cube.off", geometry::make_cube(0.25), 20}, {"sphere.off", geometry::make_sphere(0.12, 12, 6), 10}},
                               params);
  REQUIRE(problem.ok());
  CHECK((*problem)->clearance > d);
  CHECK((*problem)->wall_clearance > 2.0 * d);
  Observer observer;
  const PackResult result = pack(**problem, params, observer);
  INFO("clearance " << d << ": " << result.state.objects.size() << " placed, " << result.dropped_by_certificate
                    << " dropped by the certificate");
  REQUIRE(result.certificate.certified);
  CHECK(result.state.objects.size() >= 10);
  CHECK(result.dropped_by_certificate == 0);
  CHECK(result.certificate.min_clearance >= d);
  ValidateOptions asked;
  asked.clearance = d;
  asked.wall_clearance = 2.0 * d;
  CHECK(validate_items((*problem)->container, validate_items_of(**problem, result.state), asked).certified);
}
