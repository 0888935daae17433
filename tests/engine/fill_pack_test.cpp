#include "engine/fill/deposit.h"
#include "engine/fill/fill_pack.h"
#include "engine/fill/placed_scene.h"
#include "engine/fill/settle.h"
#include "engine/object_geometry.h"
#include "engine/pack.h"
#include "geometry/shapes.h"
#include "support/exact_check.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

// `ellipsoids` small ellipsoids (volume 5.9e-4 each, convex) and `cubes`
// cubes of side 0.06 in the unit box: sparse and convex, so growth's
// selection takes every candidate (r = 0.4 of the box).
std::unique_ptr<Problem> small_objects(int ellipsoids, int cubes) {
  std::vector<ShapeInput> shapes;
  shapes.push_back({"ellipsoid.off", geometry::make_ellipsoid(0.07, 0.05, 0.04, 12, 6), ellipsoids});
  if (cubes > 0) shapes.push_back({"cube.off", geometry::make_cube(0.06), cubes});
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)), std::move(shapes),
                          test::box_scene_params());
  REQUIRE(pr.ok());
  return std::move(pr.value());
}

}  // namespace

TEST_CASE("the scene rule packs a large scene by fill and a small one by growth", "[fill_pack]") {
  Params params = test::box_scene_params();
  const auto large = small_objects(150, 0);
  const PipelineChoice big = choose_pipeline(*large, params);
  CHECK(big.growth_selection == 150);
  CHECK(big.growth_selection > kFillPipelineSelection);
  CHECK(big.pipeline == Pipeline::kFill);
  CHECK(big.chosen_by_scene);

  // Few objects: fill when every shape is solid (ellipsoids, 1.0), growth
  // when one is not (a thin torus keeps less than half its convex hull).
  const auto small = small_objects(20, 0);
  const PipelineChoice few = choose_pipeline(*small, params);
  CHECK(few.growth_selection == 20);
  CHECK(few.least_solidity > kFillPipelineSolidity);
  CHECK(few.pipeline == Pipeline::kFill);
  std::vector<ShapeInput> tori;
  tori.push_back({"torus.off", geometry::make_torus(0.1, 0.02, 24, 12), 20});
  auto torus_problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                                     std::move(tori), test::box_scene_params());
  REQUIRE(torus_problem.ok());
  const PipelineChoice hollow = choose_pipeline(*torus_problem.value(), params);
  CHECK(hollow.least_solidity < kFillPipelineSolidity);
  CHECK(hollow.pipeline == Pipeline::kGrowth);

  params.pipeline = 1;  // --pipeline 1 asks for growth whatever the scene
  const PipelineChoice asked = choose_pipeline(*large, params);
  CHECK(asked.pipeline == Pipeline::kGrowth);
  CHECK_FALSE(asked.chosen_by_scene);
  params.pipeline = 2;
  CHECK(choose_pipeline(*small, params).pipeline == Pipeline::kFill);
}

TEST_CASE("settling: a cube above the floor falls to rest on it", "[fill_pack]") {
  const auto problem = test::cubes_in_unit_box(0.2, 1);
  REQUIRE(problem);
  PlacedScene scene(*problem, 0.4);
  ObjectState cube;
  cube.candidate = 0;
  cube.shape = 0;
  cube.pose.position = Vec3(0.5, 0.5, 0.8);
  Observer observer;
  geometry::Rng rng(1);
  const ObjectState rest = settle(*problem, scene, cube, {}, SettleParams{}, rng, observer);
  // The cube's half side is 0.1: resting on the floor, its centre is within
  // the last step (0.01 radii) and the clearance of z = 0.1.
  CHECK(rest.pose.position.z() < 0.1 + 0.01 * problem->shapes[0].radius + 1e-6);
  CHECK(rest.pose.position.z() > 0.1);
  CHECK(scene.is_free(rest));
  CHECK(observer.work() > 0);
}

