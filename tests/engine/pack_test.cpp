#include "engine/pack.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"
#include "support/arena_workers.h"

#include <catch2/catch.hpp>

#include <thread>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

std::unique_ptr<Problem> small_problem(const Params& params) {
  std::vector<ShapeInput> shapes;
  shapes.push_back({"cube.off", geometry::make_cube(0.3), 12});
  shapes.push_back({"ellipsoid.off", geometry::make_ellipsoid(0.2, 0.12, 0.1, 16, 8), 12});
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)), std::move(shapes),
                               params);
  REQUIRE(problem.ok());
  return std::move(problem.value());
}

Params fast_params() {
  Params params;
  params.growth.iterations_per_barrier = 2;
  params.fill.max_rounds = 1;  // one hole-filling round keeps the suite fast
  params.seed = 5;
  return params;
}

}  // namespace

TEST_CASE("pack returns a certified layout of full-size objects", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer observer;
  const PackResult result = pack(*problem, params, observer);
  REQUIRE(result.certificate.certified);
  CHECK(!result.state.objects.empty());
  CHECK(result.state.objects.size() + result.state.unplaced.size() == problem->candidates.size());
  for (const ObjectState& o : result.state.objects) CHECK(o.pose.scale == 1.0);
  // Independent re-check of the written arithmetic.
  const ValidationReport again = validate_items(problem->container, validate_items_of(*problem, result.state), {});
  CHECK(again.certified);
  CHECK(again.coverage == Approx(coverage(*problem, result.state)));
  const std::vector<std::string> names = {"initial placement", "continuous growth", "regrow", "enlargement", "replacement", "relaxation", "hole filling", "finish"};
  REQUIRE(result.stages.size() == names.size());
  for (size_t i = 0; i < names.size(); ++i) CHECK(result.stages[i].name == names[i]);
}

TEST_CASE("pack is deterministic for a seed", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer first_observer, second_observer;
  const PackResult a = pack(*problem, params, first_observer);
  const PackResult b = pack(*problem, params, second_observer);
  REQUIRE(a.state.objects.size() == b.state.objects.size());
  for (size_t i = 0; i < a.state.objects.size(); ++i) {
    CHECK(a.state.objects[i].candidate == b.state.objects[i].candidate);
    CHECK(a.state.objects[i].pose.position == b.state.objects[i].pose.position);
    CHECK(a.state.objects[i].pose.rotation == b.state.objects[i].pose.rotation);
  }
}

TEST_CASE("a time limit stops early with a certified layout", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer observer;
  observer.set_time_limit(1e-9);
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.stopped_early);
  CHECK(result.certificate.certified);
}

TEST_CASE("params.threads bounds every parallel loop of pack", "[pack]") {
  Params params = fast_params();
  auto problem = small_problem(params);
  if (std::thread::hardware_concurrency() > 1) {  // the control: without a bound, workers join in
    test::DefaultArenaWorkers workers;
    Observer observer;
    pack(*problem, params, observer);
    CHECK(workers.entries() > 0);
  }
  params.threads = 1;
  test::DefaultArenaWorkers workers;
  Observer observer;
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.certificate.certified);
  CHECK(workers.entries() == 0);
}
