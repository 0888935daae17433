#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "engine/rotation_mode.h"
#include "geometry/random.h"
#include "geometry/exact_intersect.h"
#include "geometry/shapes.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

namespace {

using test::cubes_in_unit_box;

ObjectState cube_at(int candidate, const Vec3& centre, double angle = 0.0) {
  ObjectState o;
  o.candidate = candidate;
  o.shape = 0;
  o.pose.position = centre;
  o.pose.rotation = Eigen::AngleAxisd(angle, Vec3(0.3, 0.5, 0.8).normalized()).toRotationMatrix();
  return o;
}

// The exact gap between the surfaces of objects 0 and 1 of `state`.
double gap_between_first_two(const Problem& problem, const State& state) {
  return geometry::surface_distance(placed_object(problem, state.objects[0]), placed_object(problem, state.objects[1]),
                                    1.0);
}

}  // namespace

TEST_CASE("relaxation separates two overlapping cubes inside the box", "[relax]") {
  const auto problem = cubes_in_unit_box(0.4, 2);
  REQUIRE(problem);
  State state;
  state.objects = {cube_at(0, Vec3(0.45, 0.5, 0.5), 0.4), cube_at(1, Vec3(0.6, 0.5, 0.5))};
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  REQUIRE(relaxation.energy(state) > 0.0);
  const RelaxationResult r = relaxation.relax(state, {1, 1}, 2000);
  CHECK(r.settled);
  CHECK(!r.jammed);
  CHECK(r.deepest <= 0.5 * relaxation.margin());
  CHECK(conflicting_objects(*problem, r.state, {1, 1}).empty());
  CHECK(objects_disjoint(placed_object(*problem, r.state.objects[0]), placed_object(*problem, r.state.objects[1])));
  for (const ObjectState& o : r.state.objects) CHECK(geometry::is_proper_rotation(o.pose.rotation, 1e-9));
  // The unrelaxed state is found crossing by the exact test.
  CHECK(conflicting_objects(*problem, state, {1, 1}) == std::vector<int>{0, 1});
}

TEST_CASE("relaxation moves only the movable objects and pushes into the wall no object", "[relax]") {
  const auto problem = cubes_in_unit_box(0.4, 2);
  REQUIRE(problem);
  State state;
  // The held cube sits in a corner; the other overlaps it and the wall.
  state.objects = {cube_at(0, Vec3(0.25, 0.25, 0.25)), cube_at(1, Vec3(0.4, 0.2, 0.3), 0.7)};
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const RelaxationResult r = relaxation.relax(state, {0, 1}, 2000);
  CHECK(r.state.objects[0].pose.position == state.objects[0].pose.position);
  CHECK(r.state.objects[0].pose.rotation == state.objects[0].pose.rotation);
  CHECK(r.settled);
  CHECK(inside_container(*problem, placed_object(*problem, r.state.objects[1])));
  CHECK(conflicting_objects(*problem, r.state, {0, 1}).empty());
}

TEST_CASE("relaxation cannot separate cubes that do not fit: energy stays, and it stops as jammed", "[relax]") {
  // Two cubes of side 0.6 never fit side by side in the unit box, at any turn.
  const auto problem = cubes_in_unit_box(0.6, 2);
  REQUIRE(problem);
  State state;
  state.objects = {cube_at(0, Vec3(0.4, 0.5, 0.5)), cube_at(1, Vec3(0.6, 0.5, 0.5), 0.3)};
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const double before = relaxation.energy(state);
  const RelaxationResult r = relaxation.relax(state, {1, 1}, 1000);
  CHECK(!r.settled);
  CHECK(r.energy > 0.0);
  CHECK(r.energy < before);
  CHECK(r.deepest > relaxation.margin());
  // It stops once a guided round leaves the jam as it was, before its budget.
  CHECK(r.jammed);
  CHECK(r.evaluations < 1000);
}

