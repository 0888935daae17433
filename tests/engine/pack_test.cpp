#include "engine/pack.h"
#include "engine/layout_io.h"
#include "engine/object_geometry.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/arena_workers.h"
#include "support/exact_check.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <thread>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

constexpr int kCubes = 12, kEllipsoids = 12;

geometry::Mesh ellipsoid() { return geometry::make_ellipsoid(0.2, 0.12, 0.1, 16, 8); }

// Shape 0: cubes of side 0.3; shape 1: ellipsoids; in the unit box (volume 1).
std::unique_ptr<Problem> small_problem(const Params& params) {
  std::vector<ShapeInput> shapes;
  shapes.push_back({"cube.off", geometry::make_cube(0.3), kCubes});
  shapes.push_back({"ellipsoid.off", ellipsoid(), kEllipsoids});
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
  params.pipeline = 1;  // these tests are of the growth path (the scene rule would fill solid scenes)
  return params;
}

// The layout of `state` written as `ipack pack` writes it: the meshes as OFF
// (17 digits, read back bit for bit) and every item at R·v + (p − R·c0).
std::string write_layout_of(const Problem& problem, const State& state, const test::TempDir& dir) {
  REQUIRE(geometry::write_mesh(dir.file(problem.container_source), problem.container).ok());
  for (const Shape& shape : problem.shapes) REQUIRE(geometry::write_mesh(dir.file(shape.source), shape.mesh).ok());
  Layout layout;
  layout.container_mesh = problem.container_source;
  int id = 0;
  for (const ObjectState& o : state.objects) {
    const Shape& shape = problem.shapes[o.shape];
    layout.items.push_back({id++, shape.source, o.pose.rigid(shape.centroid)});
  }
  const std::string path = dir.file("layout.json");
  REQUIRE(write_layout(path, layout).ok());
  return path;
}

// The layout file read back and checked by the brute-force certifier of
// tests/support, which shares no code with engine/validate.
test::ExactVerdict exact_check_of_file(const std::string& path) {
  auto layout = read_layout(path);
  REQUIRE(layout.ok());
  auto container = geometry::read_mesh(resolve_relative(path, layout->container_mesh));
  REQUIRE(container.ok());
  std::map<std::string, geometry::Mesh> meshes;
  for (const LayoutItem& it : layout->items) {
    if (meshes.count(it.mesh)) continue;
    auto mesh = geometry::read_mesh(resolve_relative(path, it.mesh));
    REQUIRE(mesh.ok());
    meshes.emplace(it.mesh, std::move(mesh.value()));
  }
  std::vector<test::ExactItem> items;
  for (const LayoutItem& it : layout->items) items.push_back({&meshes.at(it.mesh), it.pose});
  return test::exact_check(*container, items);
}

std::string lines(const std::vector<std::string>& defects) {
  std::string out;
  for (const std::string& d : defects) out += d + "\n";
  return out;
}

}  // namespace

