#include "engine/combinatorial/ball_grid.h"
#include "geometry/random.h"

#include <catch2/catch.hpp>

#include <vector>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

// Distance from x to the cube of half-width h around c (a ball's box).
double box_distance(const Vec3& x, const Vec3& c, double h) {
  return (x - c).cwiseAbs().array().operator-(h).cwiseMax(0.0).matrix().norm();
}

}  // namespace

TEST_CASE("ball grid: every ball whose box is within the reach is visited once, far ones mostly not", "[holes]") {
  geometry::Rng rng(7);
  for (const double spread : {1.0, 30.0}) {  // dense, then a few balls in a large box
    std::vector<Vec3> centres;
    std::vector<double> radii;
    for (int b = 0; b < 400; ++b) {
      centres.push_back(spread * Vec3(geometry::uniform01(rng), geometry::uniform01(rng), geometry::uniform01(rng)));
      radii.push_back(0.01 + 0.04 * geometry::uniform01(rng));
    }
    const BallGrid grid(centres, radii);
    long long visits = 0;
    for (int q = 0; q < 200; ++q) {
      // Query points inside the span and well outside it.
      const Vec3 x = spread * (1.6 * Vec3(geometry::uniform01(rng), geometry::uniform01(rng), geometry::uniform01(rng)) -
                               Vec3::Constant(0.3));
      const double reach = 0.2 * geometry::uniform01(rng);
      std::vector<int> seen(centres.size(), 0);
      grid.visit_near(x, [&](int b) { ++seen[b]; }, [&] { return reach; });
      for (std::size_t b = 0; b < centres.size(); ++b) {
        INFO("spread " << spread << ", query " << q << ", ball " << b);
        REQUIRE(seen[b] <= 1);
        if (box_distance(x, centres[b], radii[b]) < reach) REQUIRE(seen[b] == 1);
        visits += seen[b];
      }
    }
    // The neighbourhood, not the scene: far fewer visits than balls per query.
    CHECK(visits < 200LL * 400 / 4);
  }
}

TEST_CASE("ball grid: a reach that shrinks during the visits stops the rings early", "[holes]") {
  std::vector<Vec3> centres;
  std::vector<double> radii;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      for (int k = 0; k < 20; ++k) centres.emplace_back(i, j, k), radii.push_back(0.4);
  const BallGrid grid(centres, radii);
  double reach = 100.0;  // shrinks to the nearest centre's distance, as the hole search's radius does
  int visits = 0;
  const Vec3 x(10.2, 10.1, 9.9);
  grid.visit_near(x, [&](int b) { ++visits, reach = std::min(reach, (centres[b] - x).norm()); }, [&] { return reach; });
  CHECK(reach == Approx((Vec3(10, 10, 10) - x).norm()));
  CHECK(visits < 400);  // of 8,000
}

TEST_CASE("ball grid: no balls, nothing visited", "[holes]") {
  const BallGrid grid;
  int visits = 0;
  grid.visit_near(Vec3::Zero(), [&](int) { ++visits; }, [] { return 1e9; });
  CHECK(visits == 0);
}