TEST_CASE("deposition lands objects low: 60 small ellipsoids all rest near the floor", "[fill_pack]") {
  const auto problem = small_objects(60, 0);
  State empty;
  for (int c = 0; c < 60; ++c) empty.unplaced.push_back(c);
  Observer observer;
  DepositParams params;
  int reports = 0;
  const State out = deposit(*problem, empty, params, observer, [&](const DepositProgress&) { ++reports; });
  REQUIRE(out.objects.size() == 60);
  CHECK(out.unplaced.empty());
  CHECK(reports == 60);
  // 60 small ellipsoids cover less than a layer of the floor (lying flat, each
  // about 0.14 x 0.1): every one rests low.
  for (const ObjectState& o : out.objects) CHECK(o.pose.position.z() < 0.25);
  std::vector<test::ExactItem> items;
  for (const ObjectState& o : out.objects)
    items.push_back({&problem->shapes[o.shape].mesh, o.pose.rigid(problem->shapes[o.shape].centroid)});
  CHECK(test::exact_check(problem->container, items).clean());
}

TEST_CASE("the fill pipeline packs a large-like scene at full size, certified", "[fill_pack]") {
  // Fewer objects than the rule's threshold, to keep the test short: --pipeline 2 asks for fill.
  const auto problem = small_objects(40, 12);
  Params params = test::box_scene_params();
  params.pipeline = 2;
  params.threads = 2;
  Observer observer;
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.pipeline.pipeline == Pipeline::kFill);
  REQUIRE(!result.stages.empty());
  CHECK(result.stages.front().name == "deposition");
  CHECK(result.certificate.certified);
  CHECK(result.dropped_by_certificate == 0);
  CHECK(result.below_full_size == 0);
  // 52 objects of 3 % of the box: they all go in.
  CHECK(result.state.objects.size() == 52);
  // Every stage only adds objects.
  for (const StageRecord& s : result.stages) CHECK(s.full_size_after >= s.full_size_before);
  std::vector<test::ExactItem> items;
  for (const ObjectState& o : result.state.objects)
    items.push_back({&problem->shapes[o.shape].mesh, o.pose.rigid(problem->shapes[o.shape].centroid)});
  CHECK(test::exact_check(problem->container, items).clean());
}

TEST_CASE("the fill pipeline stopped by a work limit returns what it placed, certified", "[fill_pack]") {
  const auto problem = small_objects(110, 0);
  Params params = test::box_scene_params();
  params.threads = 1;
  Observer observer;
  observer.set_work_limit(8000);
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.pipeline.pipeline == Pipeline::kFill);  // chosen by the scene: 110 selected
  CHECK(result.stop_reason == StopReason::kWorkLimit);
  CHECK(result.certificate.certified);
  CHECK(result.state.objects.size() > 0);
  CHECK(result.state.objects.size() < 110);
  CHECK(result.state.objects.size() + result.state.unplaced.size() == 110);
}

using test::CheckpointRecorder;

TEST_CASE("the fill pipeline checkpoints only more objects, each certified, and certifies the result in full",
          "[fill_pack][checkpoint]") {
  // More cubes than the box takes (61 % of its volume): the settling rounds run.
  std::vector<ShapeInput> shapes;
  shapes.push_back({"cube.off", geometry::make_cube(0.16), 150});
  auto pr = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)), std::move(shapes),
                          test::box_scene_params());
  REQUIRE(pr.ok());
  const Problem& problem = *pr.value();
  Params params = test::box_scene_params();
  params.pipeline = 2;
  params.threads = 2;
  CheckpointRecorder observer;
  observer.set_work_limit(40000);
  const PackResult result = pack(problem, params, observer);
  bool settled = false;
  for (const StageRecord& s : result.stages) settled |= s.name.rfind("settling", 0) == 0;
  CHECK(settled);
  REQUIRE(observer.checkpoints.size() >= 2);
  CHECK(result.checkpoints == static_cast<int>(observer.checkpoints.size()));
  // A settling stage moves objects without adding any: no checkpoint for it.
  for (std::size_t k = 1; k < observer.checkpoints.size(); ++k)
    CHECK(observer.checkpoints[k].objects.size() > observer.checkpoints[k - 1].objects.size());
  ValidateOptions options;
  options.clearance = problem.clearance;
  options.check_rotation = true;
  // Each checkpoint was certified against the one before (only what changed
  // tested); each passes the full check.
  for (const State& c : observer.checkpoints)
    CHECK(validate_items(problem.container, validate_items_of(problem, c), options).certified);
  // The result's certificate is the full check (min clearance over every pair).
  const ValidationReport full = validate_items(problem.container, validate_items_of(problem, result.state), options);
  CHECK(full.certified);
  CHECK(result.certificate.certified);
  CHECK(result.certificate.min_clearance == full.min_clearance);
}