TEST_CASE("pack returns a certified layout of full-size objects", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer observer;
  const PackResult result = pack(*problem, params, observer);
  REQUIRE(result.state.objects.size() >= 20);  // all 24 at this seed

  // Every candidate is either placed or unplaced, once.
  std::vector<int> times(problem->candidates.size(), 0);
  for (const ObjectState& o : result.state.objects) ++times.at(o.candidate);
  for (int c : result.state.unplaced) ++times.at(c);
  CHECK(std::count(times.begin(), times.end(), 1) == int(times.size()));

  // Full size: each object kept is one that growth brought to scale 1, where growth left it;
  // each one growth left smaller is unplaced.
  int below = 0;
  for (const ObjectState& g : result.grown.objects) {
    const auto kept = std::find_if(result.state.objects.begin(), result.state.objects.end(),
                                   [&](const ObjectState& o) { return o.candidate == g.candidate; });
    if (g.pose.scale < 1.0) {
      ++below;
      CHECK(kept == result.state.objects.end());
    } else if (kept != result.state.objects.end()) {
      CHECK(kept->pose.position == g.pose.position);
      CHECK(kept->pose.rotation == g.pose.rotation);
    }
  }
  CHECK(below == result.below_full_size);
  CHECK(result.state.objects.size() + result.dropped_by_certificate + below == result.grown.objects.size());

  // Coverage: the placed objects' volumes over the unit box's, counted here from the shapes.
  int cubes = 0;
  for (const ObjectState& o : result.state.objects) cubes += problem->candidates[o.candidate] == 0;
  const int ellipsoids = int(result.state.objects.size()) - cubes;
  CHECK(result.certificate.coverage == Approx(cubes * 0.027 + ellipsoids * geometry::signed_volume(ellipsoid())));

  // The certificate, checked independently on the layout file as written: by a
  // brute-force exact check and by the `ipack validate` command.
  const test::TempDir dir("pack_test");
  const std::string path = write_layout_of(*problem, result.state, dir);
  const test::ExactVerdict exact = exact_check_of_file(path);
  INFO(lines(exact.defects));
  CHECK(exact.clean());
  const test::CliRun validate = test::run_ipack("validate " + path);
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
  // Both can fail: the same layout with item 1 moved onto item 0 is refused by both.
  State planted = result.state;
  planted.objects[1].pose.position = planted.objects[0].pose.position;
  const std::string bad = write_layout_of(*problem, planted, dir);
  CHECK_FALSE(exact_check_of_file(bad).clean());
  CHECK(test::run_ipack("validate " + bad).exit_code == 1);

  // The fixed stages, then the insertion turns (relaxation and hole filling,
  // "relaxation 2", ... while they gain; no budget, so no tail), then the finish.
  const std::vector<std::string> names = {"initial placement", "continuous growth", "regrow", "swapping", "enlargement", "replacement", "relaxation", "hole filling"};
  REQUIRE(result.stages.size() >= names.size() + 1);
  for (size_t i = 0; i < names.size(); ++i) CHECK(result.stages[i].name == names[i]);
  for (size_t i = names.size(); i + 1 < result.stages.size(); ++i) {
    INFO(result.stages[i].name);
    CHECK((result.stages[i].name.rfind("relaxation ", 0) == 0 || result.stages[i].name.rfind("hole filling ", 0) == 0));
  }
  CHECK(result.stages.back().name == "finish");
  // Each stage starts where the one before ended, and the finish ends with
  // what was certified.
  CHECK(result.stages.front().full_size_before == 0);
  for (size_t i = 1; i < result.stages.size(); ++i) {
    INFO(result.stages[i].name);
    CHECK(result.stages[i].full_size_before == result.stages[i - 1].full_size_after);
    CHECK(result.stages[i].full_size_coverage_before == result.stages[i - 1].full_size_coverage_after);
    CHECK(result.stages[i].coverage_before == result.stages[i - 1].coverage_after);
  }
  CHECK(result.stages.back().full_size_after == int(result.state.objects.size()));
  CHECK(result.stages.back().full_size_coverage_after == Approx(result.certificate.coverage));
  CHECK(result.stages[1].full_size_after > 0);  // growth brought objects to full size
}

TEST_CASE("pack is deterministic for a seed", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer first_observer, second_observer;
  const PackResult a = pack(*problem, params, first_observer);
  const PackResult b = pack(*problem, params, second_observer);
  REQUIRE(!a.state.objects.empty());
  REQUIRE(a.state.objects.size() == b.state.objects.size());
  CHECK(a.state.unplaced == b.state.unplaced);
  for (size_t i = 0; i < a.state.objects.size(); ++i) {
    CHECK(a.state.objects[i].candidate == b.state.objects[i].candidate);
    CHECK(a.state.objects[i].pose.position == b.state.objects[i].pose.position);
    CHECK(a.state.objects[i].pose.rotation == b.state.objects[i].pose.rotation);
  }
}

TEST_CASE("a time limit already past stops the run early", "[pack]") {
  const Params params = fast_params();
  auto problem = small_problem(params);
  Observer observer;
  observer.set_time_limit(1e-9);
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.stopped_early);
}

TEST_CASE("a run cancelled midway returns the objects at full size by then, certified", "[pack]") {
  // Cancels once growth reports `n` objects at full size.
  struct CancelAtFullSize : Observer {
    int n = 6;
    void on_progress(const Progress& p) override {
      if (p.full_size >= n) cancel();
    }
  } observer;
  const Params params = fast_params();
  auto problem = small_problem(params);
  const PackResult result = pack(*problem, params, observer);
  CHECK(result.stopped_early);
  REQUIRE(int(result.state.objects.size()) >= observer.n - result.dropped_by_certificate);
  CHECK(result.state.objects.size() < problem->candidates.size());
  const test::TempDir dir("pack_cancel_test");
  const test::ExactVerdict exact = exact_check_of_file(write_layout_of(*problem, result.state, dir));
  INFO(lines(exact.defects));
  CHECK(exact.clean());
}

