#include "engine/combinatorial/relaxed_insertion.h"
#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/object_geometry.h"
#include "engine/pack.h"
#include "engine/validate.h"
#include "geometry/shapes.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

using test::cubes_in_unit_box;

namespace {

// The first `count` cells of the 2x2x2 lattice of cubes of side 0.46 in the unit box.
State lattice_cubes(int count) {
  State state;
  for (int k = 0; k < count; ++k) {
    ObjectState o;
    o.candidate = k;
    o.shape = 0;
    o.pose.position = Vec3::Constant(0.25) + 0.5 * Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    state.objects.push_back(o);
  }
  return state;
}

}  // namespace

TEST_CASE("insertion by relaxation: an eighth cube joins seven that leave too little room, certified", "[relax]") {
  // Cubes of side 0.46 in the unit box: the 2x2x2 lattice holds eight. Seven
  // sit on it but the one at (0, 1, 1) is pushed 0.07 into the empty corner
  // (1, 1, 1), which is then 0.45 wide there: the newcomer must push it back.
  const auto problem = cubes_in_unit_box(0.46, 8);
  REQUIRE(problem);
  State state;
  for (int k = 0; k < 7; ++k) {
    const Vec3 corner(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    ObjectState o;
    o.candidate = k;
    o.shape = 0;
    o.pose.position = Vec3::Constant(0.25) + 0.5 * corner;
    if (corner == Vec3(0, 1, 1)) o.pose.position.x() += 0.07;
    state.objects.push_back(o);
  }
  state.unplaced = {7};
  Params params;
  params.lod.edge_ratios = {};
  Observer observer;
  const State out = insert_by_relaxation(*problem, state, params, observer);
  REQUIRE(out.objects.size() == 8);
  CHECK(out.unplaced.empty());
  CHECK(count_full_size(out) == 8);
  std::vector<ValidateItem> items;
  for (const ObjectState& o : out.objects)
    items.push_back({&problem->shapes[0].mesh, o.pose.rigid(problem->shapes[0].centroid), problem->shapes[0].volume});
  CHECK(validate_items(problem->container, items, {}).certified);
}

TEST_CASE("insertion by relaxation leaves the state as it was when the newcomer cannot fit", "[relax]") {
  const auto problem = cubes_in_unit_box(0.6, 2);
  REQUIRE(problem);
  State state;
  ObjectState o;
  o.candidate = 0;
  o.shape = 0;
  o.pose.position = Vec3::Constant(0.5);
  state.objects.push_back(o);
  state.unplaced = {1};
  Params params;
  params.lod.edge_ratios = {};
  params.relax.attempts = 3;
  Observer observer;
  const State out = insert_by_relaxation(*problem, state, params, observer);
  REQUIRE(out.objects.size() == 1);
  CHECK(out.unplaced == std::vector<int>{1});
  CHECK(out.objects[0].candidate == 0);
  CHECK(out.objects[0].pose.scale == state.objects[0].pose.scale);
  CHECK(out.objects[0].pose.rotation == state.objects[0].pose.rotation);
  CHECK(out.objects[0].pose.position == state.objects[0].pose.position);
}

TEST_CASE("insertion by relaxation returns at once when time is up", "[relax]") {
  const auto problem = cubes_in_unit_box(0.46, 8);
  REQUIRE(problem);
  State state;
  state.unplaced = {0, 1, 2, 3, 4, 5, 6, 7};
  Params params;
  params.lod.edge_ratios = {};
  Observer observer;
  observer.set_time_limit(1e-9);
  const State out = insert_by_relaxation(*problem, state, params, observer);
  CHECK(out.objects.empty());
  CHECK(out.unplaced == state.unplaced);
}

TEST_CASE("an attempt's exact test takes only the objects the relaxation moved", "[relax]") {
  // Two cubes overlap; a third, movable too, sits far from both in a corner:
  // its gradient is zero, so it holds exactly still and needs no exact test.
  const auto problem = cubes_in_unit_box(0.3, 3);
  REQUIRE(problem);
  State state;
  for (int k = 0; k < 3; ++k) {
    ObjectState o;
    o.candidate = k;
    o.shape = 0;
    state.objects.push_back(o);
  }
  state.objects[0].pose.position = Vec3(0.3, 0.3, 0.5);
  state.objects[1].pose.position = Vec3(0.5, 0.32, 0.5);
  state.objects[2].pose.position = Vec3(0.8, 0.8, 0.8);
  const OverlapRelaxation relaxation(*problem, 24, 0.08, 0.01);
  const RelaxationResult r = relaxation.relax(state, {1, 1, 1}, 2000);
  REQUIRE(r.settled);
  CHECK(objects_moved(state, r.state, 1) == std::vector<char>{1, 1, 0});
  CHECK(r.state.objects[2].pose.position == state.objects[2].pose.position);
  // j counts as moved even where it held still.
  CHECK(objects_moved(state, state, 2) == std::vector<char>{0, 0, 1});
}

TEST_CASE("relaxation grids are built once for the turns of one problem and again when the margin changes",
          "[relax]") {
  const auto problem = cubes_in_unit_box(0.46, 8);
  REQUIRE(problem);
  Params params;
  params.lod.edge_ratios = {};
  Observer observer;
  RelaxationGrids grids;
  const OverlapRelaxation* first = grids.get(*problem, params, observer);
  REQUIRE(first);
  CHECK(grids.get(*problem, params, observer) == first);
  const double margin = first->margin();
  params.relax.margin *= 2.0;
  const OverlapRelaxation* wider = grids.get(*problem, params, observer);
  REQUIRE(wider);
  CHECK(wider->margin() == Approx(2.0 * margin));
}

TEST_CASE("insertion by relaxation with kept grids inserts as with its own", "[relax]") {
  const auto problem = cubes_in_unit_box(0.46, 8);
  REQUIRE(problem);
  State state = lattice_cubes(6);
  state.unplaced = {6, 7};
  Params params;
  params.lod.edge_ratios = {};
  Observer own_observer, kept_observer;
  RelaxationGrids grids;
  REQUIRE(grids.get(*problem, params, kept_observer));
  const State own = insert_by_relaxation(*problem, state, params, own_observer);
  const State kept = insert_by_relaxation(*problem, state, params, kept_observer, &grids);
  REQUIRE(kept.objects.size() == own.objects.size());
  CHECK(kept.objects.size() == 8);
  for (std::size_t i = 0; i < own.objects.size(); ++i) {
    CHECK(kept.objects[i].candidate == own.objects[i].candidate);
    CHECK(kept.objects[i].pose.position == own.objects[i].pose.position);
    CHECK(kept.objects[i].pose.rotation == own.objects[i].pose.rotation);
  }
}

TEST_CASE("an insertion attempt's detail names the newcomer's shape and the time it took", "[relax]") {
  // What `pack -v` shows per attempt: which shape it tried, and where its
  // wall time went (issue 11, session 14: the trace of the mixed scenes).
  auto problem = cubes_in_unit_box(0.46, 8);
  REQUIRE(problem);
  problem->shapes[0].source = "some/folder/cube.off";
  State state = lattice_cubes(7);
  state.unplaced = {7};
  Params params;
  params.lod.edge_ratios = {};
  struct Details : Observer {
    std::vector<std::string> seen;
    void on_progress(const Progress& p) override { seen.push_back(p.detail); }
  } observer;
  insert_by_relaxation(*problem, state, params, observer);
  REQUIRE_FALSE(observer.seen.empty());
  const std::string& detail = observer.seen.front();
  CHECK(detail.rfind("newcomer cube.off in a hole of radius ", 0) == 0);
  CHECK(detail.find(" s (exact test ") != std::string::npos);
}
