// `fill --move near` (engine/fill/near_insertion.h through fill_layout): a
// hole slightly too small for a newcomer with every item held takes it once
// the items next to the hole shift; the far items come back bit for bit.

#include "engine/fill/fill_layout.h"
#include "engine/fill/fill_pack.h"
#include "engine/fill/placed_scene.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::RigidTransform;
using geometry::Vec3;

namespace {

// Box [0,4]x[0,1]x[0,1] with a row of four cubes of 0.8 (shape 0): far ones
// at x = 0.5 and 3.5, near ones at 1.43 and 2.57, leaving a slab 0.34 wide
// between the near ones (a hole of radius 0.17) and 0.13 between each near
// and far one. The newcomer (shape 1) is a sphere of radius 0.2: at least
// 0.38 wide whichever way it turns, so it fits only when the near cubes
// move apart by ~0.05 of the 0.26 they have. `sphere_segments` around z
// (half as many rings): 8 makes a coarse polyhedron whose vertices poke out
// between sparse relaxation samples.
struct Row : test::FillInput {
  explicit Row(int sphere_segments = 24) : test::FillInput(make(sphere_segments)) { REQUIRE(problem); }

  static test::FillInput make(int sphere_segments) {
    // A small turn about z on the far ones, so that their poses are not trivially representable.
    const Mat3 r = test::turn_about_z(0.01);
    return test::fill_input(Vec3(4, 1, 1),
                            {{"cube.off", geometry::make_cube(0.8), 4},
                             {"sphere.off", geometry::make_sphere(0.2, sphere_segments, sphere_segments / 2), 1}},
                            {{r, Vec3(0.5, 0.5, 0.5)},
                             {Mat3::Identity(), Vec3(1.43, 0.5, 0.5)},
                             {Mat3::Identity(), Vec3(2.57, 0.5, 0.5)},
                             {r.transpose(), Vec3(3.5, 0.5, 0.5 + 1e-9)}});
  }
};

FillLayoutResult run(const Row& row, const FillLayoutParams& fill, const Params& params = test::box_scene_params()) {
  FillObserver observer;
  return fill_layout(*row.problem, row.fixed, row.poses, row.unplaced, fill, params, observer);
}

}  // namespace

TEST_CASE("fill --move none: a hole slightly too small for the newcomer stays empty", "[fill][near]") {
  Row row;
  FillLayoutParams fill;
  fill.size_ratio = 1.25;  // offered the hole, the sphere fits no turn and cannot grow to full size there
  const FillLayoutResult result = run(row, fill);
  CHECK(result.holes_tried > 0);
  CHECK(result.insertions.empty());
  CHECK(result.state.objects.size() == 4);
  CHECK(result.near_attempts == 0);
}

TEST_CASE("fill --move near: the near items shift, the newcomer goes in, the far items stay bit for bit",
          "[fill][near]") {
  Row row;
  FillLayoutParams fill;
  fill.move_near = true;
  FillLayoutResult result = run(row, fill);
  REQUIRE(result.insertions.size() == 1);
  CHECK(result.insertions[0].near);
  CHECK(result.near_attempts >= 1);
  REQUIRE(result.state.objects.size() == 5);
  CHECK(result.state.unplaced.empty());
  // Only the cubes next to the hole moved; the far ones are exactly as given.
  REQUIRE(result.moved.size() == 4);
  CHECK(result.moved == std::vector<char>{0, 1, 1, 0});
  CHECK(result.insertions[0].moved == std::vector<int>{1, 2});
  for (int i : {0, 3}) {
    CHECK(result.state.objects[i].pose.rotation == row.fixed[i].pose.rotation);
    CHECK(result.state.objects[i].pose.position == row.fixed[i].pose.position);
    CHECK(item_pose(*row.problem, result, row.poses, i).translation == row.poses[i].translation);
    CHECK(item_pose(*row.problem, result, row.poses, i).rotation == row.poses[i].rotation);
  }
  // The near ones moved apart, none shrank, all still in the box.
  CHECK(result.state.objects[1].pose.position.x() < 1.43);
  CHECK(result.state.objects[2].pose.position.x() > 2.57);
  for (const ObjectState& o : result.state.objects) CHECK(o.pose.scale == 1.0);
  const double x = result.state.objects[4].pose.position.x();
  CHECK(x > result.state.objects[1].pose.position.x());
  CHECK(x < result.state.objects[2].pose.position.x());
  // Certified exactly as the layout will define it (moved items at their new poses).
  ValidateOptions options;
  options.clearance = row.problem->clearance;
  int dropped = -1;
  const ValidationReport report = certify_fill(*row.problem, result, row.poses, options, &dropped);
  CHECK(report.certified);
  CHECK(dropped == 0);
  CHECK(result.state.objects.size() == 5);
}

