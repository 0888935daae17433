// Mesh repair against meshes whose right answer is known: a cube that lost a
// face, a cube as an inward soup with duplicates, holes too large to close, a
// clean mesh, two overlapping cubes in one file.

#include "geometry/mesh_repair.h"

#include "geometry/mesh_check.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack;
using namespace ipack::geometry;

namespace {

/// The unit cube without the faces whose index is listed (two per side).
Mesh cube_without(std::vector<int> dropped) {
  const Mesh cube = test::unit_cube();
  Mesh open{cube.vertices, {}};
  for (size_t i = 0; i < cube.faces.size(); ++i)
    if (std::find(dropped.begin(), dropped.end(), int(i)) == dropped.end()) open.faces.push_back(cube.faces[i]);
  return open;
}

/// The two faces of the unit cube on the plane `axis` = `value`.
std::vector<int> side(int axis, double value) {
  const Mesh cube = test::unit_cube();
  std::vector<int> faces;
  for (size_t i = 0; i < cube.faces.size(); ++i) {
    bool on = true;
    for (int v : cube.faces[i]) on = on && cube.vertices[size_t(v)][axis] == value;
    if (on) faces.push_back(int(i));
  }
  return faces;
}

/// Every face with its own three vertices (an STL-like soup), reversed.
Mesh inward_soup(const Mesh& mesh) {
  Mesh soup;
  for (const Face& f : mesh.faces) {
    const int base = int(soup.vertices.size());
    for (int k = 2; k >= 0; --k) soup.vertices.push_back(mesh.vertices[size_t(f[size_t(k)])]);
    soup.faces.push_back({base, base + 1, base + 2});
  }
  return soup;
}

}  // namespace

TEST_CASE("repair closes the hole of a cube that lost a face: volume back to 1", "[repair]") {
  const std::vector<int> top = side(2, 1.0);
  REQUIRE(top.size() == 2);
  RepairReport r;
  Result<Mesh> repaired = repair_mesh(cube_without(top), "open_cube.off", {}, &r);
  INFO((repaired ? "" : repaired.error().message));
  REQUIRE(repaired.ok());
  CHECK(check_mesh(*repaired, "repaired").ok());
  CHECK(signed_volume(*repaired) == Approx(1.0).margin(1e-12));
  CHECK(r.changed);
  CHECK(r.holes_closed == 1);
  CHECK(r.hole_faces_added == 2);
  CHECK(r.hole_area_fraction == Approx(1.0 / 6.0));
  CHECK(r.faces_kept == 10);
  CHECK(r.faces_added == 2);
  CHECK(r.faces_removed == 0);
  CHECK_FALSE(r.input_closed);
  CHECK(r.volume_after == Approx(1.0).margin(1e-12));
}

TEST_CASE("repair merges duplicate vertices, drops duplicate faces and turns an inward soup outward", "[repair]") {
  Mesh soup = inward_soup(test::unit_cube());
  const Face copy_a = soup.faces[0], copy_b = soup.faces[7];
  soup.faces.push_back(copy_a);                        // same vertices, same orientation
  soup.faces.push_back({copy_b[0], copy_b[2], copy_b[1]});  // same vertices, reversed
  RepairReport r;
  Result<Mesh> repaired = repair_mesh(soup, "soup.off", {}, &r);
  INFO((repaired ? "" : repaired.error().message));
  REQUIRE(repaired.ok());
  CHECK(repaired->vertices.size() == 8);
  CHECK(repaired->faces.size() == 12);
  CHECK(r.vertices_merged == 36 - 8);
  CHECK(r.duplicate_faces_removed == 2);
  CHECK(r.faces_reoriented == 12);
  CHECK(r.faces_added == 0);
  CHECK(r.faces_removed == 0);
  CHECK(signed_volume(*repaired) == Approx(1.0));
  MeshReport checked;
  CHECK(check_mesh(*repaired, "repaired", nullptr, &checked).ok());
  CHECK_FALSE(checked.flipped);  // returned outward, not left for check_mesh to flip
}

