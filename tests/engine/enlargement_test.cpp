#include "engine/combinatorial/enlargement.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

namespace {

Params fast_params() { return test::box_scene_params(); }

}  // namespace

TEST_CASE("enlargement groups hold no two neighbours, largest scale first", "[enlarge]") {
  const Params params = fast_params();
  const Vec3 h(4.0, 0.5, 0.5);
  auto pr = build_problem("box.off", geometry::make_box(-h, h), {{"cube.off", geometry::make_cube(0.5), 4}}, params);
  REQUIRE(pr.ok());
  State state;
  // Cubes 0 and 1 side by side, 2 far away, 3 at full size (not stalled).
  state.objects.push_back({0, 0, {0.8, Mat3::Identity(), Vec3(-3.0, 0, 0)}});
  state.objects.push_back({1, 0, {0.9, Mat3::Identity(), Vec3(-2.5, 0, 0)}});
  state.objects.push_back({2, 0, {0.7, Mat3::Identity(), Vec3(2.0, 0, 0)}});
  state.objects.push_back({3, 0, {1.0, Mat3::Identity(), Vec3(3.5, 0, 0)}});
  const auto groups = enlargement_groups(*pr.value(), state);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0] == std::vector<int>{1, 2});  // 0.9 first; 2 is far from it
  CHECK(groups[1] == std::vector<int>{0});
}

TEST_CASE("enlargement: a stalled cube grows to full size beside a neighbour that holds still", "[enlarge]") {
  const Params params = fast_params();
  // Box [-1, 1] x [-0.5, 0.5]^2. Cube A (side 0.98) at full size fills
  // [-0.99, -0.01]; cube B (side 0.96) at 0.6 sits right of it, with 0.05
  // of room to spare at full size. A must not move.
  const Vec3 h(1.0, 0.5, 0.5);
  auto pr = build_problem("box.off", geometry::make_box(-h, h),
                          {{"a.off", geometry::make_cube(0.98), 1}, {"b.off", geometry::make_cube(0.96), 1}}, params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  State state;
  state.objects.push_back({0, 0, {1.0, Mat3::Identity(), Vec3(-0.5, 0, 0)}});
  state.objects.push_back({1, 1, {0.6, Mat3::Identity(), Vec3(0.3, 0, 0)}});
  Observer observer;
  const State out = enlarge_stalled(problem, state, params, observer);
  CHECK(out.objects[0].pose.position == state.objects[0].pose.position);
  CHECK(out.objects[0].pose.rotation == state.objects[0].pose.rotation);
  CHECK(out.objects[0].pose.scale == 1.0);
  CHECK(out.objects[1].pose.scale == 1.0);
  const auto a = placed_object(problem, out.objects[0]);
  const auto b = placed_object(problem, out.objects[1]);
  CHECK(objects_disjoint(a, b));
  CHECK(inside_container(problem, a));
  CHECK(inside_container(problem, b));
}
