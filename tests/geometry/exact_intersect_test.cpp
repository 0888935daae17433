#include "geometry/exact_intersect.h"
#include "geometry/shapes.h"
#include "geometry/transform.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace ipack::geometry;

namespace {

PlacedMesh place(const Mesh& m, const Vec3& t, const Mat3& r = Mat3::Identity()) {
  return make_placed_mesh(m, transformed_vertices(m, RigidTransform{r, t}));
}

Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

bool box_contains_any(const Box3& box, const PlacedMesh& x) {
  for (int v : *x.components)
    if ((x.points[v].array() >= box.lo.array()).all() && (x.points[v].array() <= box.hi.array()).all()) return true;
  return false;
}

}  // namespace

TEST_CASE("unit cubes: touching and 1e-9 overlap intersect, 1e-9 gap does not", "[exact_intersect]") {
  const Mesh cube = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const PlacedMesh a = place(cube, Vec3::Zero());
  CHECK(surfaces_intersect(a, place(cube, Vec3(1.0, 0, 0))));  // shared face: touching counts
  CHECK(surfaces_intersect(a, place(cube, Vec3(1.0 - 1e-9, 0, 0))));
  CHECK_FALSE(surfaces_intersect(a, place(cube, Vec3(1.0 + 1e-9, 0, 0))));
  // Corner to corner contact is a single shared point.
  CHECK(surfaces_intersect(a, place(cube, Vec3(1, 1, 1))));
  CHECK_FALSE(surfaces_intersect(a, place(cube, Vec3(1, 1, 1 + 1e-12))));
  // The pair reported names two faces that exist and whose boxes meet.
  const PlacedMesh b = place(cube, Vec3(0.5, 0.5, 0.5));
  const auto pair = first_surface_intersection(a, b);
  REQUIRE(pair.has_value());
  REQUIRE(pair->face_a >= 0);
  REQUIRE(pair->face_b >= 0);
  REQUIRE(pair->face_a < int(cube.faces.size()));
  REQUIRE(pair->face_b < int(cube.faces.size()));
  Box3 box_a, box_b;
  for (int v : cube.faces[pair->face_a]) box_a.extend(a.points[v]);
  for (int v : cube.faces[pair->face_b]) box_b.extend(b.points[v]);
  CHECK(box_a.overlaps(box_b));
}

TEST_CASE("45-degree cube edge entering a neighbour by 1e-4", "[exact_intersect]") {
  const Mesh cube = make_cube(1.0);
  const Mesh slab = make_box(Vec3(0, -1, -1), Vec3(1, 1, 1));
  const PlacedMesh a = place(cube, Vec3::Zero(), rot_z(M_PI / 4));
  const double edge_x = a.box.hi.x();
  CHECK(edge_x == Approx(std::sqrt(0.5)));
  const PlacedMesh in = place(slab, Vec3(edge_x - 1e-4, 0, 0));
  const PlacedMesh out = place(slab, Vec3(edge_x + 1e-4, 0, 0));
  CHECK(surfaces_intersect(a, in));
  CHECK_FALSE(surfaces_intersect(a, out));
  const MeshQuery q(in);
  CHECK(q.intersects(a));
  CHECK_FALSE(MeshQuery(out).intersects(a));
  CHECK(surface_distance(a, out, 1e-3) == Approx(1e-4).epsilon(1e-6));
  CHECK(std::isinf(surface_distance(a, out, 5e-5)));
  CHECK(MeshQuery(out).surface_distance(a, 1e-3) == Approx(1e-4).epsilon(1e-6));
}

