#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/overlap_screen.h"
#include "engine/object_geometry.h"
#include "geometry/random.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>


using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

std::unique_ptr<Problem> sphere_problem() {
  Params params;
  params.lod.edge_ratios = {};
  const Vec3 h = Vec3::Constant(2.0);
  auto pr = build_problem("box.off", geometry::make_box(-h, h),
                          {{"sphere.off", geometry::make_ellipsoid(0.5, 0.3, 0.2, 32, 16), 2}}, params);
  REQUIRE(pr.ok());
  return std::move(pr.value());
}

}  // namespace

TEST_CASE("overlap screen: it never clears a pair the exact test finds touching", "[screen]") {
  auto problem = sphere_problem();
  geometry::Rng rng(5);
  auto coord = [&] { return geometry::uniform(rng, -1.0, 1.0); };
  int cleared = 0, touching = 0;
  for (int k = 0; k < 400; ++k) {
    ObjectState a{0, 0, {1.0, Eigen::AngleAxisd(3 * coord(), Vec3(coord(), coord(), 1).normalized()).toRotationMatrix(),
                         Vec3::Zero()}};
    ObjectState b{1, 0, {0.5 + 0.5 * std::abs(coord()),
                         Eigen::AngleAxisd(3 * coord(), Vec3(1, coord(), coord()).normalized()).toRotationMatrix(),
                         Vec3(coord(), 0.6 * coord(), 0.4 * coord())}};
    const auto pa = placed_object(*problem, a), pb = placed_object(*problem, b);
    const bool apart = objects_disjoint(pa, pb);
    touching += !apart;
    if (screen_apart(*problem, a, pa, b, pb)) {
      ++cleared;
      REQUIRE(apart);
    }
  }
  CHECK(touching > 50);  // the sample has both kinds
  CHECK(cleared > 50);   // and the screen settles a good share
}

TEST_CASE("overlap screen: it never clears as inside an object the exact test finds crossing or outside", "[screen]") {
  auto problem = sphere_problem();
  geometry::Rng rng(6);
  auto coord = [&] { return geometry::uniform(rng, -2.2, 2.2); };
  int cleared = 0;
  for (int k = 0; k < 400; ++k) {
    ObjectState a{0, 0, {1.0, geometry::Mat3::Identity(), Vec3(coord(), coord(), coord())}};
    const auto pa = placed_object(*problem, a);
    if (screen_inside_container(*problem, pa)) {
      ++cleared;
      REQUIRE(inside_container(*problem, pa));
    }
  }
  CHECK(cleared > 50);
}