TEST_CASE("fill --move near: a relaxation the exact test refuses relaxes again, wider, and goes in",
          "[fill][near][widen]") {
  // Samples half a bounding radius apart, a margin of 0.01 radii and coarse
  // grids (12 voxels per radius asked, before OverlapRelaxation's refinement):
  // the relaxation settles with a vertex of the coarse sphere across a
  // cube's face (the exact test refuses it); the widening rounds
  // (widening_rounds.h) push the pair apart until it passes, in the first
  // attempt. Without them that attempt fails and another is needed. (At 24
  // asked, the refined grids read the vertex and the first relaxation
  // already passes.)
  Row row(8);
  FillLayoutParams fill;
  fill.move_near = true;
  fill.near_margin = 0.01;
  Params params = test::box_scene_params();
  params.relax.sample_spacing = 0.5;
  params.relax.voxels_per_radius = 12;
  FillLayoutResult result = run(row, fill, params);
  CHECK(result.near_attempts == 1);
  CHECK(result.near_rescued == 1);
  REQUIRE(result.insertions.size() == 1);
  CHECK(result.insertions[0].near);
  for (int i : {0, 3}) {
    CHECK(result.state.objects[i].pose.rotation == row.fixed[i].pose.rotation);
    CHECK(result.state.objects[i].pose.position == row.fixed[i].pose.position);
  }
  ValidateOptions options;
  options.clearance = row.problem->clearance;
  int dropped = -1;
  CHECK(certify_fill(*row.problem, result, row.poses, options, &dropped).certified);
  CHECK(dropped == 0);
}

TEST_CASE("the large pack's fill rounds move items near a hole: the sphere goes in only with move_near",
          "[fill][near][fill_pack]") {
  Row row;
  State state;
  state.objects = row.fixed;
  state.unplaced = row.unplaced;
  const Params params = test::box_scene_params();
  struct Messages : Observer {
    std::vector<std::string> lines;
    void on_message(const std::string& m) override { lines.push_back(m); }
  } held_observer, near_observer;
  const State held = fill_round(*row.problem, state, params, 2, held_observer, false);
  CHECK(held.objects.size() == 4);
  const State near = fill_round(*row.problem, state, params, 2, near_observer, true);
  REQUIRE(near.objects.size() == 5);
  // The round says how its holes went: the one insertion, by moving items.
  const std::string said = "fill 2: 1 inserted (0 at once, 0 grown in 0 growth attempts, 1 by moving items in 1 tries), ";
  REQUIRE_FALSE(near_observer.lines.empty());
  INFO(near_observer.lines.back());
  CHECK(near_observer.lines.back().rfind(said, 0) == 0);
  CHECK(near_observer.lines.back().find(" holes tried") != std::string::npos);
  CHECK(near.unplaced.empty());
  for (const ObjectState& o : near.objects) CHECK(o.pose.scale == 1.0);
  std::vector<ValidateItem> items;
  for (const ObjectState& o : near.objects)
    items.push_back({&row.problem->shapes[o.shape].mesh, o.pose.rigid(row.problem->shapes[o.shape].centroid), 0.0});
  ValidateOptions options;
  options.clearance = row.problem->clearance;
  CHECK(validate_items(row.problem->container, items, options).certified);
}

TEST_CASE("placed scene: a moved item is found where it went, not where it was, and can be ignored", "[fill][near]") {
  Row row;
  PlacedScene scene(*row.problem, 1.6);
  scene.add_all(row.fixed, row.poses);
  geometry::Box3 old_place;
  old_place.extend(Vec3(1.43, 0.5, 0.5));
  REQUIRE(scene.near(old_place, 0.0) == std::vector<int>{1});
  ObjectState moved = row.fixed[1];
  moved.pose.position = Vec3(2.57, 0.5, 0.5);  // onto item 2 (the scene does not judge, it records)
  scene.move(1, moved);
  CHECK(scene.near(old_place, 0.0).empty());
  CHECK(scene.placed(1).box.lo.x() == Approx(2.17));
  // The sphere at the old place: free once item 1 has gone from there.
  ObjectState ball;
  ball.shape = 1;
  ball.candidate = 4;
  ball.pose.position = Vec3(1.43, 0.5, 0.5);
  CHECK(scene.is_free(ball));
  // Item 2 where it is crosses item 1 now, unless item 1 is ignored.
  const ObjectState onto = row.fixed[2];
  const geometry::PlacedMesh placed = placed_object(*row.problem, onto);
  CHECK_FALSE(scene.is_free(onto, placed, {}));
  CHECK_FALSE(scene.is_free(onto, placed, {2}));
  CHECK(scene.is_free(onto, placed, {1, 2}));
}

TEST_CASE("placed scene: crossed lists every item an object crosses and the container, is_free stops at one",
          "[fill][near]") {
  Row row;
  PlacedScene scene(*row.problem, 1.6);
  scene.add_all(row.fixed, row.poses);
  // A cube between items 1 and 2, overlapping both and sticking out of the box's top.
  ObjectState across = row.fixed[1];
  across.pose.position = Vec3(2.0, 0.5, 0.7);
  const geometry::PlacedMesh placed = placed_object(*row.problem, across);
  CHECK(scene.crossed(across, placed, {}) == std::vector<int>{1, 2, -1});
  CHECK(scene.crossed(across, placed, {1}) == std::vector<int>{2, -1});
  CHECK_FALSE(scene.is_free(across, placed, {1}));
  // Inside the box, ignoring both: free.
  across.pose.position = Vec3(2.0, 0.5, 0.5);
  const geometry::PlacedMesh inside = placed_object(*row.problem, across);
  CHECK(scene.crossed(across, inside, {1, 2}).empty());
  CHECK(scene.is_free(across, inside, {1, 2}));
}