TEST_CASE("repair refuses a mesh whose holes are too large, naming the file and the defect", "[repair]") {
  std::vector<int> two_sides = side(2, 1.0);
  for (int f : side(0, 1.0)) two_sides.push_back(f);
  RepairReport r;
  Result<Mesh> refused = repair_mesh(cube_without(two_sides), "half_gone.off", {}, &r);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().kind == ErrorKind::kOpenBoundary);
  CHECK_THAT(refused.error().message, Catch::StartsWith("half_gone.off: cannot be repaired: "));
  CHECK_THAT(refused.error().message, Catch::Contains("33.3 %"));
  CHECK(r.hole_area_fraction == Approx(1.0 / 3.0));

  // The same mesh is closed when the limit allows a third of the surface.
  RepairParams generous;
  generous.max_hole_area_fraction = 0.34;
  Result<Mesh> closed = repair_mesh(cube_without(two_sides), "half_gone.off", generous);
  REQUIRE(closed.ok());
  CHECK(signed_volume(*closed) == Approx(1.0));

  // A lone triangle closes to two faces back to back: no solid at all.
  Result<Mesh> sheet = repair_mesh({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}}, "sheet.off");
  REQUIRE_FALSE(sheet.ok());
  CHECK_THAT(sheet.error().message, Catch::StartsWith("sheet.off: cannot be repaired: "));
}

TEST_CASE("repair leaves a clean mesh exactly as it is and says so", "[repair]") {
  const Mesh torus = make_torus(1.0, 0.3);
  RepairReport r;
  Result<Mesh> same = repair_mesh(torus, "torus.off", {}, &r);
  REQUIRE(same.ok());
  CHECK_FALSE(r.changed);
  CHECK(same->vertices == torus.vertices);
  CHECK(same->faces == torus.faces);
  CHECK(r.faces_kept == int(torus.faces.size()));
  CHECK(r.faces_added + r.faces_removed + r.faces_reoriented == 0);
  CHECK_THAT(describe_repair(r).front(), Catch::StartsWith("already clean"));

  // Inward but otherwise clean: every face reversed, nothing else.
  Result<Mesh> flipped = repair_mesh(test::reversed(torus), "inward.off", {}, &r);
  REQUIRE(flipped.ok());
  CHECK(r.changed);
  CHECK(r.faces_reoriented == int(torus.faces.size()));
  CHECK(flipped->vertices == torus.vertices);
  CHECK(signed_volume(*flipped) > 0.0);
}

TEST_CASE("repair makes two overlapping cubes in one mesh their union", "[repair]") {
  // [0,1]^3 and [0.5,1.5] x [0.2,0.8] x [0.2,0.8]: union 1 + 0.5 * 0.6 * 0.6.
  const Mesh overlapping =
      merge_meshes({make_box({0, 0, 0}, {1, 1, 1}), make_box({0.5, 0.2, 0.2}, {1.5, 0.8, 0.8})});
  Mesh as_given = overlapping;
  REQUIRE(check_mesh(as_given, "overlap.off").error().kind == ErrorKind::kSelfIntersection);
  RepairReport r;
  Result<Mesh> repaired = repair_mesh(overlapping, "overlap.off", {}, &r);
  INFO((repaired ? "" : repaired.error().message));
  REQUIRE(repaired.ok());
  CHECK(r.self_intersections_found);
  CHECK(r.self_intersections_removed);
  CHECK(signed_volume(*repaired) == Approx(1.18).margin(1e-9));

  RepairParams keep;
  keep.remove_self_intersections = false;
  Result<Mesh> refused = repair_mesh(overlapping, "overlap.off", keep);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().kind == ErrorKind::kSelfIntersection);
  CHECK(refused.error().message == "overlap.off: cannot be repaired: surface intersects itself");
}
