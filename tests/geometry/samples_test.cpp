#include "geometry/samples.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace ipack::geometry;
using ipack::test::unit_cube;

namespace {

bool on_unit_cube(const Vec3& p) {
  const bool in = (p.array() >= -1e-12).all() && (p.array() <= 1 + 1e-12).all();
  const bool face = (p.array().abs() < 1e-12).any() || ((p.array() - 1).abs() < 1e-12).any();
  return in && face;
}
}  // namespace

TEST_CASE("surface samples: vertices first, every surface point near a sample", "[samples]") {
  const Mesh cube = unit_cube();
  const auto s = surface_samples(cube, 0.1);
  REQUIRE(s.size() > cube.vertices.size());
  for (size_t i = 0; i < cube.vertices.size(); ++i) CHECK(s[i] == cube.vertices[i]);
  for (const Vec3& p : s) CHECK(on_unit_cube(p));
  double worst = 0.0;
  for (const Vec3& p : random_surface_points(cube, 2000, 3)) {
    double best = 1e300;
    for (const Vec3& q : s) best = std::min(best, (p - q).squaredNorm());
    worst = std::max(worst, std::sqrt(best));
  }
  CHECK(worst <= 0.1);
  CHECK(worst > 0.01);  // the samples are not absurdly dense either
  CHECK(s.size() < 2000);
  CHECK(surface_samples(cube, 0.1) == s);  // deterministic
}

TEST_CASE("surface samples: small faces get none, no duplicates on shared edges", "[samples]") {
  const Mesh cube = unit_cube();
  CHECK(surface_samples(cube, 2.0) == cube.vertices);
  const auto s = surface_samples(cube, 0.3);
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j) CHECK((s[i] - s[j]).norm() > 1e-9);
}

TEST_CASE("random surface points: seeded and area-uniform", "[samples]") {
  Mesh cube = unit_cube();
  for (Vec3& v : cube.vertices) v.x() *= 3.0;  // faces x = 0, x = 3 have area 1 of total 14
  const auto a = random_surface_points(cube, 14000, 11);
  CHECK(a == random_surface_points(cube, 14000, 11));
  CHECK(a != random_surface_points(cube, 14000, 12));
  int on_x0 = 0, on_y0 = 0;
  for (const Vec3& p : a) {
    on_x0 += std::abs(p.x()) < 1e-12;
    on_y0 += std::abs(p.y()) < 1e-12;
  }
  CHECK(on_x0 == Approx(1000).margin(120));
  CHECK(on_y0 == Approx(3000).margin(200));
  CHECK(random_surface_points(cube, 0, 1).empty());
}
