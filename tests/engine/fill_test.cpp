#include "engine/fill/field_holes.h"
#include "engine/fill/fill_layout.h"
#include "engine/fill/placed_scene.h"
#include "engine/fill/probe_holes.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::RigidTransform;
using geometry::Vec3;

namespace {

// Box [0,3]x[0,1]x[0,1]; two fixed cubes of 0.6 in the end cells (shape 0,
// candidates 0 and 1), and `count` new cubes of side `small` (shape 1).
struct Scene : test::FillInput {
  Scene(double small, int count)
      : test::FillInput(test::fill_input(
            Vec3(3, 1, 1), {{"cube.off", geometry::make_cube(0.6), 2}, {"small.off", geometry::make_cube(small), count}},
            {{test::turn_about_z(0.3), Vec3(0.5, 0.5 + 1e-9, 0.5)}, {Mat3::Identity(), Vec3(2.5, 0.5, 0.5)}})) {
    REQUIRE(problem);
  }
};

}  // namespace

TEST_CASE("fill probes: the empty middle cell is the first hole", "[fill]") {
  Scene s(0.25, 1);
  PlacedScene scene(*s.problem, 1.2);
  scene.add_all(s.fixed, s.poses);
  ProbeHoleParams params;
  params.spacing = 0.1;
  params.max_radius = 0.6;
  auto holes = make_probe_holes(*s.problem, scene, params);
  const Hole first = holes->next(0.05);
  // The largest empty ball: centred in the middle cell, touching the walls
  // (radius 0.5), clear of the cubes (0.7 from the cell's centre at most).
  CHECK(first.radius == Approx(0.5).margin(0.03));
  CHECK(std::abs(first.centre.x() - 1.5) < 0.2);
  // Rejected, it is not offered again; a cube in it narrows what is left there.
  holes->reject(first);
  const Hole second = holes->next(0.05);
  CHECK((second.centre - first.centre).norm() >= first.radius);
}

TEST_CASE("fill field: the empty middle cell is the first hole, measured exactly", "[fill]") {
  Scene s(0.25, 1);
  PlacedScene scene(*s.problem, 1.2);
  scene.add_all(s.fixed, s.poses);
  FieldHoleParams params;
  params.voxel = 0.05;
  params.max_radius = 0.6;
  auto holes = make_field_holes(*s.problem, scene, params);
  const Hole first = holes->next(0.05);
  CHECK(first.radius == Approx(0.5).margin(0.05));
  CHECK(std::abs(first.centre.x() - 1.5) < 0.2);
  CHECK(first.radius == Approx(scene.free_radius(first.centre, 0.6)));  // the exact distance, not the field's
  holes->reject(first);
  const Hole second = holes->next(0.05);
  CHECK((second.centre - first.centre).norm() >= first.radius);
}

TEST_CASE("fill: fixed objects unchanged bit for bit, newcomers certified with them", "[fill]") {
  Scene s(0.25, 5);
  FillObserver observer;
  FillLayoutParams fill;
  fill.seed = 4;
  FillLayoutResult result = fill_layout(*s.problem, s.fixed, s.poses, s.unplaced, fill, test::box_scene_params(), observer);
  REQUIRE(result.fixed == 2);
  REQUIRE(result.state.objects.size() >= 3);
  CHECK(result.insertions.size() == result.state.objects.size() - 2);
  for (int i = 0; i < 2; ++i) {
    CHECK(result.state.objects[i].pose.rotation == s.fixed[i].pose.rotation);
    CHECK(result.state.objects[i].pose.position == s.fixed[i].pose.position);
  }
  for (std::size_t j = 2; j < result.state.objects.size(); ++j) CHECK(result.state.objects[j].pose.scale == 1.0);
  CHECK(result.state.unplaced.size() + result.insertions.size() == s.unplaced.size());
  CHECK(result.volume_added == Approx(result.insertions.size() * std::pow(0.25, 3)));
  ValidateOptions options;
  options.clearance = s.problem->clearance;
  int dropped = -1;
  const ValidationReport report = certify_fill(*s.problem, result, s.poses, options, &dropped);
  CHECK(report.certified);
  CHECK(dropped == 0);
}

TEST_CASE("fill: an object wider than the box is high is not inserted", "[fill]") {
  Scene s(1.05, 2);  // a cube is at least its side wide in every direction; the box is 1 high
  FillObserver observer;
  FillLayoutParams fill;
  fill.growth_iterations = 0;
  FillLayoutResult result = fill_layout(*s.problem, s.fixed, s.poses, s.unplaced, fill, test::box_scene_params(), observer);
  CHECK(result.state.objects.size() == 2);
  CHECK(result.insertions.empty());
  CHECK(result.state.unplaced == s.unplaced);
}