TEST_CASE("relaxation under a ceiling moves a cube below it (strip packing's lowered top)", "[relax]") {
  const auto problem = cubes_in_unit_box(0.2, 1);
  REQUIRE(problem);
  State state;
  state.objects = {cube_at(0, Vec3(0.5, 0.5, 0.5))};  // top at 0.6
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  CHECK(relaxation.energy(state) == 0.0);
  CHECK(relaxation.energy(state, 0.5) > 0.0);
  const RelaxationResult r = relaxation.relax(state, {1}, 2000, nullptr, 0.5);
  CHECK(r.settled);
  CHECK(placed_object(*problem, r.state.objects[0]).box.hi.z() < 0.5);
}

TEST_CASE("relaxation measures a box container exactly: the wall margin holds to the sample", "[relax]") {
  const auto problem = cubes_in_unit_box(0.2, 1);
  REQUIRE(problem);
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const double m = relaxation.margin();
  State state;
  // The cube's face at x = 0.1 - 0.1 + gap from the wall x = 0.
  state.objects = {cube_at(0, Vec3(0.1 + 0.5 * m, 0.5, 0.5))};
  CHECK(relaxation.energy(state) > 0.0);
  state.objects = {cube_at(0, Vec3(0.1 + 1.01 * m, 0.5, 0.5))};
  CHECK(relaxation.energy(state) == 0.0);
  // Outside the wall the energy grows with the depth.
  state.objects = {cube_at(0, Vec3(0.05, 0.5, 0.5))};
  const double shallow = relaxation.energy(state);
  state.objects = {cube_at(0, Vec3(0.0, 0.5, 0.5))};
  CHECK(relaxation.energy(state) > shallow);
}

TEST_CASE("a widened pair relaxes to its wider margin; the others keep theirs", "[relax]") {
  const auto problem = cubes_in_unit_box(0.4, 2);
  REQUIRE(problem);
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const double m = relaxation.margin();
  State state;
  // Faces half a margin apart: settled as they are (a quarter of the margin
  // is enough), not for a pair asking four margins.
  state.objects = {cube_at(0, Vec3(0.25, 0.5, 0.5)), cube_at(1, Vec3(0.65 + 0.5 * m, 0.5, 0.5))};
  const RelaxationResult plain = relaxation.relax(state, {1, 1}, 2000);
  CHECK(plain.settled);
  CHECK(plain.state.objects[1].pose.position == state.objects[1].pose.position);
  const RelaxationResult wide = relaxation.relax(state, {1, 1}, 2000, nullptr, OverlapRelaxation::kNoCeiling, 0.0,
                                                 {WidenedPair{0, 1, 4.0}});
  CHECK(wide.settled);
  const double gap = gap_between_first_two(*problem, wide.state);
  // Settled means no sample deeper than 3/4 of the plain margin into the
  // pair's four: 4 m − 3/4 m apart (not 4 m − 3 m: then a pair widened 2.5×
  // settled 0.625 m apart, inside the grids' error at sharp edges, and its
  // widening round moved nothing).
  CHECK(gap >= 3.2 * m);
  CHECK(wide.deepest <= 0.75 * m);
}

TEST_CASE("a widened pair the grids read as settled for the plain margin moves apart", "[relax]") {
  const auto problem = cubes_in_unit_box(0.4, 2);
  REQUIRE(problem);
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const double m = relaxation.margin();
  State state;
  // Faces 1.2 margins apart: what the mixed scene's crossing pairs read
  // (grid values of 0.4–1.3 margins at points exactly inside a sharp part).
  // Widened 2.5×, the pair must not count as settled where it stands.
  state.objects = {cube_at(0, Vec3(0.25, 0.5, 0.5)), cube_at(1, Vec3(0.65 + 1.2 * m, 0.5, 0.5))};
  const RelaxationResult wide = relaxation.relax(state, {1, 1}, 2000, nullptr, OverlapRelaxation::kNoCeiling, 0.0,
                                                 {WidenedPair{0, 1, 2.5}});
  CHECK(wide.settled);
  CHECK(wide.evaluations > 1);
  const double gap = gap_between_first_two(*problem, wide.state);
  CHECK(gap >= 1.7 * m);
}

