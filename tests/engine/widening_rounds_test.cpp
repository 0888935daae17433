// engine/combinatorial/widening_rounds.h: the rounds that insertion by
// relaxation and `fill --move near` share. The exact test is played by a
// callback that is stricter than the relaxation's grids (a pair "crosses"
// closer than one margin), as thin parts between samples make the real one.

#include "engine/combinatorial/widening_rounds.h"

#include <catch2/catch.hpp>

#include "engine/object_geometry.h"
#include "geometry/exact_intersect.h"
#include "support/fixtures.h"

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

ObjectState cube_at(int candidate, const Vec3& centre) {
  ObjectState o;
  o.candidate = candidate;
  o.shape = 0;
  o.pose.position = centre;
  return o;
}

// Two cubes of 0.4 in the unit box, faces half a margin apart: settled as they are.
struct CloseCubes {
  std::unique_ptr<Problem> problem = test::cubes_in_unit_box(0.4, 2);
  OverlapRelaxation relaxation{*problem, 24, 0.08, 0.01};
  State state;
  Observer observer;
  CloseCubes() {
    REQUIRE(problem);
    const double m = relaxation.margin();
    state.objects = {cube_at(0, Vec3(0.25, 0.5, 0.5)), cube_at(1, Vec3(0.65 + 0.5 * m, 0.5, 0.5))};
  }
  double gap(const State& s) const {
    return geometry::surface_distance(placed_object(*problem, s.objects[0]), placed_object(*problem, s.objects[1]),
                                      1.0);
  }
};

}  // namespace

TEST_CASE("widening rounds: a pair the exact test refuses relaxes again, wider, until it passes", "[relax][widen]") {
  CloseCubes c;
  const double m = c.relaxation.margin();
  int tests = 0;
  const WideningOutcome out =
      relax_with_widening(c.relaxation, c.state, {1, 1}, 2000, c.observer, 0.0, [&](const State& s) {
        ++tests;
        ExactFindings found;
        if (c.gap(s) < m) found.crossing = {{0, 1}};
        return found;
      });
  CHECK(out.kept);
  CHECK(out.rounds >= 1);
  CHECK(out.rounds <= 6);
  CHECK(tests == out.rounds + 1);
  REQUIRE(out.crossing_per_round.size() == static_cast<std::size_t>(tests));
  CHECK(out.crossing_per_round.front() == 1);
  CHECK(out.crossing_per_round.back() == 0);
  CHECK(out.widened_pairs == 1);
  CHECK(out.evaluations >= out.relaxed.evaluations);
  CHECK(c.gap(out.relaxed.state) >= m);
}

TEST_CASE("widening rounds: at most six, then the attempt is refused", "[relax][widen]") {
  // A margin small enough that the pairs widened six times (×244) still
  // fit in the box: the rounds end at their count, not at a relaxation
  // that cannot settle.
  CloseCubes c;
  const OverlapRelaxation tight(*c.problem, 24, 0.08, 0.0005);
  int tests = 0;
  const WideningOutcome out =
      relax_with_widening(tight, c.state, {1, 1}, 2000, c.observer, 0.0, [&](const State&) {
        ++tests;
        return ExactFindings{{{0, 1}, {1, -1}}};
      });
  CHECK_FALSE(out.kept);
  CHECK(out.rounds == 6);
  CHECK(tests == 7);
  CHECK(out.crossing_per_round == std::vector<int>(7, 2));
  CHECK(out.widened_pairs == 2);
}

TEST_CASE("widening rounds: a crossing beyond the relaxation's reach ends the attempt at once", "[relax][widen]") {
  CloseCubes c;
  int tests = 0;
  const WideningOutcome out =
      relax_with_widening(c.relaxation, c.state, {1, 1}, 2000, c.observer, 0.0, [&](const State&) {
        ++tests;
        ExactFindings found;
        found.beyond_reach = true;
        return found;
      });
  CHECK_FALSE(out.kept);
  CHECK(out.rounds == 0);
  CHECK(tests == 1);
}

TEST_CASE("widening rounds: a relaxation that does not settle is not tested exactly", "[relax][widen]") {
  const auto problem = test::cubes_in_unit_box(0.6, 2);  // side by side they never fit
  REQUIRE(problem);
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  State state;
  state.objects = {cube_at(0, Vec3(0.4, 0.5, 0.5)), cube_at(1, Vec3(0.6, 0.5, 0.5))};
  Observer observer;
  int tests = 0;
  const WideningOutcome out = relax_with_widening(relaxation, state, {1, 1}, 1000, observer, 0.0, [&](const State&) {
    ++tests;
    return ExactFindings{};
  });
  CHECK_FALSE(out.relaxed.settled);
  CHECK_FALSE(out.kept);
  CHECK(tests == 0);
}
