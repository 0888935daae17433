#include "engine/combinatorial/feasibility.h"
#include "engine/combinatorial/hole_detection.h"
#include "engine/combinatorial/hole_filling.h"
#include "engine/object_geometry.h"
#include "geometry/random.h"
#include "geometry/shapes.h"
#include "vdb/free_space.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {


// The big cube in the corner [0, 0.5]³: the largest empty ball is centred on
// the diagonal at c = (1 + √3/2)/(1 + √3) ≈ 0.683, radius 1 − c ≈ 0.317.
State corner_cube() {
  State one;
  one.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.25)}});
  return one;
}
constexpr double kCornerHole = 1.0 - (1.0 + 0.8660254037844386) / (1.0 + 1.7320508075688772);

struct Recorder : Observer {
  std::vector<std::string> messages;
  void on_message(const std::string& m) override { messages.push_back(m); }
};

}  // namespace

TEST_CASE("hole detectors: each finds the known empty ball beside a corner cube, with exact radii", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.2, 1);
  REQUIRE(problem);
  const State one = corner_cube();
  const ExactFreeSpace exact(*problem, one);
  Params params;
  for (int detector : {kHoleProbes, kHoleField, kHoleDelaunay}) {
    INFO("detector " << detector);
    params.fill.hole_detector = detector;
    HoleFinder finder(*problem, params);
    const std::vector<Hole> holes = finder.find(one, 1, 0.05, 5);
    REQUIRE(!holes.empty());
    CHECK(holes.front().radius == Approx(kCornerHole).margin(0.02));
    CHECK((holes.front().centre - Vec3::Constant(1.0 - kCornerHole)).norm() < 0.08);
    for (const Hole& h : holes) CHECK(h.radius == Approx(exact.radius(h.centre)).margin(1e-12));
    for (std::size_t a = 0; a < holes.size(); ++a)
      for (std::size_t b = a + 1; b < holes.size(); ++b)
        CHECK((holes[a].centre - holes[b].centre).norm() >= holes[a].radius + holes[b].radius);
  }
}

TEST_CASE("exact free space: radii are the distances to the placed meshes, for turned and scaled objects", "[fill]") {
  // Two spheres of 320 triangles, turned and scaled, in the unit box: the
  // radius at a point outside both is the least of the distances to their
  // placed meshes and to the wall; 0 inside either.
  Params params = test::box_scene_params();
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                          {{"ball.off", geometry::make_sphere(0.2, 16, 10), 2}}, params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  State state;
  state.objects.push_back({0, 0, {0.8, Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix(), Vec3(0.3, 0.3, 0.4)}});
  state.objects.push_back({1, 0, {0.6, Eigen::AngleAxisd(2.1, Vec3(-1, 0, 2).normalized()).toRotationMatrix(), Vec3(0.7, 0.65, 0.6)}});
  std::vector<geometry::PlacedMesh> placed;
  for (const ObjectState& o : state.objects) placed.push_back(placed_object(problem, o));
  const geometry::MeshQuery q0(placed[0]), q1(placed[1]);
  const ExactFreeSpace exact(problem, state);
  geometry::Rng rng(11);
  int inside = 0, outside = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec3 x(geometry::uniform(rng, 0.02, 0.98), geometry::uniform(rng, 0.02, 0.98), geometry::uniform(rng, 0.02, 0.98));
    INFO("point " << k);
    if (q0.side(x) != geometry::Side::kOutside || q1.side(x) != geometry::Side::kOutside) {
      CHECK(exact.radius(x) == 0.0);
      ++inside;
      continue;
    }
    const double expected = std::min({problem.container_query->distance(x), q0.distance(x), q1.distance(x)});
    CHECK(exact.radius(x) == Approx(expected).margin(1e-12));
    ++outside;
  }
  CHECK(inside > 10);
  CHECK(outside > 100);
}

