#include "engine/combinatorial/swapping.h"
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

// A 3 × 1 × 1 box. Left: a small cube (side 0.3) at full size alone in a
// wide open region. Right: a large cube (side 0.9) stalled at scale 0.4
// between two small blocker cubes that leave it a slot 0.4 wide. The large
// cube fits at full size on the left; the small one fits in the slot.
struct TwoCells {
  std::unique_ptr<Problem> problem;
  State state;
};

TwoCells two_cells(const Params& params) {
  const std::vector<ShapeInput> inputs = {{"large.off", geometry::make_cube(0.9), 1},
                                         {"small.off", geometry::make_cube(0.3), 3}};
  auto pr = build_problem("box.off", geometry::make_box(Vec3(0, 0, 0), Vec3(3, 1, 1)), inputs, params);
  REQUIRE(pr.ok());
  TwoCells t{std::move(pr.value()), {}};
  auto object = [&](int candidate, double scale, const Vec3& at) {
    t.state.objects.push_back({candidate, t.problem->candidates[candidate], {scale, Mat3::Identity(), at}});
  };
  object(0, 0.4, Vec3(2.3, 0.5, 0.5));   // the large cube, stalled in the slot
  object(1, 1.0, Vec3(0.75, 0.5, 0.5));  // a small cube, alone on the left
  object(2, 1.0, Vec3(1.95, 0.5, 0.5));  // blockers: the slot is x in [2.1, 2.5]
  object(3, 1.0, Vec3(2.65, 0.5, 0.5));
  return t;
}

int slot_of(const State& state, int candidate) {
  for (std::size_t j = 0; j < state.objects.size(); ++j)
    if (state.objects[j].candidate == candidate) return int(j);
  return -1;
}

}  // namespace

TEST_CASE("swapping: cells far apart share a group, neighbours do not", "[swapping]") {
  TwoCells t = two_cells(test::box_scene_params());
  REQUIRE(conflicting_objects(*t.problem, t.state, std::vector<char>(4, 1)).empty());
  const std::vector<int> colour = independent_groups(*t.problem, t.state);
  CHECK(colour[0] == colour[1]);  // the large cube's slot and the open region
  CHECK(colour[0] != colour[2]);  // the slot and its blockers
  CHECK(colour[0] != colour[3]);
}

TEST_CASE("swapping: a large cube stalled in a slot trades cells with a small one and both end at full size",
          "[swapping]") {
  Params params = test::box_scene_params();
  params.swap.trials = 4;
  TwoCells t = two_cells(params);
  Observer observer;
  SwapStats st;
  const State swapped = swap_objects(*t.problem, t.state, params, observer, &st);
  CHECK(st.moved == 2);
  CHECK(st.rejected == 0);
  REQUIRE(conflicting_objects(*t.problem, swapped, std::vector<char>(4, 1)).empty());
  const ObjectState& large = swapped.objects[slot_of(swapped, 0)];
  const ObjectState& small = swapped.objects[slot_of(swapped, 1)];
  CHECK(large.pose.position.x() < 1.8);  // moved to the open region
  CHECK(small.pose.position.x() > 2.1);  // into the slot
  CHECK(small.pose.position.x() < 2.5);
  CHECK(large.pose.scale > 0.4);

  // The outer loop grows them on: both at full size, the blockers too.
  const State done = swap_rounds(*t.problem, t.state, params, observer);
  CHECK(count_full_size(done) == 4);
  CHECK(conflicting_objects(*t.problem, done, std::vector<char>(4, 1)).empty());
}

TEST_CASE("swapping: nothing moves when every object is at full size", "[swapping]") {
  Params params = test::box_scene_params();
  TwoCells t = two_cells(params);
  t.state.objects[0].pose.scale = 1.0;  // the large cube at full size on the left, the small one in the slot
  t.state.objects[0].pose.position = Vec3(0.75, 0.5, 0.5);
  t.state.objects[1].pose.position = Vec3(2.3, 0.5, 0.5);
  REQUIRE(conflicting_objects(*t.problem, t.state, std::vector<char>(4, 1)).empty());
  Observer observer;
  SwapStats st;
  const State out = swap_objects(*t.problem, t.state, params, observer, &st);
  CHECK(st.scored == 0);
  CHECK(st.moved == 0);
}

TEST_CASE("swapping: a pass whose budget share is used scores nothing and moves nothing", "[swapping]") {
  Params params = test::box_scene_params();
  params.swap.trials = 4;
  TwoCells t = two_cells(params);
  Observer observer;
  StageBudget used;
  used.work = 0;  // the share is used up before the first trial
  SwapStats st;
  const State out = swap_objects(*t.problem, t.state, params, observer, &st, &used);
  CHECK(st.scored == 0);
  CHECK(st.moved == 0);
  CHECK(out.objects[0].pose.position == t.state.objects[0].pose.position);
  // The same pass with its budget left swaps (the test above): the budget is what stopped it.
  const State free_run = swap_objects(*t.problem, t.state, params, observer, &st);
  CHECK(st.moved == 2);
}
