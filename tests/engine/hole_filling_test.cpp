#include "engine/combinatorial/hole_filling.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "engine/work_units.h"
#include "geometry/shapes.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

TEST_CASE("largest hole: an empty box's is its inscribed ball; an object moves it away", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.2, 1);
  REQUIRE(problem);
  State empty;
  const Hole a = largest_hole(*problem, empty, 4000, 1);
  CHECK(a.radius == Approx(0.5).margin(0.06));
  CHECK((a.centre - Vec3::Constant(0.5)).norm() < 0.15);
  // The big cube in the corner [0, 0.5]^3: the hole is the ball in the far
  // corner, radius about (√3·0.5 − ... ) bounded by the walls: at most 0.5.
  State one;
  one.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.251)}});
  const Hole b = largest_hole(*problem, one, 4000, 1);
  CHECK(b.radius > 0.2);
  CHECK(b.radius < 0.5);
  CHECK((b.centre - Vec3::Constant(0.251)).norm() > 0.4);
  // Excluding that ball gives another, smaller one.
  const Hole c = largest_hole(*problem, one, 4000, 1, {b});
  CHECK(c.radius <= b.radius);
  CHECK((c.centre - b.centre).norm() >= b.radius);
}

TEST_CASE("hole filling puts unplaced objects into the space left, at full size, intersection-free", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.3, 3);
  REQUIRE(problem);
  State state;
  state.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.251)}});
  state.unplaced = {1, 2, 3};
  Params params;
  params.lod.edge_ratios = {};
  Observer observer;
  const State filled = fill_holes(*problem, state, params, observer);
  CHECK(count_full_size(filled) >= 3);  // the big cube and at least two of the three small ones
  CHECK(filled.objects.front().pose.scale == 1.0);
  std::vector<geometry::PlacedMesh> placed;
  for (const ObjectState& o : filled.objects) placed.push_back(placed_object(*problem, o));
  for (std::size_t i = 0; i < placed.size(); ++i) {
    CHECK(inside_container(*problem, placed[i]));
    for (std::size_t k = i + 1; k < placed.size(); ++k) CHECK(objects_disjoint(placed[i], placed[k]));
  }
  CHECK(filled.objects.size() + filled.unplaced.size() == 4);
}

TEST_CASE("hole filling as a turn stops at its share of the budget; called alone it uses the rest", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.3, 3);
  REQUIRE(problem);
  State state;
  state.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.251)}});
  state.unplaced = {1, 2, 3};
  Params params;
  params.lod.edge_ratios = {};
  Observer turn;
  turn.set_work_limit(1000000);
  const State none = fill_holes(*problem, state, params, turn, 0.0);  // a turn with no share: no round
  CHECK(none.objects.size() == 1);
  CHECK(turn.work() == 0);
  Observer alone;
  alone.set_work_limit(1000000);
  const State filled = fill_holes(*problem, state, params, alone, std::nullopt);
  CHECK(count_full_size(filled) >= 2);
  CHECK(alone.work() > 0);
}

TEST_CASE("hole filling as a turn whose share is spent mid-round stops within one growth step", "[fill]") {
  // The big cube high in the box: compaction has steps to make (it settles
  // downward), then the small cubes' probes would follow. A share of one
  // growth step's work ends the turn after the first compaction step; the
  // share was checked only between rounds, so the whole round ran (on the
  // mixed torus 40.6 s of a 20 s share).
  auto problem = test::box_with_cubes(0.5, 0.3, 3);
  REQUIRE(problem);
  State state;
  state.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3(0.5, 0.5, 0.7)}});
  state.unplaced = {1, 2, 3};
  Params params;
  params.lod.edge_ratios = {};
  constexpr long long kLimit = 1000000;
  Observer turn;
  turn.set_work_limit(kLimit);
  const State out = fill_holes(*problem, state, params, turn, double(kWorkPerGrowthStep) / double(kLimit));
  CHECK(turn.work() > 0);
  CHECK(turn.work() <= kWorkPerGrowthStep);
  CHECK(out.objects.size() == 1);
  CHECK(out.objects.front().pose.scale == 1.0);
  // Unbounded, the same call runs a round: compaction steps and probes.
  Observer alone;
  alone.set_work_limit(kLimit);
  fill_holes(*problem, state, params, alone, std::nullopt);
  CHECK(alone.work() > 2 * kWorkPerGrowthStep);
}

