#include "engine/combinatorial/suitability.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/orientation_choice.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/regrow.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

namespace {

// The box [-0.01, 1.01]^3 with two L-pieces of side 1 (geometry::make_l_piece):
// candidate 0 is half 0, candidate 1 the other half, which with it makes the
// unit cube. With half 1 in place, half 0 fits the room left only as it is
// modelled (any other orientation crosses half 1 or the walls).
std::unique_ptr<Problem> l_slot_problem(RotationMode mode = RotationMode::kFree) {
  ShapeInput l0{"l0.off", geometry::make_l_piece(1.0, 0), 1, mode};
  ShapeInput l1{"l1.off", geometry::make_l_piece(1.0, 1), 1};
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Constant(-0.01), Vec3::Constant(1.01)),
                          {std::move(l0), std::move(l1)}, test::box_scene_params());
  REQUIRE(pr.ok());
  return std::move(pr.value());
}

// Half 1 where it belongs, at 0.97 of its size so that half 0 has a gap
// along the staircase they share (touching counts as crossing); half 0
// (candidate 0) at its own centroid but turned half a turn about z (half 1's
// orientation: wrong) and shrunk until free. Half 1 holds still.
State wrong_start(const Problem& problem) {
  State state;
  state.objects.push_back({1, 1, {0.97, Mat3::Identity(), problem.shapes[1].centroid}});
  ObjectState l0{0, 0, {0.5, Eigen::AngleAxisd(M_PI, Vec3::UnitZ()).toRotationMatrix(), problem.shapes[0].centroid}};
  while (!pose_is_free(problem, l0, state.objects, 1)) l0.pose.scale *= 0.8;
  state.objects.push_back(l0);
  return state;
}

}  // namespace

TEST_CASE("orientation candidates: the box's 24 turns first, restricted modes keep their kind", "[orientation]") {
  auto problem = l_slot_problem();
  geometry::Rng rng(3);
  const std::vector<Mat3> free = orientation_candidates(*problem, problem->shapes[0], 4, rng);
  REQUIRE(free.size() >= 24 + 4);
  for (std::size_t k = 0; k < 24; ++k) {
    CHECK(geometry::is_proper_rotation(free[k]));
    CHECK((free[k].cwiseAbs() - free[k].cwiseAbs().cwiseProduct(free[k].cwiseAbs())).cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK(free.front() == Mat3::Identity());

  problem->shapes[0].rotation = RotationMode::kZ;
  const std::vector<Mat3> z = orientation_candidates(*problem, problem->shapes[0], 4, rng);
  CHECK(z.size() == 24 + 4);
  for (const Mat3& r : z) CHECK(rotation_mode_defect(r, RotationMode::kZ) == 0.0);

  problem->shapes[0].rotation = RotationMode::kNone;
  const std::vector<Mat3> none = orientation_candidates(*problem, problem->shapes[0], 4, rng);
  REQUIRE(none.size() == 1);
  CHECK(none.front() == Mat3::Identity());
}

TEST_CASE("orientation choice: an L-piece stalled in the wrong orientation turns into its slot and reaches full size",
          "[orientation]") {
  auto problem = l_slot_problem();
  const State state = wrong_start(*problem);
  const double start = state.objects[1].pose.scale;
  REQUIRE(start < 0.6);
  const Params params = test::box_scene_params();
  Observer observer;
  const State out = regrow_round(*problem, state, params, observer, {0, 1});
  CHECK(out.objects[1].pose.scale == 1.0);
  CHECK(out.objects[0].pose.scale == 0.97);
  CHECK(conflicting_objects(*problem, out, {1, 1}).empty());
}

TEST_CASE("orientation choice: without it, growth alone keeps the wrong L-piece small (the scene discriminates)",
          "[orientation]") {
  auto problem = l_slot_problem();
  const State state = wrong_start(*problem);
  const Params params = test::box_scene_params();
  Observer observer;
  const State out = continuous_growth(*problem, state, params, observer, -1.0, {0, 1});
  CHECK(out.objects[1].pose.scale < 0.9);
}

TEST_CASE("orientation choice: suitability puts an L-piece into the slot that fits it only one way", "[orientation]") {
  auto problem = l_slot_problem();
  const State state = wrong_start(*problem);
  const Params params = test::box_scene_params();
  Observer observer;
  // The stalled half 0 leaves; another candidate of its shape would take its
  // cell: here the same one, from a random orientation's point of view.
  const Fit fit = suitability(*problem, state, 1, 0, 1, 11, params, observer);
  CHECK(fit.scale == 1.0);
  std::vector<ObjectState> others = {state.objects[0]};
  CHECK(pose_is_free(*problem, fit.object, others, 1));
}

TEST_CASE("orientation choice: a z-only or fixed object stalled in its slot keeps its rotation mode", "[orientation]") {
  for (RotationMode mode : {RotationMode::kZ, RotationMode::kNone}) {
    auto problem = l_slot_problem(mode);
    State state = wrong_start(*problem);
    state.objects[1].pose.rotation = restrict_rotation(state.objects[1].pose.rotation, mode);
    while (!pose_is_free(*problem, state.objects[1], state.objects, 1)) state.objects[1].pose.scale *= 0.8;
    const Params params = test::box_scene_params();
    Observer observer;
    const State out = regrow_round(*problem, state, params, observer, {0, 1});
    CHECK(rotation_mode_defect(out.objects[1].pose.rotation, mode) == 0.0);
    CHECK(out.objects[1].pose.scale >= state.objects[1].pose.scale);
    CHECK(conflicting_objects(*problem, out, {1, 1}).empty());
    // A z-only half 0 turned half a turn about z fits its slot after a half turn back.
    if (mode == RotationMode::kZ) CHECK(out.objects[1].pose.scale == 1.0);
  }
}