TEST_CASE("MeshQuery: exact side, distance", "[exact_intersect]") {
  const Mesh cube = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const PlacedMesh a = place(cube, Vec3::Zero());
  const MeshQuery q(a);
  CHECK(q.side(Vec3(0.5, 0.5, 0.5)) == Side::kInside);
  CHECK(q.side(Vec3(0.5, 0.5, 1.0)) == Side::kOnBoundary);
  CHECK(q.side(Vec3(1, 1, 1)) == Side::kOnBoundary);
  CHECK(q.side(Vec3(0.5, 0.5, std::nextafter(1.0, 2.0))) == Side::kOutside);
  CHECK(q.side(Vec3(0.5, 0.5, std::nextafter(1.0, 0.0))) == Side::kInside);
  CHECK(q.side(Vec3(3, 0.5, 0.5)) == Side::kOutside);
  CHECK(q.distance(Vec3(2, 0.5, 0.5)) == Approx(1.0));
  CHECK(q.distance(Vec3(0.5, 0.5, 0.75)) == Approx(0.25));

  // Non-convex: the hole of a torus is outside it, the tube inside.
  const Mesh torus = make_torus(2.0, 1.0);
  const MeshQuery t(place(torus, Vec3::Zero()));
  CHECK(t.side(Vec3::Zero()) == Side::kOutside);
  CHECK(t.side(Vec3(2, 0, 0)) == Side::kInside);
  CHECK(t.side(Vec3(0, -2, 0.3)) == Side::kInside);
  CHECK(t.side(Vec3(0, 0, 0.5)) == Side::kOutside);
}

TEST_CASE("nested sphere: no surface contact, side test decides", "[exact_intersect]") {
  const Mesh big = make_cube(4.0);
  const Mesh small = make_sphere(0.5);
  const PlacedMesh b = place(big, Vec3::Zero());
  const PlacedMesh s = place(small, Vec3(0.3, -0.2, 0.1));
  CHECK_FALSE(surfaces_intersect(b, s));
  CHECK_FALSE(surfaces_intersect(s, b));
  CHECK(MeshQuery(b).side(s.points[0]) == Side::kInside);
  CHECK_FALSE(MeshQuery(b).intersects(s));
}

TEST_CASE("component_inside: the same answer with and without a query built by the caller", "[exact_intersect]") {
  // A cube turned 45 degrees about z: its box has corners outside it, so a
  // representative in the box is not yet inside.
  const Mesh cube = make_cube(4.0);  // a PlacedMesh points at its mesh's faces
  const PlacedMesh turned = place(cube, Vec3::Zero(), rot_z(M_PI / 4));
  const MeshQuery query(turned);
  const Mesh ball = make_sphere(0.2);
  struct Case {
    Vec3 at;
    bool inside;
  };
  for (const Case& c : {Case{Vec3(0.3, -0.2, 0.1), true},    // inside the solid
                        Case{Vec3(2.3, 2.3, 0.0), false},    // in its box, outside the solid
                        Case{Vec3(9.0, 0.0, 0.0), false}}) {  // outside its box
    CAPTURE(c.at.transpose());
    const PlacedMesh x = place(ball, c.at);
    REQUIRE(box_contains_any(turned.box, x) == (c.at.x() < 3.0));
    CHECK(component_inside(x, turned) == c.inside);
    CHECK(component_inside(x, turned, query) == c.inside);
  }
}

