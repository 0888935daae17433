#include "vdb/distance_grid.h"

#include "geometry/random.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>


using namespace ipack;
using geometry::Vec3;

TEST_CASE("distance grid: a sphere's signed distance and gradient, inside, outside and beyond the grid", "[vdb]") {
  const double radius = 1.0, h = 0.05;
  // A fine polyhedral sphere lies within 0.01 of the true one.
  const vdb::DistanceGrid grid(geometry::make_sphere(radius, 96, 48), h, 0.3, radius);
  geometry::Rng rng(5);
  auto coord = [&] { return geometry::uniform(rng, -1.3, 1.3); };
  double worst = 0.0, worst_angle = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p(coord(), coord(), coord());
    // Inside the grid (the sphere's box grown by 0.3 + h); the gradient turns at the centre.
    if (p.norm() < 0.2 || p.norm() > 1.3) continue;
    Vec3 g;
    const double d = grid.value(p, &g);
    worst = std::max(worst, std::abs(d - (p.norm() - radius)));
    worst_angle = std::max(worst_angle, std::acos(std::clamp(g.normalized().dot(p.normalized()), -1.0, 1.0)));
  }
  CHECK(worst < 0.03);          // trilinear on a 1-Lipschitz field plus the polygon's error
  CHECK(worst_angle < 0.35);    // the gradient points away from the centre
  // Beyond the grid (the box grown by 0.3 + h) the value keeps growing with the distance.
  Vec3 g;
  const double far = grid.value(Vec3(3.0, 0.0, 0.0), &g);
  CHECK(far > grid.value(Vec3(1.3, 0.0, 0.0), nullptr));
  CHECK(g.x() > 0.9);
}