namespace {

using test::CheckpointRecorder;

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
    // On a loaded machine the workers may not wake within one short run:
    // the control gets up to ten runs (the bounded run below gets one).
    // Three were too few under `ctest -j2` once checkpoints certified only
    // what changed (less parallel work per run; session 14).
    test::DefaultArenaWorkers workers;
    for (int run = 0; run < 10 && workers.entries() == 0; ++run) {
      Observer observer;
      observer.set_work_limit(kWork);
      pack(*problem, params, observer);
    }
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

TEST_CASE("a shape above the solver's vertex cap is solved on a proxy and certified on the original", "[pack]") {
  Params params = fast_params();
  params.lod.max_solver_vertices = 100;
  const geometry::Mesh fine = geometry::make_sphere(0.2, 32, 16);  // 32·15 + 2 = 482 vertices
  REQUIRE(fine.vertices.size() > 400);
  auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                             {{"sphere.off", fine, 8}}, params);
  REQUIRE(built.ok());
  const Problem& problem = *built.value();
  const Shape& shape = problem.shapes.front();
  CHECK(shape.mesh.vertices.size() == fine.vertices.size());  // the exact checks' mesh is the input
  CHECK(shape.lods.back().mesh.vertices.size() <= 100);       // the solver's finest level is the proxy
  for (const std::vector<Vec3>& samples : shape.lod_samples) CHECK(samples.size() < 4 * fine.vertices.size());

  Observer observer;
  const PackResult result = pack(problem, params, observer);
  CHECK(result.state.objects.size() >= 4);
  CHECK(result.certificate.certified);
  const test::TempDir dir("pack_proxy_test");
  const test::ExactVerdict exact = exact_check_of_file(write_layout_of(problem, result.state, dir));
  INFO(lines(exact.defects));
  CHECK(exact.defects.empty());
}

namespace {

// Checkpoints, and how many had been handed on when the first restart began.
class RestartRecorder : public test::CheckpointRecorder {
 public:
  void on_message(const std::string& text) override {
    if (before_restarts < 0 && text.rfind("restart 1 (", 0) == 0) before_restarts = static_cast<int>(checkpoints.size());
  }
  int before_restarts = -1;
};

}  // namespace

TEST_CASE("restarts: a run that ends with budget left runs again and returns the best certified run", "[pack]") {
  // 12 cubes of side 0.4 in the unit box, where 8 fit: every run ends with
  // candidates left out (two relaxation failures end it, to keep this fast).
  Params params = fast_params();
  params.relax.attempts = 2;
  auto problem = test::cubes_in_unit_box(0.4, 12);
  REQUIRE(problem);
  Observer unlimited;  // no budget: nothing to restart into
  const PackResult first = pack(*problem, params, unlimited);
  REQUIRE(first.runs.size() == 1);
  CHECK(first.runs[0].kept);
  REQUIRE(!first.state.unplaced.empty());  // candidates left out: a restart may place more

  RestartRecorder observer;
  observer.set_work_limit(4 * first.work);
  const PackResult result = pack(*problem, params, observer);
  REQUIRE(result.runs.size() >= 2);
  CHECK(result.runs[0].seed == params.seed);
  double best = 0.0;
  int kept = 0;
  for (const RunRecord& r : result.runs) best = std::max(best, r.coverage), kept += r.kept;
  CHECK(kept == 1);
  const auto winner = std::find_if(result.runs.begin(), result.runs.end(), [](const RunRecord& r) { return r.kept; });
  CHECK(winner->coverage == best);
  CHECK(full_size_coverage(*problem, result.state) == best);
  CHECK(static_cast<int>(result.state.objects.size()) == winner->placed);
  CHECK(validate_items(problem->container, validate_items_of(*problem, result.state), {}).certified);
  // A restart hands on only checkpoints that beat the best result before it
  // (its first stages' few objects would overwrite a better layout.json).
  REQUIRE(observer.before_restarts >= 1);
  CHECK(result.checkpoints == static_cast<int>(observer.checkpoints.size()));
  for (std::size_t k = observer.before_restarts; k < observer.checkpoints.size(); ++k)
    CHECK(full_size_coverage(*problem, observer.checkpoints[k]) > result.runs[0].coverage);

  Params never = params;
  never.restarts = 0;
  Observer same_budget;
  same_budget.set_work_limit(4 * first.work);
  const PackResult alone = pack(*problem, never, same_budget);
  REQUIRE(alone.runs.size() == 1);
  CHECK(alone.runs[0].coverage == result.runs[0].coverage);  // the first run is the same run
}