TEST_CASE("MeshQuery::intersects agrees with surfaces_intersect on rotated pairs", "[exact_intersect]") {
  const Mesh cube = make_cube(1.0);
  const Mesh ball = make_sphere(0.6, 16, 8);
  int hits = 0, misses = 0;
  for (int k = 0; k < 40; ++k) {
    const Mat3 r = Eigen::AngleAxisd(0.37 * k, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const PlacedMesh a = place(cube, Vec3::Zero(), r);
    const PlacedMesh b = place(ball, Vec3(0.9 + 0.02 * k, 0.1, -0.05));
    const bool x = surfaces_intersect(a, b);
    CHECK(x == surfaces_intersect(b, a));
    CHECK(x == MeshQuery(a).intersects(b));
    CHECK(x == MeshQuery(b).intersects(a));
    const double d = surface_distance(a, b, 10.0);
    if (x) {
      CHECK(d == Approx(0.0).margin(1e-12));
      ++hits;
    } else {
      CHECK(d > 0.0);
      ++misses;
    }
  }
  CHECK(hits > 0);
  CHECK(misses > 0);
}

TEST_CASE("MeshQuery::nearby_points: points on the mesh within the radius, the closest first, one per direction",
          "[exact_intersect]") {
  const Mesh torus = make_torus(1.0, 0.35, 40, 20);
  const PlacedMesh placed = place(torus, Vec3(0.1, -0.2, 0.05), rot_z(0.3));
  const MeshQuery q(placed);
  const double radius = 0.4, same_direction_cos = 0.95;
  std::vector<Vec3> found;
  int nonempty = 0;
  for (int i = 0; i < 200; ++i) {
    // Points on a lattice through the torus' box, inside and outside it.
    const Vec3 p(-1.5 + 0.15 * (i % 20), -1.4 + 0.3 * ((i / 20) % 10), -0.3 + 0.07 * (i % 9));
    q.nearby_points(p, radius, same_direction_cos, found);
    const double d = q.distance(p);
    if (d >= radius) {
      CHECK(found.empty());
      continue;
    }
    REQUIRE_FALSE(found.empty());
    ++nonempty;
    CHECK((found.front() - p).norm() == Approx(d).margin(1e-12));
    for (std::size_t a = 0; a < found.size(); ++a) {
      CHECK((found[a] - p).norm() < radius);
      CHECK(q.distance(found[a]) < 1e-12);  // on the surface
      if (a > 0) CHECK((found[a] - p).norm() >= (found[a - 1] - p).norm());
      for (std::size_t b = 0; b < a; ++b)
        CHECK((found[a] - p).normalized().dot((found[b] - p).normalized()) <= same_direction_cos);
    }
  }
  CHECK(nonempty > 50);
}

TEST_CASE("a collinear sliver is its whole extreme segment, decided exactly", "[exact_intersect]") {
  // a, b, c collinear with b between a and c, one ulp before c: the rounded
  // squared lengths |ab|² and |ac|² tie (a is far off), and the sliver must
  // still reach c.
  const Vec3 a(-0x1p40, 0, 0), b(1.0, 0, 0), c(1.0 + 0x1p-52, 0, 0);
  REQUIRE((b - a).squaredNorm() == (c - a).squaredNorm());
  const Mesh sliver{{a, b, c}, {{0, 1, 2}}};
  // Touches the sliver only at c.
  const Mesh touching{{c, Vec3(2, 1, 0), Vec3(2, 0, 1)}, {{0, 1, 2}}};
  const Mesh apart{{Vec3(1.0 + 0x1p-51, 0, 0), Vec3(2, 1, 0), Vec3(2, 0, 1)}, {{0, 1, 2}}};
  const PlacedMesh ps = make_placed_mesh(sliver, sliver.vertices);
  CHECK(surfaces_intersect(ps, make_placed_mesh(touching, touching.vertices)));
  CHECK_FALSE(surfaces_intersect(ps, make_placed_mesh(apart, apart.vertices)));
  // Every order of the three points gives the same segment.
  const Mesh reordered{{c, a, b}, {{0, 1, 2}}};
  CHECK(surfaces_intersect(make_placed_mesh(reordered, reordered.vertices), make_placed_mesh(touching, touching.vertices)));
}

TEST_CASE("side of a closed mesh with a zero-area triangle: terminates and is right", "[exact_intersect]") {
  // Tetrahedron A B C D whose bottom face ACB is split at M, the midpoint of
  // AB; the zero-area triangle A M B closes the seam.
  const Vec3 A(0, 0, 0), B(2, 0, 0), C(0, 2, 0), D(0, 0, 2), M(1, 0, 0);
  const Mesh tet{{A, B, C, D, M}, {{0, 2, 4}, {4, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 4, 1}}};
  const PlacedMesh placed = make_placed_mesh(tet, tet.vertices);
  const MeshQuery q(placed);
  // Vertical rays through the sliver's segment, from below and above.
  CHECK(q.side(Vec3(0.5, 0, -1)) == Side::kOutside);
  CHECK(q.side(Vec3(0.5, 0, 3)) == Side::kOutside);
  CHECK(q.side(Vec3(1.5, 0, -0.25)) == Side::kOutside);
  CHECK(q.side(Vec3(0.5, 0.1, 0.1)) == Side::kInside);
  CHECK(q.side(Vec3(0.5, 0, 0)) == Side::kOnBoundary);
  CHECK(q.side(Vec3(1, 0, 0)) == Side::kOnBoundary);
  CHECK(q.side(Vec3(0.2, 0.2, 0)) == Side::kOnBoundary);
}