TEST_CASE("free-space tracker: after objects move, come and go, its field equals one built anew", "[fill]") {
  auto problem = test::box_with_cubes(0.4, 0.2, 3);
  REQUIRE(problem);
  Params params;
  State a;
  a.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.25)}});
  a.objects.push_back({1, 1, {1.0, geometry::Mat3::Identity(), Vec3(0.8, 0.2, 0.2)}});
  a.objects.push_back({2, 1, {0.7, geometry::Mat3::Identity(), Vec3(0.2, 0.8, 0.2)}});
  State b = a;
  b.objects[0].pose.position = Vec3(0.7, 0.7, 0.7);                 // moved
  b.objects.erase(b.objects.begin() + 1);                            // gone
  b.objects.push_back({3, 1, {1.0, geometry::Mat3::Identity(), Vec3(0.2, 0.2, 0.8)}});  // came
  FreeSpaceTracker kept(*problem, params), fresh(*problem, params);
  kept.sync(a);
  const vdb::FreeSpaceField& k = kept.sync(b);
  const vdb::FreeSpaceField& f = fresh.sync(b);
  CHECK(k.instances() == 3);
  geometry::Rng rng(4);
  int differ = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 p(geometry::uniform01(rng), geometry::uniform01(rng), geometry::uniform01(rng));
    differ += k.distance(p) != f.distance(p);
  }
  CHECK(differ == 0);
}

TEST_CASE("feasibility screen: a shape whose inscribed ball exceeds the hole is rejected, a small one may fit", "[fill]") {
  auto problem = test::box_with_cubes(0.5, 0.2, 1);
  REQUIRE(problem);
  const State one = corner_cube();
  Params params;
  HoleFinder finder(*problem, params);
  const vdb::FreeSpaceField& field = finder.field(one);
  const FeasibilityScreen screen(*problem, finder.tracker());
  const Hole hole{Vec3::Constant(1.0 - kCornerHole), kCornerHole};
  geometry::Rng rng(1);
  CHECK(screen.check(field, 1, hole, rng) == Feasibility::kMayFit);
  CHECK(screen.best_overlap(field, 1, hole, rng) == 0.0);
  // A hole of half the cube's inscribed radius cannot take it.
  const Hole small{Vec3::Constant(1.0 - kCornerHole), 0.1};
  CHECK(screen.check(field, 0, small, rng) == Feasibility::kInscribedTooLarge);
  // Centred on the corner cube, every turn of the big cube overlaps it by more than half.
  const Hole occupied{Vec3::Constant(0.25), 0.5};
  CHECK(screen.best_overlap(field, 0, occupied, rng) > 0.5);
  CHECK(screen.check(field, 0, occupied, rng) == Feasibility::kOverlapTooLarge);
}

TEST_CASE("hole filling: an object that cannot fit any hole is rejected by the screen without a trial", "[fill]") {
  // A 0.55 cube in the corner leaves one hole of radius ≈ 0.285; a 0.9 cube
  // (inscribed radius 0.45, volume radius 0.56) passes hole filling's size
  // rule there (volume radius ≤ 2× the hole's) but would have to reach 0.78
  // alone, where its inscribed ball (0.35) exceeds the hole.
  Params params;
  params.lod.edge_ratios = {};
  params.fill.field_voxels = 24;  // h ≈ 0.02: the field's error (≈ 0.037) leaves the verdict clear
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                          {{"big.off", geometry::make_cube(0.55), 1}, {"huge.off", geometry::make_cube(0.9), 1}}, params);
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  State state;
  state.objects.push_back({0, 0, {1.0, geometry::Mat3::Identity(), Vec3::Constant(0.275)}});
  state.unplaced = {1};
  params.fill.max_rounds = 1;
  params.fill.compaction_steps = 0;
  Recorder observer;
  ScreenCounts counts;
  const State out = fill_holes(problem, state, params, observer, std::nullopt, &counts);
  CHECK(out.objects.size() == 1);
  // The counts the caller gets (pack's report.json) are the ones printed.
  CHECK(counts.pairs_checked >= 1);
  CHECK(counts.pairs_rejected == counts.pairs_checked);
  CHECK(counts.trials_saved >= 1);
  CHECK(counts.trials_made == 0);
  bool reported = false;
  for (const std::string& m : observer.messages) {
    INFO(m);
    if (m.find("feasibility screen") == std::string::npos) continue;
    reported = true;
    CHECK(m.find(" 0 trials made") != std::string::npos);
    CHECK(m.find("saved 0 ") == std::string::npos);
  }
  CHECK(reported);
  // Without the screen the same hole costs a trial.
  params.fill.screen = 0;
  Recorder unscreened;
  ScreenCounts off;
  fill_holes(problem, state, params, unscreened, std::nullopt, &off);
  CHECK(off.pairs_checked == 0);
  CHECK(off.trials_saved == 0);
  CHECK(off.trials_made == 1);
  bool tried = false;
  for (const std::string& m : unscreened.messages) tried |= m.find(", 1 trials made") != std::string::npos;
  CHECK(tried);
}
