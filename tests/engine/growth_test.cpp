#include "engine/continuous/growth.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/regrow.h"
#include "engine/object_geometry.h"
#include "engine/work_units.h"
#include "geometry/random.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

namespace {

Params fast_params() { return test::box_scene_params(); }

std::unique_ptr<Problem> box_problem(double box_side, const geometry::Mesh& object, int count, const Params& params) {
  const Vec3 h = Vec3::Constant(box_side / 2);
  auto pr = build_problem("box.off", geometry::make_box(-h, h), {{"object.off", object, count}}, params);
  REQUIRE(pr.ok());
  return std::move(pr.value());
}

Mat3 axis_rotation(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }

// Exact check of the whole state: every object inside, no pair touching.
bool intersection_free(const Problem& problem, const State& state) {
  std::vector<geometry::PlacedMesh> placed;
  for (const ObjectState& o : state.objects) placed.push_back(placed_object(problem, o));
  for (std::size_t a = 0; a < placed.size(); ++a) {
    if (!inside_container(problem, placed[a])) return false;
    for (std::size_t b = a + 1; b < placed.size(); ++b)
      if (!objects_disjoint(placed[a], placed[b])) return false;
  }
  return true;
}

// Largest |cos| between each column and a coordinate axis: 1 when axis-aligned.
double alignment(const Mat3& r) {
  double worst = 1.0;
  for (int c = 0; c < 3; ++c) worst = std::min(worst, r.col(c).cwiseAbs().maxCoeff());
  return worst;
}

}  // namespace

TEST_CASE("growth: a cube alone in a box grows to the box", "[growth]") {
  const Params params = fast_params();
  auto problem = box_problem(2.0, geometry::make_cube(1.0), 1, params);
  State state;
  state.objects.push_back({0, 0, {0.5, axis_rotation(Vec3(1, 2, 3), 0.05), Vec3(0.1, -0.05, 0.02)}});
  REQUIRE(intersection_free(*problem, state));
  Observer observer;
  GrowthStepOptions options;
  options.barrier = 3.0;  // above the answer: the box decides
  options.finest_lod = true;
  for (int it = 0; it < 14; ++it) state = grow_step(*problem, state, options, params, observer);
  // Side 1 in a box of side 2: the largest scale is 2, reached from below.
  CHECK(state.objects[0].pose.scale > 1.97);
  CHECK(state.objects[0].pose.scale < 2.0);
  CHECK(intersection_free(*problem, state));
}

TEST_CASE("growth: a turned cube in a slightly larger box aligns with it", "[growth]") {
  const Params params = fast_params();
  auto problem = box_problem(1.1, geometry::make_cube(1.0), 1, params);
  State state;
  state.objects.push_back({0, 0, {0.6, axis_rotation(Vec3(0.3, 0.2, 1.0), 10.0 * M_PI / 180.0), Vec3::Zero()}});
  REQUIRE(intersection_free(*problem, state));
  // Turned by 10°, the cube needs cos a + sin a > 1.1 times its side: it fits only after turning.
  CHECK(alignment(state.objects[0].pose.rotation) < std::cos(8.0 * M_PI / 180.0));
  Observer observer;
  for (int it = 0; it < 20 && state.objects[0].pose.scale < 1.0; ++it)
    state = grow_iteration(*problem, state, 1.0, params, observer);
  CHECK(state.objects[0].pose.scale == 1.0);
  CHECK(alignment(state.objects[0].pose.rotation) > std::cos(5.0 * M_PI / 180.0));
  CHECK(intersection_free(*problem, state));
}

