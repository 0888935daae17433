#include "geometry/convex_hull.h"
#include "geometry/mesh.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>

using namespace ipack::geometry;

TEST_CASE("convex hull volume: a box is its own hull, an L-piece's hull lies in its cube", "[convex_hull]") {
  const Mesh box = make_box(Vec3(0, 0, 0), Vec3(2, 3, 4));
  CHECK(convex_hull_volume(box) == Approx(24.0));
  // The L-piece of Fig. 14 is half of a cube of side 1, not convex: its hull
  // is larger than the piece and inside the cube.
  const Mesh l = make_l_piece(1.0, 0);
  const double v = signed_volume(l);
  CHECK(v == Approx(0.5));
  CHECK(convex_hull_volume(l) > v * 1.05);
  CHECK(convex_hull_volume(l) <= 1.0 + 1e-12);
}

TEST_CASE("convex hull volume: a torus's hull holds its hole", "[convex_hull]") {
  const Mesh torus = make_torus(1.0, 0.25, 48, 16);
  // The hull of a torus is the cylinder of radius R + r and height 2r around
  // it less the rounded rim: far more than the torus's 2π²Rr² (≈ 1.2).
  const double hull = convex_hull_volume(torus);
  CHECK(hull > 1.5 * signed_volume(torus));
  CHECK(hull < M_PI * 1.25 * 1.25 * 0.5);
}

TEST_CASE("convex hull volume: flat input spans no volume", "[convex_hull]") {
  Mesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  flat.faces = {{0, 1, 2}, {1, 3, 2}};
  CHECK(convex_hull_volume(flat) == 0.0);
  CHECK(convex_hull_volume(Mesh{}) == 0.0);
}
