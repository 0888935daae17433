#include "engine/combinatorial/grid_bounds.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <random>

using namespace ipack;
using engine::GridBounds;
using geometry::Vec3;

namespace {

// The unit cube's grid: exact 0.1 outside, through the whole inside.
vdb::DistanceGrid cube_grid() { return vdb::DistanceGrid(test::unit_cube(), 0.04, 0.1, 0.6); }

bool inside_grid(const vdb::DistanceGrid& grid, const Vec3& p) {
  const auto [nx, ny, nz] = grid.dims();
  const Vec3 far = grid.origin() + Vec3(nx - 1, ny - 1, nz - 1) * grid.voxel_size();
  return (p - grid.origin()).minCoeff() >= 0.0 && (far - p).minCoeff() >= 0.0;
}

}  // namespace

TEST_CASE("grid bounds hold the trilinear value between them, inside the grid and beyond", "[relax]") {
  const vdb::DistanceGrid grid = cube_grid();
  REQUIRE(!grid.empty());
  const GridBounds bounds(grid);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-0.6, 1.6), half(0.0, 0.3), unit(0.0, 1.0);
  int inside = 0;
  for (int t = 0; t < 20000; ++t) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    const double v = grid.value(p, nullptr);
    CHECK(bounds.lower_at(p) <= v);
    if (inside_grid(grid, p)) {
      ++inside;
      CHECK(v <= bounds.upper_at(p));
    } else {
      CHECK(bounds.upper_at(p) == std::numeric_limits<double>::infinity());
    }
    // A box around p and a point in it.
    const Vec3 r(half(rng), half(rng), half(rng));
    const Vec3 q = p - r + 2.0 * Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(r);
    const double w = grid.value(q, nullptr);
    CHECK(bounds.lower(p - r, p + r) <= w);
    CHECK(w <= bounds.upper(p - r, p + r));
  }
  CHECK(inside > 1000);
}

TEST_CASE("grid bounds clear the margin away from the surface: the broad phase skips those lookups", "[relax]") {
  const vdb::DistanceGrid grid = cube_grid();
  const GridBounds bounds(grid);
  const double margin = 0.01;
  // 0.25 outside a face (beyond the exact band, where the grid reads its
  // outside value) and 0.3 inside the cube: a block there reads no margin.
  CHECK(bounds.lower_at(Vec3(1.25, 0.5, 0.5)) >= margin);
  CHECK(bounds.upper_at(Vec3(0.5, 0.5, 0.5)) <= -0.3);
  // At the surface the bound lets the lookup through.
  CHECK(bounds.lower_at(Vec3(1.0, 0.5, 0.5)) < margin);
  // A ball of 0.05 around a point 0.25 out clears it as a whole.
  CHECK(bounds.lower(Vec3(1.2, 0.45, 0.45), Vec3(1.3, 0.55, 0.55)) >= margin);
}
