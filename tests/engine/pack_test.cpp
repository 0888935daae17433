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

namespace {

// Keeps every checkpoint the driver hands over.
class CheckpointRecorder : public Observer {
 public:
  bool wants_checkpoints() const override { return true; }
  void on_checkpoint(const State& state) override { checkpoints.push_back(state); }
  std::vector<State> checkpoints;
};

bool same_layout(const State& a, const State& b) {
  if (a.objects.size() != b.objects.size() || a.unplaced != b.unplaced) return false;
  for (std::size_t i = 0; i < a.objects.size(); ++i)
    if (a.objects[i].candidate != b.objects[i].candidate || a.objects[i].pose.position != b.objects[i].pose.position ||
        a.objects[i].pose.rotation != b.objects[i].pose.rotation || a.objects[i].pose.scale != b.objects[i].pose.scale)
      return false;
  return true;
}

}  // namespace

TEST_CASE("a cancel before the start leaves every candidate unplaced, certified", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer observer;
  observer.cancel();
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.stop_reason == StopReason::kCancelled);
  CHECK(result.certificate.certified);
  CHECK(result.state.objects.empty());
  CHECK(result.state.unplaced.size() == problem->candidates.size());
  CHECK(result.work == 0);
}

TEST_CASE("checkpoints are certified full-size states and the last one is the result", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  CheckpointRecorder observer;
  const PackResult result = pack(*problem, params, observer);
  REQUIRE(!observer.checkpoints.empty());
  CHECK(result.checkpoints == static_cast<int>(observer.checkpoints.size()));
  for (const State& c : observer.checkpoints) {
    CHECK(!c.objects.empty());
    for (const ObjectState& o : c.objects) CHECK(o.pose.scale == 1.0);
    CHECK(c.objects.size() + c.unplaced.size() == problem->candidates.size());
    CHECK(validate_items(problem->container, validate_items_of(*problem, c), {}).certified);
  }
  for (std::size_t k = 1; k < observer.checkpoints.size(); ++k)
    CHECK_FALSE(same_layout(observer.checkpoints[k - 1], observer.checkpoints[k]));  // only changes are handed over
  // The finish did not change the last stage's objects here, so the result is the last checkpoint.
  CHECK(same_layout(result.state, observer.checkpoints.back()));
  CHECK(result.stages.back().name == "checkpoints");
}

TEST_CASE("a work limit ends the run at the same point every time", "[pack]") {
  Params params = fast_params();
  params.fill.max_rounds = 0;  // hole filling until the budget ends it
  auto problem = small_problem(params);
  Observer unlimited;
  const PackResult full = pack(*problem, params, unlimited);
  const long long limit = full.work / 2;
  REQUIRE(limit > 0);
  std::vector<PackResult> runs;
  for (int k = 0; k < 2; ++k) {
    Observer observer;
    observer.set_work_limit(limit);
    runs.push_back(pack(*problem, params, observer));
  }
  for (const PackResult& r : runs) {
    CHECK(r.stop_reason == StopReason::kWorkLimit);
    CHECK(r.certificate.certified);
    // The limit is met at a safe point: one step or relaxation may finish past it.
    CHECK(r.work >= limit);
  }
  CHECK(runs[0].work == runs[1].work);
  CHECK(same_layout(runs[0].state, runs[1].state));
}

TEST_CASE("params.threads bounds every parallel loop of pack", "[pack]") {
  Params params = fast_params();
  auto problem = small_problem(params);
  // A work limit keeps both runs short (growth steps, the stop and the finish run).
  const long long kWork = 300;
  if (std::thread::hardware_concurrency() > 1) {  // the control: without a bound, workers join in
    test::DefaultArenaWorkers workers;
    Observer observer;
    observer.set_work_limit(kWork);
    pack(*problem, params, observer);
    CHECK(workers.entries() > 0);
  }
  params.threads = 1;
  test::DefaultArenaWorkers workers;
  Observer observer;
  observer.set_work_limit(kWork);
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.certificate.certified);
  CHECK(workers.entries() == 0);
}
