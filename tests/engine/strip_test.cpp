#include "engine/observer.h"
#include "engine/strip/shelf_start.h"
#include "engine/strip/strip_search.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

std::vector<ShapeInput> strip_shapes() {
  return {{"box.off", geometry::make_box(Vec3::Zero(), Vec3(0.5, 0.3, 0.1)), 5, RotationMode::kFree},
          {"tetra.off", geometry::make_tetrahedron(0.3), 4, RotationMode::kZ}};
}

}  // namespace

TEST_CASE("shelf layout: every candidate in the footprint, boxes apart, lowest turn of its mode", "[strip]") {
  const Footprint footprint{1.0, 0.8};
  auto layout = shelf_layout(strip_shapes(), footprint, 0.01, 0.02);
  REQUIRE(layout.ok());
  REQUIRE(layout->placements.size() == 9);
  Params params;
  params.lod.edge_ratios = {};
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3(1.0, 0.8, layout->height)),
                               strip_shapes(), params);
  REQUIRE(problem.ok());
  const State state = shelf_state(*problem.value(), *layout);
  REQUIRE(state.objects.size() == 9);
  CHECK(state.unplaced.empty());
  std::vector<geometry::Box3> boxes;
  for (const ObjectState& o : state.objects) boxes.push_back(placed_object(*problem.value(), o).box);
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    CHECK((boxes[a].lo.array() >= 0.02 - 1e-12).all());
    CHECK(boxes[a].hi.x() <= 1.0 - 0.02 + 1e-12);
    CHECK(boxes[a].hi.y() <= 0.8 - 0.02 + 1e-12);
    CHECK(boxes[a].hi.z() <= layout->height - 0.02 + 1e-12);
    for (std::size_t b = a + 1; b < boxes.size(); ++b) CHECK(boxes[a].distance(boxes[b]) >= 0.01 - 1e-12);
  }
  // The flat box lies flat (0.1 up); the z-only tetrahedron keeps its mode exactly.
  CHECK(boxes[0].size().z() == Approx(0.1));
  for (std::size_t j = 5; j < 9; ++j) CHECK(rotation_mode_defect(state.objects[j].pose.rotation, RotationMode::kZ) == 0.0);
  CHECK(conflicting_objects(*problem.value(), state, std::vector<char>(9, 1)).empty());
  CHECK(layout_height(*problem.value(), state) == Approx(layout->height - 0.02));
}

TEST_CASE("shelf layout fails, naming the mesh, when a shape fits the footprint in none of its turns", "[strip]") {
  std::vector<ShapeInput> shapes = strip_shapes();
  shapes[0].rotation = RotationMode::kNone;  // 0.5 long, and may not turn
  auto layout = shelf_layout(shapes, {0.4, 0.4}, 0.01, 0.01);
  REQUIRE_FALSE(layout.ok());
  CHECK(layout.error().message.find("box.off") != std::string::npos);
  shapes[0].rotation = RotationMode::kFree;  // it fits on its end
  CHECK(shelf_layout(shapes, {0.4, 0.4}, 0.01, 0.01).ok());
}

TEST_CASE("minimize_height keeps every object, lowers the start and certifies the height it reports", "[strip]") {
  const Footprint footprint{1.0, 0.8};
  auto layout = shelf_layout(strip_shapes(), footprint, 0.01, 0.01);
  REQUIRE(layout.ok());
  Params params;
  apply_strip_defaults(params);
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3(1.0, 0.8, layout->height)),
                               strip_shapes(), params);
  REQUIRE(problem.ok());
  const State start = shelf_state(*problem.value(), *layout);
  Observer observer;
  observer.set_work_limit(600);
  const StripResult result = minimize_height(*problem.value(), start, footprint, params, observer);
  CHECK(result.certificate.certified);
  CHECK(result.state.objects.size() == 9);
  CHECK(result.state.unplaced.empty());
  CHECK(result.height == layout_height(*problem.value(), result.state));
  CHECK(result.height < layout_height(*problem.value(), start));
  CHECK(result.curve.back().height == result.height);
  CHECK(result.top > result.height);
  CHECK(geometry::bounding_box(result.container).hi.z() == result.top);
  double volume = 0.0;
  for (const ObjectState& o : result.state.objects) volume += problem.value()->shapes[o.shape].volume;
  CHECK(result.density == Approx(volume / (1.0 * 0.8 * result.height)));
}