// Issue 3: eight cubes of side 0.5, shrunk and uniformly randomly turned,
// regrow to full size in a box of side 1.04 (each must end within about 2°
// of the box's axes), certified.
TEST_CASE("growth: eight shrunk, randomly turned cubes in a box of side 1.04 all regrow to full size", "[growth]") {
  Params params = fast_params();
  params.growth.sample_spacing = Params().growth.sample_spacing;
  auto problem = box_problem(1.04, geometry::make_cube(0.5), 8, params);
  const int seed = GENERATE(7, 8, 9, 10, 11);
  geometry::Rng rng(seed);
  auto angle = [&] { return geometry::uniform(rng, -M_PI, M_PI); };
  auto coord = [&] { return geometry::uniform(rng, -1.0, 1.0); };
  State state;
  for (int k = 0; k < 8; ++k) {
    const Vec3 centre(k & 1 ? 0.26 : -0.26, k & 2 ? 0.26 : -0.26, k & 4 ? 0.26 : -0.26);
    const Vec3 axis(coord(), coord(), coord());
    state.objects.push_back({k, 0, {0.1, axis_rotation(axis, angle()), centre}});
  }
  REQUIRE(intersection_free(*problem, state));
  Observer observer;
  // The pipeline's growth stages: continuous growth, then regrow rounds
  // (engine/pack.cpp) while a cube is stalled below full size.
  state = continuous_growth(*problem, state, params, observer);
  state = regrow_stalled(*problem, state, params, observer);
  INFO("orientation seed " << seed);
  CHECK(count_full_size(state) == 8);
  CHECK(intersection_free(*problem, state));
}

TEST_CASE("growth: results do not depend on the thread count", "[growth]") {
  Params params = fast_params();
  auto problem = box_problem(1.04, geometry::make_cube(0.5), 8, params);
  State state;
  for (int k = 0; k < 8; ++k) {
    const Vec3 centre(k & 1 ? 0.26 : -0.26, k & 2 ? 0.26 : -0.26, k & 4 ? 0.26 : -0.26);
    state.objects.push_back({k, 0, {0.2, axis_rotation(Vec3(1, k, 2), 0.3 * k), centre}});
  }
  Observer observer;
  params.threads = 1;
  const State one = grow_iteration(*problem, state, 0.5, params, observer);
  params.threads = 2;
  const State two = grow_iteration(*problem, state, 0.5, params, observer);
  for (int k = 0; k < 8; ++k) {
    CHECK(one.objects[k].pose.scale == two.objects[k].pose.scale);
    CHECK(one.objects[k].pose.rotation == two.objects[k].pose.rotation);
    CHECK(one.objects[k].pose.position == two.objects[k].pose.position);
    CHECK(one.objects[k].pose.scale > state.objects[k].pose.scale);
  }
}

TEST_CASE("overlap guard: a step into a neighbour is backed off", "[growth]") {
  const Params params = fast_params();
  auto problem = box_problem(4.0, geometry::make_cube(1.0), 2, params);
  State old;
  old.objects.push_back({0, 0, {0.5, Mat3::Identity(), Vec3(-0.6, 0, 0)}});
  old.objects.push_back({1, 0, {0.5, Mat3::Identity(), Vec3(0.6, 0, 0)}});
  REQUIRE(intersection_free(*problem, old));
  State proposed = old;
  proposed.objects[0].pose.scale = 2.5;  // half-width 1.25 reaches past the neighbour's face at 0.35
  GuardStats gs;
  const State out = guard_step(*problem, old, proposed, 6, &gs);
  CHECK(gs.backed_off == 1);
  CHECK(out.objects[0].pose.scale > 0.5);
  CHECK(out.objects[0].pose.scale < 2.4);
  CHECK(out.objects[1].pose.scale == 0.5);
  CHECK(intersection_free(*problem, out));
  // A step that leaves the container is undone entirely when no fraction of it is safe.
  proposed = old;
  proposed.objects[1].pose.position = Vec3(10, 0, 0);
  const State out2 = guard_step(*problem, old, proposed, 3, &gs);
  CHECK(intersection_free(*problem, out2));
  CHECK(out2.objects[1].pose.position.x() < 2.0);
}


