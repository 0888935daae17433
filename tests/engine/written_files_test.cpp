// What gets printed is what was certified: the float files written from a
// packed layout (3MF: floats printed with six decimals) certify as read back.

#include "engine/build_file.h"
#include "engine/object_geometry.h"
#include "engine/pack.h"
#include "engine/validate_build.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mesh;
using geometry::Vec3;

namespace {

// Every mesh of a 3MF file as an item at the identity: its vertices are world points.
ValidationReport validate_3mf(const Mesh& container, const std::string& path) {
  auto meshes = geometry::read_3mf(path);
  REQUIRE(meshes.ok());
  std::vector<ValidateItem> items;
  for (const Mesh& m : *meshes) items.push_back({&m, {}, 0.0});
  return validate_items(container, items, {});
}

}  // namespace

TEST_CASE("written files: parts 1e-10 apart in double touch in their 3MF", "[written]") {
  test::TempDir dir("written_touch");
  const Mesh box = geometry::make_box(Vec3::Constant(-1.0), Vec3::Constant(1.0));
  const Mesh cube = geometry::make_box(Vec3(-0.3, -0.2, -0.2), Vec3(0.0, 0.2, 0.2));
  Mesh right = cube;
  for (Vec3& v : right.vertices) v.x() += 0.3 + 1e-10;
  REQUIRE(validate_items(box, {{&cube, {}, 0.0}, {&right, {}, 0.0}}, {}).certified);
  REQUIRE(geometry::write_3mf(dir.file("close.3mf"), {cube, right}).ok());
  CHECK_FALSE(validate_3mf(box, dir.file("close.3mf")).certified);
}

TEST_CASE("written files: pack keeps a clearance that survives float files", "[written]") {
  test::TempDir dir("written_pack");
  Params params;
  params.growth.iterations_per_barrier = 2;
  params.fill.max_rounds = 1;
  params.relax.attempts = 0;
  params.seed = 2;
  // Cubes pack face to face: without a clearance their gaps end near 1e-10.
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(1.0)),
                               {{"cube.off", geometry::make_cube(0.3), 30}}, params);
  REQUIRE(problem.ok());
  const double shift = geometry::written_vertex_shift(1.0);
  CHECK((*problem)->clearance > 2.0 * shift);
  Observer observer;
  const PackResult result = pack(**problem, params, observer);
  REQUIRE(result.certificate.certified);
  REQUIRE(result.state.objects.size() >= 8);
  CHECK(result.certificate.min_clearance >= (*problem)->clearance);
  std::vector<Mesh> parts;
  for (const ObjectState& o : result.state.objects)
    parts.push_back({placed_object(**problem, o).points, (*problem)->shapes[o.shape].mesh.faces});
  REQUIRE(geometry::write_3mf(dir.file("packed.3mf"), parts).ok());
  const ValidationReport as_written = validate_3mf((*problem)->container, dir.file("packed.3mf"));
  CHECK(as_written.certified);
  CHECK(as_written.violations.empty());
}

TEST_CASE("written files: the 3MF build of a dense pack certifies as written", "[written]") {
  // One object per shape and one build item per placed object, each with a
  // rotation and translation of 6 significant digits: the translations'
  // rounding (up to 5e-5 here: they lie in [10, 11]) moves every part by
  // far more than the vertices' 6 decimals do.
  test::TempDir dir("written_build");
  Params params;
  params.growth.iterations_per_barrier = 2;
  params.fill.max_rounds = 1;
  params.relax.attempts = 0;
  params.seed = 2;
  const Mesh box = geometry::make_box(Vec3::Constant(10.0), Vec3::Constant(11.0));
  const std::string container = dir.file("box.off");
  REQUIRE(geometry::write_mesh(container, box).ok());
  auto problem = build_problem(container, box,
                               {{"cube.off", geometry::make_cube(0.3), 24}, {"data/sphere.off", geometry::make_sphere(0.12, 12, 6), 8}},
                               params);
  REQUIRE(problem.ok());
  Observer observer;
  const PackResult result = pack(**problem, params, observer);
  REQUIRE(result.certificate.certified);
  REQUIRE(result.state.objects.size() >= 8);

  const geometry::Build3mf build = build_of(**problem, result.state, "inch");
  REQUIRE(geometry::write_3mf_build(dir.file("packed.3mf"), build).ok());
  auto back = geometry::read_3mf_build(dir.file("packed.3mf"));
  REQUIRE(back.ok());
  CHECK(back->items.size() == result.state.objects.size());
  CHECK(back->objects.size() <= 2);
  CHECK(back->unit == "inch");
  for (const std::string& name : back->names) CHECK((name == "cube" || name == "sphere"));
  auto as_written = validate_3mf_file(dir.file("packed.3mf"), container, {});
  REQUIRE(as_written.ok());
  for (const Violation& v : as_written->report.violations)
    UNSCOPED_INFO(violation_kind_name(v.kind) << " " << v.item_a << " " << v.item_b << " " << v.penetration);
  CHECK(as_written->report.certified);
  CHECK(as_written->report.violations.empty());
  CHECK(as_written->report.coverage == Approx(result.certificate.coverage).epsilon(1e-5));
}