TEST_CASE("a thin plate's distance grid is refined; a sphere's keeps the asked resolution", "[relax]") {
  // The plate (0.012 thick) is thinner than its 24-per-radius voxel (0.018):
  // trilinear reads at its faces lie several margins outside, and points
  // inside it read outside. The sphere's grid reads its surface within half
  // a margin.
  engine::Params params;
  params.lod.edge_ratios = {};
  auto pr = engine::build_problem(
      "box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
      {{"plate.off", geometry::make_box(Vec3(-0.3, -0.3, -0.006), Vec3(0.3, 0.3, 0.006)), 1},
       {"sphere.off", geometry::make_sphere(0.2, 48, 24), 1}},
      params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  const OverlapRelaxation relaxation(problem, 24, 0.08, 0.01);
  CHECK(relaxation.grid_voxel(0) == Approx(problem.shapes[0].radius / 48));
  CHECK(relaxation.grid_voxel(1) == Approx(problem.shapes[1].radius / 24));
}

TEST_CASE("two thin plates the coarse grid reads apart though one sinks into the other end apart exactly",
          "[relax]") {
  // Plate B stands on plate A, its lower face 0.004 inside A (0.012 thick).
  // At 24 voxels per radius (voxel 0.018, thicker than the plate) A's grid
  // reads the points inside it as outside, and B's grid A's points under
  // its foot: the relaxation counts the pair as settled while the exact test
  // finds it crossing. The refined grids (voxel 0.009) see the sunk foot.
  engine::Params params;
  params.lod.edge_ratios = {};
  auto pr = engine::build_problem(
      "box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
      {{"plate.off", geometry::make_box(Vec3(-0.3, -0.3, -0.006), Vec3(0.3, 0.3, 0.006)), 2}}, params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  State state;
  state.objects = {cube_at(0, Vec3(0.5, 0.5, 0.3)), cube_at(1, Vec3(0.5, 0.5, 0.3 + 0.006 - 0.004 + 0.3))};
  state.objects[1].pose.rotation = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  REQUIRE(crossing_pairs(problem, state, {1, 1}) == std::vector<std::pair<int, int>>{{0, 1}});
  const OverlapRelaxation relaxation(problem, 24, 0.08, 0.01);
  const RelaxationResult r = relaxation.relax(state, {1, 1}, 2000);
  CHECK(r.settled);
  CHECK(crossing_pairs(problem, r.state, {1, 1}).empty());
}

TEST_CASE("crossing_pairs names each crossing pair and the container", "[relax]") {
  const auto problem = cubes_in_unit_box(0.4, 3);
  REQUIRE(problem);
  State state;
  // 0 and 1 overlap; 2 sticks out of the box's wall x = 1.
  state.objects = {cube_at(0, Vec3(0.25, 0.3, 0.5)), cube_at(1, Vec3(0.5, 0.3, 0.5), 0.3),
                   cube_at(2, Vec3(0.9, 0.8, 0.5))};
  using Pairs = std::vector<std::pair<int, int>>;
  CHECK(crossing_pairs(*problem, state, {1, 1, 1}) == Pairs{{0, 1}, {2, -1}});
  CHECK(crossing_pairs(*problem, state, {0, 0, 1}) == Pairs{{2, -1}});
  CHECK(conflicting_objects(*problem, state, {1, 1, 1}) == std::vector<int>{0, 1, 2});
}

TEST_CASE("relaxation reads again only the pairs of bodies that move: silent pairs holding still are skipped", "[relax]") {
  // Two cubes overlap in one corner; six more, movable too, sit in a row
  // 0.05 apart (within one another's ball, far beyond the margin): their
  // gradient is zero, they hold still, and once found silent their pairs
  // are not read again.
  const auto problem = cubes_in_unit_box(0.2, 8);
  REQUIRE(problem);
  State state;
  state.objects = {cube_at(0, Vec3(0.15, 0.15, 0.15)), cube_at(1, Vec3(0.21, 0.17, 0.15), 0.5)};
  for (int k = 0; k < 6; ++k) state.objects.push_back(cube_at(2 + k, Vec3(0.15 + 0.25 * (k % 3), 0.8, 0.3 + 0.25 * (k / 3))));
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const RelaxationResult r = relaxation.relax(state, std::vector<char>(8, 1), 2000);
  REQUIRE(r.settled);
  for (int k = 2; k < 8; ++k) CHECK(r.state.objects[k].pose.position == state.objects[k].pose.position);
  // The directed pairs within reach of each other (balls of 0.2·√3/2 plus
  // the margin): each read in every evaluation but for the skip.
  const double reach = 0.2 * std::sqrt(3.0) / 2.0;
  int near_pairs = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      if (i != j && (state.objects[i].pose.position - state.objects[j].pose.position).norm() < 2.0 * reach) ++near_pairs;
  REQUIRE(near_pairs >= 16);
  CHECK(r.evaluations > 10);
  // Measured: 54 pairs read in 14 evaluations of 16 pairs (224 without the skip).
  CHECK(r.pairs_read < r.evaluations * near_pairs / 2);
}

TEST_CASE("the broad phase by sample clusters changes no energy, gradient or relaxation (mixed shapes, a round container)",
          "[relax]") {
  // A torus, a rod and a cube, four of each, at random poses in a ball
  // container (its wall read from a grid): many pairs overlap, deep and
  // shallow, and some samples leave the wall's margin.
  engine::Params params;
  params.lod.edge_ratios = {};
  auto built = build_problem("ball.off", geometry::make_sphere(1.0, 32, 16),
                             {{"torus.off", geometry::make_torus(0.2, 0.07), 4},
                              {"rod.off", geometry::make_cylinder(0.05, 0.6), 4},
                              {"cube.off", geometry::make_cube(0.3), 4}},
                             params);
  REQUIRE(built.ok());
  const Problem& problem = *built.value();
  geometry::Rng rng(7);
  State state;
  for (int c = 0; c < 12; ++c) {
    ObjectState o;
    o.candidate = c;
    o.shape = problem.candidates[c];
    o.pose.position = Vec3(geometry::uniform(rng, -0.55, 0.55), geometry::uniform(rng, -0.55, 0.55),
                           geometry::uniform(rng, -0.55, 0.55));
    o.pose.rotation = random_turn(problem.shapes[o.shape].rotation, rng, M_PI);
    state.objects.push_back(o);
  }
  OverlapRelaxation relaxation(problem, 24, 0.08, 0.01);
  REQUIRE(relaxation.ready());
  const double screened = relaxation.energy(state), under_ceiling = relaxation.energy(state, 0.3);
  const RelaxationResult relaxed = relaxation.relax(state, std::vector<char>(12, 1), 60);
  relaxation.set_cluster_screen(false);
  REQUIRE(screened > 0.0);
  CHECK(relaxation.energy(state) == screened);
  CHECK(relaxation.energy(state, 0.3) == under_ceiling);
  const RelaxationResult reference = relaxation.relax(state, std::vector<char>(12, 1), 60);
  CHECK(relaxed.evaluations == reference.evaluations);
  CHECK(relaxed.energy == reference.energy);
  for (int j = 0; j < 12; ++j) {
    CHECK(relaxed.state.objects[j].pose.position == reference.state.objects[j].pose.position);
    CHECK(relaxed.state.objects[j].pose.rotation == reference.state.objects[j].pose.rotation);
  }
}