TEST_CASE("growth: a local step solves only the active objects and leaves far ones out", "[growth]") {
  const Params params = fast_params();
  // Four cubes in a row along x in a long box; only the first is active.
  const Vec3 h(4.0, 0.5, 0.5);
  auto pr = build_problem("box.off", geometry::make_box(-h, h), {{"object.off", geometry::make_cube(0.5), 4}}, params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  State state;
  for (int k = 0; k < 4; ++k) state.objects.push_back({k, 0, {0.3, Mat3::Identity(), Vec3(-3.0 + 2.0 * k, 0, 0)}});
  Observer observer;
  GrowthStepOptions all;
  all.barrier = 1.0;
  GrowthStats everything, local;
  grow_step(problem, state, all, params, observer, &everything);
  GrowthStepOptions first = all;
  first.active = {1, 0, 0, 0};
  const State out = grow_step(problem, state, first, params, observer, &local);
  CHECK(local.solved == 1);
  CHECK(out.objects[0].pose.scale > state.objects[0].pose.scale);
  for (int k = 1; k < 4; ++k) {
    CHECK(out.objects[k].pose.scale == state.objects[k].pose.scale);
    CHECK(out.objects[k].pose.position == state.objects[k].pose.position);
  }
  // The far cubes (2 and more apart) and the far wall stay out of the tetrahedralization.
  CHECK(local.points < everything.points / 2);
  CHECK(intersection_free(problem, out));
  // continuous_growth with the same mask grows only the first cube, to full size.
  const State grown = continuous_growth(problem, state, params, observer, -1.0, first.active);
  CHECK(grown.objects[0].pose.scale == 1.0);
  for (int k = 1; k < 4; ++k) CHECK(grown.objects[k].pose.scale == state.objects[k].pose.scale);
}

TEST_CASE("growth: a step that is stopped or interrupted leaves the state as it was and counts its work", "[growth]") {
  const Params params = fast_params();
  auto problem = box_problem(2.0, geometry::make_cube(1.0), 1, params);
  State state;
  state.objects.push_back({0, 0, {0.5, Mat3::Identity(), Vec3::Zero()}});
  GrowthStepOptions options;
  options.barrier = 1.0;

  Observer free_run;
  const State grown = grow_step(*problem, state, options, params, free_run);
  CHECK(grown.objects[0].pose.scale > 0.5);  // the control: an unhindered step grows
  CHECK(free_run.work() == kWorkPerGrowthStep);

  Observer cancelled;
  cancelled.cancel();
  const State kept = grow_step(*problem, state, options, params, cancelled);
  CHECK(kept.objects[0].pose.scale == 0.5);
  CHECK(kept.objects[0].pose.position == state.objects[0].pose.position);
  CHECK(cancelled.work() == 0);

  Observer at_limit;
  at_limit.set_work_limit(kWorkPerGrowthStep);
  at_limit.add_work(kWorkPerGrowthStep);
  CHECK(grow_step(*problem, state, options, params, at_limit).objects[0].pose.scale == 0.5);
  CHECK(at_limit.work() == kWorkPerGrowthStep);
}

TEST_CASE("nearby_surface_points at a pose are the placed mesh's nearby points, from the shape's rest surface",
          "[growth]") {
  // A sphere of 320 triangles (many nearby triangles, several directions)
  // turned, scaled and moved; points around it at several distances.
  const geometry::Mesh ball = geometry::make_sphere(0.3, 16, 10);
  Params params = fast_params();
  auto problem = box_problem(2.0, ball, 1, params);
  REQUIRE(problem->shapes[0].rest_surface);
  ObjectState o;
  o.shape = 0;
  o.pose.scale = 0.7;
  o.pose.rotation = axis_rotation(Vec3(1, 2, 3), 0.8);
  o.pose.position = Vec3(0.1, -0.2, 0.15);
  const geometry::PlacedMesh placed = placed_object(*problem, o);
  const geometry::MeshQuery direct(placed);
  geometry::Rng rng(5);
  int compared = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 x = o.pose.position + Vec3(geometry::uniform(rng, -0.35, 0.35), geometry::uniform(rng, -0.35, 0.35), geometry::uniform(rng, -0.35, 0.35));
    const double radius = 0.12;
    std::vector<Vec3> expected, got;
    direct.nearby_points(x, radius, 0.95, expected);
    nearby_surface_points(*problem, o, x, radius, 0.95, got);
    INFO("point " << k);
    REQUIRE(got.size() == expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) CHECK((got[i] - expected[i]).norm() < 1e-12);
    compared += static_cast<int>(got.size());
  }
  CHECK(compared > 200);  // most points see the surface, many in several directions
}
