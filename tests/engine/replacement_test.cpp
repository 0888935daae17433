#include "engine/combinatorial/replacement.h"
#include "engine/combinatorial/suitability.h"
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

// Unit box; candidate 0 is a cube of side 0.95, candidates 1 and 2 cubes of side `small`.
std::unique_ptr<Problem> box_problem(double small) {
  const Params params = fast_params();
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                          {{"big.off", geometry::make_cube(0.95), 1}, {"small.off", geometry::make_cube(small), 2}},
                          params);
  REQUIRE(pr.ok());
  return std::move(pr.value());
}

// The big cube stalled at 0.6 in the middle of the box, both small cubes unplaced.
State stalled_big_cube() {
  State state;
  state.objects.push_back({0, 0, {0.6, Mat3::Identity(), Vec3::Constant(0.5)}});
  state.unplaced = {1, 2};
  return state;
}

}  // namespace

TEST_CASE("suitability: a cube that fits the cell reaches full size there, clear of the rest", "[replace]") {
  auto problem = box_problem(0.5);
  const State state = stalled_big_cube();
  const Params params = fast_params();
  Observer observer;
  const Fit fit = suitability(*problem, state, 0, 1, 2, 7, params, observer);
  CHECK(fit.scale == 1.0);
  CHECK(fit.object.candidate == 1);
  CHECK(inside_container(*problem, placed_object(*problem, fit.object)));
}

TEST_CASE("replacement: a stalled object makes way for an unplaced one that fits its cell", "[replace]") {
  auto problem = box_problem(0.5);
  const State state = stalled_big_cube();
  const Params params = fast_params();
  Observer observer;
  const State out = replace_stalled(*problem, state, params, observer);
  REQUIRE(out.objects.size() == 1);
  const ObjectState& newcomer = out.objects[0];
  CHECK(newcomer.candidate != 0);
  CHECK(newcomer.shape == 1);
  CHECK(newcomer.pose.scale == 1.0);
  CHECK(std::find(out.unplaced.begin(), out.unplaced.end(), 0) != out.unplaced.end());
  CHECK(out.objects.size() + out.unplaced.size() == 3);
  // Its pose: a proper rotation, centred where the stalled cube was (within
  // the half-width 0.285 of the stalled cube at 0.6), inside the box.
  CHECK(geometry::is_proper_rotation(newcomer.pose.rotation));
  const Vec3 offset = newcomer.pose.position - state.objects[0].pose.position;
  CHECK(offset.cwiseAbs().maxCoeff() < 0.5 * 0.95 * 0.6);
  CHECK(inside_container(*problem, placed_object(*problem, newcomer)));
}

TEST_CASE("replacement: a stalled object nothing can replace is deleted; full-size ones stay", "[replace]") {
  auto problem = box_problem(0.45);
  State state;
  state.objects.push_back({0, 0, {0.3, Mat3::Identity(), Vec3(0.75, 0.5, 0.5)}});  // stalled, nothing unplaced
  state.objects.push_back({1, 1, {1.0, Mat3::Identity(), Vec3(0.25, 0.25, 0.25)}});
  state.objects.push_back({2, 1, {1.0, Mat3::Identity(), Vec3(0.25, 0.75, 0.75)}});
  const Params params = fast_params();
  Observer observer;
  const State out = replace_stalled(*problem, state, params, observer);
  REQUIRE(out.objects.size() == 2);
  CHECK(out.unplaced == std::vector<int>{0});
  // The full-size cubes stay: same candidates, bit for bit the same poses.
  for (int k = 0; k < 2; ++k) {
    CHECK(out.objects[k].candidate == state.objects[k + 1].candidate);
    CHECK(out.objects[k].pose.scale == state.objects[k + 1].pose.scale);
    CHECK(out.objects[k].pose.rotation == state.objects[k + 1].pose.rotation);
    CHECK(out.objects[k].pose.position == state.objects[k + 1].pose.position);
  }
}

TEST_CASE("replacement is off with zero trials", "[replace]") {
  auto problem = box_problem(0.5);
  const State state = stalled_big_cube();
  Params params = fast_params();
  params.replace.trials = 0;
  Observer observer;
  const State out = replace_stalled(*problem, state, params, observer);
  REQUIRE(out.objects.size() == 1);
  CHECK(out.objects[0].candidate == 0);
  CHECK(out.objects[0].pose.scale == state.objects[0].pose.scale);
  CHECK(out.objects[0].pose.rotation == state.objects[0].pose.rotation);
  CHECK(out.objects[0].pose.position == state.objects[0].pose.position);
  CHECK(out.unplaced == state.unplaced);
}
