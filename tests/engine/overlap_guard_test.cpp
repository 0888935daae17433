// The guard's exact tests see every component: of the object and of the container.

#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/overlap_screen.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mesh;
using geometry::Vec3;

namespace {

std::unique_ptr<Problem> problem_of(Mesh container, std::vector<ShapeInput> shapes) {
  auto pr = build_problem("container.off", std::move(container), std::move(shapes), test::box_scene_params());
  REQUIRE(pr.ok());
  return std::move(pr.value());
}

ObjectState at(const Problem& problem, int shape, const Vec3& position) {
  ObjectState o;
  o.candidate = shape;
  o.shape = shape;
  o.pose.position = position;
  o.pose.scale = 1.0;
  (void)problem;
  return o;
}

}  // namespace

TEST_CASE("guard: an object wrapping an obstacle of the container is not inside it", "[guard]") {
  auto problem = problem_of(test::box_with_obstacle(0.3), {{"cube.off", geometry::make_cube(0.6), 1}});
  const geometry::PlacedMesh around = placed_object(*problem, at(*problem, 0, Vec3::Zero()));
  CHECK_FALSE(screen_inside_container(*problem, around));
  CHECK_FALSE(inside_container(*problem, around));
  CHECK_FALSE(pose_is_free(*problem, at(*problem, 0, Vec3::Zero()), {}, 0));
  const geometry::PlacedMesh beside = placed_object(*problem, at(*problem, 0, Vec3(0.62, 0, 0)));
  CHECK(inside_container(*problem, beside));
}

TEST_CASE("guard: every part of a two-part object is checked", "[guard]") {
  Mesh pair = geometry::merge_meshes({geometry::make_cube(0.2), geometry::make_cube(0.2)});
  for (std::size_t v = pair.vertices.size() / 2; v < pair.vertices.size(); ++v) pair.vertices[v] += Vec3(0.8, 0, 0);
  auto problem = problem_of(test::box_with_obstacle(0.3), {{"pair.off", pair, 1}, {"big.off", geometry::make_cube(0.6), 1}});
  // The pair's centroid is halfway between its parts: here the first is in
  // free space at x = -0.8, the second wholly inside the obstacle.
  const ObjectState hidden = at(*problem, 0, Vec3(-0.4, 0, 0));
  CHECK_FALSE(screen_inside_container(*problem, placed_object(*problem, hidden)));
  CHECK_FALSE(inside_container(*problem, placed_object(*problem, hidden)));
  // Parts at x = -0.6 and 0.2; the big cube spans [-0.1, 0.5]: the second
  // part inside it, surfaces apart. Not disjoint, either way round.
  const ObjectState pair_state = at(*problem, 0, Vec3(-0.2, 0.6, 0));
  const ObjectState big = at(*problem, 1, Vec3(0.2, 0.6, 0));
  const geometry::PlacedMesh a = placed_object(*problem, pair_state), b = placed_object(*problem, big);
  REQUIRE_FALSE(geometry::surfaces_intersect(a, b));
  CHECK_FALSE(objects_disjoint(a, b));
  CHECK_FALSE(objects_disjoint(b, a));
  CHECK_FALSE(screen_apart(*problem, pair_state, a, big, b));
  CHECK_FALSE(screen_apart(*problem, big, b, pair_state, a));
  CHECK(conflicting_objects(*problem, State{{pair_state, big}, {}}, {1, 1}) == std::vector<int>{0, 1});
}
