#include "engine/combinatorial/compaction.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

TEST_CASE("compaction: full-size cubes settle down a tall box, keep their size and stay apart", "[compact]") {
  const Params params = test::box_scene_params();
  // A 1 x 1 x 3 box; two cubes of side 0.5 stacked in the upper half, a third below-size one.
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3(1, 1, 3)),
                          {{"cube.off", geometry::make_cube(0.5), 3}}, params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  State state;
  state.objects.push_back({0, 0, {1.0, Mat3::Identity(), Vec3(0.5, 0.5, 1.8)}});
  state.objects.push_back({1, 0, {1.0, Mat3::Identity(), Vec3(0.5, 0.5, 2.5)}});
  state.objects.push_back({2, 0, {0.3, Mat3::Identity(), Vec3(0.5, 0.5, 0.5)}});
  Observer observer;
  const State out = compact(problem, state, Vec3(0, 0, -1), 30, params, observer);
  REQUIRE(out.objects.size() == 3);
  CHECK(out.objects[0].pose.scale == 1.0);
  CHECK(out.objects[1].pose.scale == 1.0);
  CHECK(out.objects[0].pose.position.z() < 1.8 - 0.2);  // settled toward the floor
  CHECK(out.objects[1].pose.position.z() < 2.5 - 0.2);
  CHECK(out.objects[2].pose.scale > 0.3);  // below full size: grows as usual
  std::vector<geometry::PlacedMesh> placed;
  for (const ObjectState& o : out.objects) placed.push_back(placed_object(problem, o));
  for (std::size_t a = 0; a < placed.size(); ++a) {
    CHECK(inside_container(problem, placed[a]));
    for (std::size_t b = a + 1; b < placed.size(); ++b) CHECK(objects_disjoint(placed[a], placed[b]));
  }
}