TEST_CASE("the fill pipeline hands the budget to insertion by relaxation once a round adds few objects",
          "[fill_pack]") {
  // 60 cubes of side 0.2 in the unit box (48 % of it; 64 fit in a lattice):
  // the settling and fill rounds reach 54, their last adding 4, and
  // relaxation, moving the newcomer's neighbours, puts in the other 6.
  const auto problem = test::cubes_in_unit_box(0.2, 60);
  REQUIRE(problem);
  Params params = test::box_scene_params();
  params.pipeline = 2;
  params.threads = 1;
  Observer observer;
  observer.set_work_limit(40000);
  const PackResult result = pack(*problem, params, observer);
  std::string stages;  // for a failure's message
  for (const StageRecord& s : result.stages)
    stages += s.name + ": " + std::to_string(s.full_size_before) + " -> " + std::to_string(s.full_size_after) + "; ";
  INFO(stages);
  REQUIRE(result.stages.size() >= 3);
  // The stages: ..., fill N, relaxation, finish (and checkpoints).
  auto relaxation = std::find_if(result.stages.begin(), result.stages.end(),
                                 [](const StageRecord& s) { return s.name == "relaxation"; });
  REQUIRE(relaxation != result.stages.end());
  REQUIRE(relaxation != result.stages.begin());
  const StageRecord& last_fill = *(relaxation - 1);
  CHECK(last_fill.name.rfind("fill", 0) == 0);
  CHECK(last_fill.full_size_after - (relaxation - 2)->full_size_before < 5);
  CHECK(relaxation->full_size_after > relaxation->full_size_before);
  CHECK(result.certificate.certified);
  CHECK(result.dropped_by_certificate == 0);
  std::vector<test::ExactItem> items;
  for (const ObjectState& o : result.state.objects)
    items.push_back({&problem->shapes[o.shape].mesh, o.pose.rigid(problem->shapes[o.shape].centroid)});
  CHECK(test::exact_check(problem->container, items).clean());
}

TEST_CASE("the fill pipeline's relaxation goes on in turns after a settling round while turns add objects",
          "[fill_pack]") {
  // Turns that add 3, 1, then nothing: the stages run relaxation, a settling
  // round, relaxation 2, a settling round, relaxation 3, and end there.
  State state;
  state.unplaced = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<std::string> names;
  const StageRunner stage = [&](const char* name, const std::function<State()>& run) {
    names.push_back(name);
    state = run();
  };
  const std::vector<int> adds = {3, 1, 0, 5};
  int turns = 0;
  auto relax = [&] {
    State next = state;
    for (int k = 0; k < adds[turns] && !next.unplaced.empty(); ++k) {
      next.objects.push_back({next.unplaced.front(), 0, {}});
      next.unplaced.erase(next.unplaced.begin());
    }
    ++turns;
    return next;
  };
  std::vector<int> settled;
  auto settle = [&](int turn) {
    settled.push_back(turn);
    return state;
  };
  const Observer observer;
  relaxation_turns(state, observer, stage, relax, settle);
  CHECK(names == std::vector<std::string>{"relaxation", "settling after relaxation", "relaxation 2",
                                          "settling after relaxation 2", "relaxation 3"});
  CHECK(settled == std::vector<int>{1, 2});
  CHECK(state.objects.size() == 4);

  SECTION("no turn after the candidates run out") {
    state = State{};
    state.unplaced = {0, 1};
    names.clear();
    turns = 0;
    relaxation_turns(state, observer, stage, relax, settle);
    CHECK(names == std::vector<std::string>{"relaxation"});
    CHECK(state.unplaced.empty());
  }
}
