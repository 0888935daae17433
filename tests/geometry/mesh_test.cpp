#include "geometry/mesh.h"
#include "geometry/transform.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

using namespace ipack::geometry;
using ipack::test::unit_cube;

TEST_CASE("volume, centroid and axes of a translated cube", "[mesh]") {
  Mesh m = unit_cube();
  for (Vec3& v : m.vertices) v = Vec3(2.0 * v.x(), v.y(), 0.5 * v.z()) + Vec3(10, -3, 7);
  CHECK(signed_volume(m) == Approx(1.0).epsilon(1e-12));
  CHECK((volume_centroid(m) - Vec3(11, -2.5, 7.25)).norm() < 1e-12);
  const Mat3 axes = principal_axes(m);
  CHECK(std::abs(axes.col(0).x()) == Approx(1.0));  // longest extent first
  CHECK(std::abs(axes.col(2).z()) == Approx(1.0));
  CHECK(axes.determinant() == Approx(1.0));
  flip_orientation(m);
  CHECK(signed_volume(m) == Approx(-1.0));
}

TEST_CASE("paper rotation is proper and orthonormalize repairs drift", "[transform]") {
  const Mat3 r = paper_rotation(Vec3(0.3, -0.2, 0.1));
  CHECK(is_proper_rotation(r));
  Mat3 drifted = r;
  drifted(0, 1) += 1e-6;
  CHECK_FALSE(is_proper_rotation(drifted));
  CHECK(is_proper_rotation(orthonormalize(drifted)));
  CHECK_FALSE(is_proper_rotation(-Mat3::Identity()));
}

TEST_CASE("component representatives: one smallest vertex per connected part", "[mesh]") {
  Mesh two = unit_cube();
  const Mesh second = unit_cube();
  const int base = int(two.vertices.size());
  for (const Vec3& v : second.vertices) two.vertices.push_back(v + Vec3(3, 0, 0));
  for (const Face& f : second.faces) two.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
  two.vertices.push_back(Vec3(9, 9, 9));  // an unused vertex is no component
  CHECK(component_representatives(unit_cube()) == std::vector<int>{0});
  CHECK(component_representatives(two) == std::vector<int>{0, base});
  // Faces listed so that a union by the first vertex alone would split a part.
  Mesh chain{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 0, 0)},
             {{3, 4, 1}, {1, 2, 0}, {2, 3, 0}}};
  CHECK(component_representatives(chain) == std::vector<int>{0});
}