TEST_CASE("hole filling is off with zero failures allowed", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.3, 1);
  REQUIRE(problem);
  State state;
  state.unplaced = {0, 1};
  Params params;
  params.fill.max_failures = 0;
  Observer observer;
  const State out = fill_holes(*problem, state, params, observer);
  CHECK(out.objects.empty());
  CHECK(out.unplaced.size() == 2);
}

TEST_CASE("find_holes: balls apart from one another, largest first, none below the minimum", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.2, 1);
  REQUIRE(problem);
  State one;
  one.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.251)}});
  const std::vector<Hole> holes = find_holes(*problem, one, 4000, 1, 0.05, 10);
  REQUIRE(holes.size() >= 3);
  CHECK(holes.size() <= 10);
  for (std::size_t i = 0; i < holes.size(); ++i) {
    CHECK(holes[i].radius >= 0.05);
    if (i > 0) CHECK(holes[i].radius <= holes[i - 1].radius);
    for (std::size_t k = 0; k < i; ++k)
      CHECK((holes[i].centre - holes[k].centre).norm() >= holes[i].radius + holes[k].radius);
  }
  CHECK(holes.front().radius == Approx(largest_hole(*problem, one, 4000, 1).radius));
  CHECK(find_holes(*problem, one, 4000, 1, 0.05, 2).size() == 2);
  CHECK(find_holes(*problem, one, 4000, 1, 10.0, 10).empty());
}

TEST_CASE("hole filling: a newcomer that cannot come near full size alone is not inserted", "[fill]") {
  // A slab 1 x 1 x 0.45 and a cube of side 0.6: the slab's empty ball
  // (radius 0.225) is large enough to try the cube, which alone reaches at
  // most 0.45 / 0.6 = 0.75 of its size, below the commit scale.
  Params params;
  params.lod.edge_ratios = {};
  auto pr = build_problem("slab.off", geometry::make_box(Vec3::Zero(), Vec3(1.0, 1.0, 0.45)),
                          {{"cube.off", geometry::make_cube(0.6), 1}}, params);
  REQUIRE(pr.ok());
  struct Details : Observer {
    std::vector<std::string> seen;
    void on_progress(const Progress& p) override {
      if (p.stage == "hole filling" && p.detail.find(" holes (") != std::string::npos) seen.push_back(p.detail);
    }
  } observer;
  State state;
  state.unplaced = {0};
  const State out = fill_holes(*pr.value(), state, params, observer);
  CHECK(out.objects.empty());
  CHECK(out.unplaced.size() == 1);
  REQUIRE_FALSE(observer.seen.empty());
  for (const std::string& d : observer.seen) CHECK_THAT(d, Catch::Contains("none inserted"));
}

TEST_CASE("hole filling with a finder kept from an earlier call places what it would with its own", "[fill]") {
  // The driver's turns share one finder: its field follows the state the
  // earlier call left (objects moved by compaction, newcomers added).
  auto problem = test::box_with_cubes(0.5, 0.2, 6);
  REQUIRE(problem);
  State state;
  state.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.251)}});
  state.unplaced = {1, 2, 3, 4, 5, 6};
  Params params;
  params.lod.edge_ratios = {};
  params.fill.hole_detector = kHoleField;  // the field finds the holes, not only screens them
  params.fill.max_rounds = 1;
  Observer observer;
  HoleFinder shared(*problem, params);
  const State first = fill_holes(*problem, state, params, observer, std::nullopt, nullptr, &shared);
  REQUIRE(first.objects.size() > 1);
  REQUIRE_FALSE(first.unplaced.empty());
  const State kept = fill_holes(*problem, first, params, observer, std::nullopt, nullptr, &shared);
  const State own = fill_holes(*problem, first, params, observer);
  REQUIRE(kept.objects.size() == own.objects.size());
  CHECK(kept.objects.size() > first.objects.size());
  for (std::size_t i = 0; i < own.objects.size(); ++i) {
    CHECK(kept.objects[i].candidate == own.objects[i].candidate);
    CHECK(same_pose(kept.objects[i].pose, own.objects[i].pose));
  }
}
