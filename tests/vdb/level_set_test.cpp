#include "vdb/level_set.h"

#include "geometry/random.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ipack;
using geometry::Vec3;

namespace {

// Exact signed distance to the axis-aligned box [-h, h]^3 (negative inside).
double box_distance(const Vec3& p, double h) {
  const Vec3 q = p.cwiseAbs() - Vec3::Constant(h);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

}  // namespace

TEST_CASE("level set: the distance bound never overstates the true distance", "[vdb]") {
  const double h = 0.5;
  const vdb::LevelSet ls(geometry::make_box(Vec3::Constant(-h), Vec3::Constant(h)), 0.02);
  geometry::Rng rng(3);
  auto coord = [&] { return geometry::uniform(rng, -1.0, 1.0); };
  int outside = 0, inside = 0, unknown = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 p(coord(), coord(), coord());
    const double d = box_distance(p, h);
    const double bound = ls.distance_bound(p);
    if (bound > 0) {
      ++outside;
      REQUIRE(d >= bound);
    } else if (bound < 0) {
      ++inside;
      REQUIRE(d <= bound);
    } else {
      ++unknown;
      REQUIRE(std::abs(d) < 2.0 * std::sqrt(3.0) * ls.voxel_size());
    }
  }
  // It answers for nearly every point: only a shell of a few voxels is unknown.
  CHECK(outside > 10000);
  CHECK(inside > 1000);
  CHECK(unknown < 2000);
}

TEST_CASE("level set: far from the origin, float storage does not break the bound", "[vdb]") {
  const Vec3 c(1000.0, -2000.0, 500.0);
  const vdb::LevelSet ls(geometry::make_box(c - Vec3::Constant(0.5), c + Vec3::Constant(0.5)), 0.02);
  // Deep inside, beyond the band: the bound is the band's, less the slack.
  CHECK(ls.distance_bound(c) < -(vdb::kHalfWidth - 2) * ls.voxel_size());
  CHECK(ls.distance_bound(c + Vec3(0.6, 0, 0)) <= 0.1);
  CHECK(ls.distance_bound(c + Vec3(0.6, 0, 0)) > 0.0);
  CHECK(ls.distance_bound(c + Vec3(0.5, 0, 0)) == 0.0);
  CHECK(ls.active_voxels() > 0);
}
