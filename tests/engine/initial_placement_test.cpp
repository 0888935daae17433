#include "engine/continuous/initial_placement.h"
#include "engine/object_geometry.h"
#include "engine/validate.h"
#include "engine/pack.h"
#include "geometry/random.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <set>

using namespace ipack;
using namespace ipack::engine;
using geometry::Vec3;

namespace {

std::unique_ptr<Problem> cube_problem(double box_side, double cube_side, int count, const Params& params) {
  std::vector<ShapeInput> shapes;
  shapes.push_back({"cube.off", geometry::make_cube(cube_side), count});
  auto problem = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Constant(box_side)), std::move(shapes),
                               params);
  REQUIRE(problem.ok());
  return std::move(problem.value());
}

}  // namespace

TEST_CASE("power diagram cells meet their capacities", "[placement]") {
  geometry::Rng rng(7);
  auto u = [&] { return geometry::uniform01(rng); };
  std::vector<Vec3> points(6000);
  for (Vec3& p : points) p = Vec3(u(), u(), u());
  const std::vector<double> share = {1, 2, 3, 4};
  std::vector<double> capacities;
  for (double s : share) capacities.push_back(points.size() * s / 10.0);
  std::vector<Vec3> sites = {Vec3(0.2, 0.2, 0.2), Vec3(0.8, 0.2, 0.2), Vec3(0.2, 0.8, 0.8), Vec3(0.8, 0.8, 0.5)};
  PlacementParams params;
  std::vector<int> cell;
  double worst = 1.0;
  sites = capacity_power_diagram(points, capacities, sites, params, &cell, &worst);
  std::vector<int> counts(4, 0);
  for (int c : cell) ++counts[c];
  for (int j = 0; j < 4; ++j) CHECK(std::abs(counts[j] - capacities[j]) / capacities[j] < 0.05);
  CHECK(worst < 0.05);
  // Centroidal: every site sits at (about) the centroid of its cell.
  for (int j = 0; j < 4; ++j) {
    Vec3 c = Vec3::Zero();
    for (size_t i = 0; i < points.size(); ++i)
      if (cell[i] == j) c += points[i];
    c /= counts[j];
    CHECK((c - sites[j]).norm() < 0.05);
  }
}

TEST_CASE("initial placement selects up to r V(C), shrinks, and starts intersection-free", "[placement]") {
  Params params;
  params.placement.initial_coverage = 0.3;
  auto problem = cube_problem(1.0, 0.2, 100, params);  // each cube 0.008: 37 fit in 0.3
  Observer observer;
  PlacementStats stats;
  const State state = initial_placement(*problem, params, observer, &stats);
  CHECK(stats.selected == 37);
  CHECK(state.objects.size() + state.unplaced.size() == 100);
  double volume = 0.0;
  for (const ObjectState& o : state.objects) {
    CHECK(o.pose.scale <= params.placement.initial_scale);
    CHECK(geometry::is_proper_rotation(o.pose.rotation));
    volume += problem->shapes[o.shape].volume;
  }
  CHECK(volume <= 0.3 + 1e-12);
  // At scale 0.1: check the scaled state directly (the certifier sees scale 1).
  for (size_t a = 0; a < state.objects.size(); ++a) {
    const auto pa = placed_object(*problem, state.objects[a]);
    CHECK_FALSE(problem->container_query->intersects(pa));
    CHECK(problem->container_query->side(state.objects[a].pose.position) == geometry::Side::kInside);
    for (size_t b = a + 1; b < state.objects.size(); ++b)
      CHECK_FALSE(geometry::surfaces_intersect(pa, placed_object(*problem, state.objects[b])));
  }
}

TEST_CASE("initial placement in a torus puts every object inside the torus", "[placement]") {
  Params params;
  std::vector<ShapeInput> shapes;
  shapes.push_back({"sphere.off", geometry::make_sphere(0.1, 12, 6), 30});
  auto problem = build_problem("torus.off", geometry::make_torus(1.0, 0.4), std::move(shapes), params);
  REQUIRE(problem.ok());
  Observer observer;
  const State state = initial_placement(*problem.value(), params, observer);
  REQUIRE(!state.objects.empty());
  for (const ObjectState& o : state.objects)
    CHECK(problem.value()->container_query->side(o.pose.position) == geometry::Side::kInside);
}

TEST_CASE("initial placement is deterministic for a seed", "[placement]") {
  Params params;
  params.seed = 11;
  auto problem = cube_problem(1.0, 0.25, 30, params);
  Observer observer;
  const State a = initial_placement(*problem, params, observer);
  const State b = initial_placement(*problem, params, observer);
  REQUIRE(!a.objects.empty());  // two empty placements would agree vacuously
  REQUIRE(a.objects.size() == b.objects.size());
  CHECK(a.unplaced == b.unplaced);
  for (size_t i = 0; i < a.objects.size(); ++i) {
    CHECK(a.objects[i].candidate == b.objects[i].candidate);
    CHECK(a.objects[i].pose.position == b.objects[i].pose.position);
    CHECK(a.objects[i].pose.rotation == b.objects[i].pose.rotation);
  }
}

TEST_CASE("grid start: 64 equal objects in a box container start on its 4x4x4 lattice", "[placement]") {
  Params params;
  params.lod.edge_ratios = {};
  auto problem = cube_problem(1.0, 0.2, 64, params);
  geometry::Rng rng(1);
  const std::vector<Vec3> sites = grid_sites(*problem, 64, rng);
  REQUIRE(sites.size() == 64);
  std::set<std::array<int, 3>> cells;
  for (const Vec3& s : sites) {
    // Centres of the lattice cells of side 0.25: 0.125, 0.375, 0.625, 0.875.
    std::array<int, 3> idx{};
    for (int a = 0; a < 3; ++a) {
      idx[a] = static_cast<int>(std::floor(s[a] / 0.25));
      CHECK(s[a] == Approx(0.125 + 0.25 * idx[a]).margin(1e-9));
    }
    cells.insert(idx);
  }
  CHECK(cells.size() == 64);
}

TEST_CASE("grid start: in a torus the sites are inside and as many as the objects", "[placement]") {
  Params params;
  params.lod.edge_ratios = {};
  auto pr = build_problem("torus.off", geometry::make_torus(1.0, 0.4, 48, 24),
                          {{"cube.off", geometry::make_cube(0.1), 30}}, params);
  REQUIRE(pr.ok());
  geometry::Rng rng(2);
  const std::vector<Vec3> sites = grid_sites(*pr.value(), 30, rng);
  REQUIRE(sites.size() == 30);
  for (const Vec3& s : sites) CHECK(pr.value()->container_query->side(s) == geometry::Side::kInside);
}

TEST_CASE("the scene-chosen selection counts convex hull volumes; an explicit r counts volumes", "[placement]") {
  // L-pieces of side 0.25 (volume 1/128, their hull larger) in a unit box.
  Params params;
  std::vector<ShapeInput> shapes;
  shapes.push_back({"l.off", geometry::make_l_piece(0.25, 0), 100});
  auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Ones()), std::move(shapes), params);
  REQUIRE(built.ok());
  const Problem& problem = *built.value();
  const Shape& l = problem.shapes[0];
  REQUIRE(l.hull_volume > 1.05 * l.volume);

  geometry::Rng by_scene(3);
  PlacementStats scene_stats;
  params.placement.initial_coverage = 0.0;  // the default
  const std::vector<int> scene = select_for_growth(problem, params, by_scene, &scene_stats);
  CHECK(scene_stats.hull_measure);
  CHECK(scene_stats.coverage_target == 0.3);
  CHECK(int(scene.size()) == int(0.3 / l.hull_volume));

  geometry::Rng by_volume(3);
  PlacementStats volume_stats;
  params.placement.initial_coverage = 0.3;
  const std::vector<int> paper = select_for_growth(problem, params, by_volume, &volume_stats);
  CHECK_FALSE(volume_stats.hull_measure);
  CHECK(int(paper.size()) == int(0.3 / l.volume));
  CHECK(paper.size() > scene.size());
}

TEST_CASE("the scene-chosen selection takes r = 0.4 for convex shapes in a sparse scene, 0.3 in a dense one",
          "[placement]") {
  auto target = [](int count) {
    Params params;
    std::vector<ShapeInput> shapes;
    shapes.push_back({"cube.off", geometry::make_cube(0.2), count});  // volume 0.008 each
    auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Ones()), std::move(shapes), params);
    REQUIRE(built.ok());
    geometry::Rng rng(1);
    PlacementStats stats;
    const std::vector<int> selected = select_for_growth(*built.value(), params, rng, &stats);
    CHECK(std::abs(int(selected.size()) - stats.coverage_target / 0.008) <= 1.0);  // the sum may round past r
    return stats.coverage_target;
  };
  CHECK(target(60) == 0.4);   // 0.48 of the box: sparse
  CHECK(target(100) == 0.3);  // 0.8 of the box: dense, as fig12
}

TEST_CASE("the scene-chosen selection keeps r = 0.3 when one shape is not convex, or r is asked for", "[placement]") {
  auto stats_of = [](int l_pieces, double asked) {
    Params params;
    params.placement.initial_coverage = asked;
    std::vector<ShapeInput> shapes;
    shapes.push_back({"cube.off", geometry::make_cube(0.2), 40});  // 0.32 of the box
    if (l_pieces > 0) shapes.push_back({"l.off", geometry::make_l_piece(0.25, 0), l_pieces});
    auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Ones()), std::move(shapes), params);
    REQUIRE(built.ok());
    if (l_pieces > 0) REQUIRE(solidity(built.value()->shapes[1]) < 0.95);
    geometry::Rng rng(1);
    PlacementStats stats;
    select_for_growth(*built.value(), params, rng, &stats);
    return stats;
  };
  const PlacementStats convex = stats_of(0, 0.0);
  CHECK(convex.coverage_target == 0.4);
  CHECK(convex.sparse_convex);
  const PlacementStats mixed = stats_of(2, 0.0);  // 2 L-pieces: still sparse (0.34 of the box), not all convex
  CHECK(mixed.coverage_target == 0.3);
  CHECK_FALSE(mixed.sparse_convex);
  const PlacementStats asked = stats_of(0, 0.25);  // --initial-coverage 0.25 on the sparse convex scene
  CHECK(asked.coverage_target == 0.25);
  CHECK_FALSE(asked.sparse_convex);
}

namespace {

// Candidates of shapes "a" and "b" (50 cubes of side 0.2 each, in a unit box)
// among the first 12 of the solid-first order (r = 0.1 of volume), after
// setting their solidities by their hull volumes.
std::pair<int, int> solid_first_pick(double solidity_a, double solidity_b) {
  Params params;
  params.placement.initial_coverage = 0.1;
  std::vector<ShapeInput> shapes;
  shapes.push_back({"a.off", geometry::make_cube(0.2), 50});
  shapes.push_back({"b.off", geometry::make_cube(0.2), 50});
  auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Ones()), std::move(shapes), params);
  REQUIRE(built.ok());
  Problem& problem = *built.value();
  problem.shapes[0].hull_volume = problem.shapes[0].volume / solidity_a;
  problem.shapes[1].hull_volume = problem.shapes[1].volume / solidity_b;
  geometry::Rng rng(5);
  int a = 0, b = 0;
  for (int c : select_for_growth(problem, params, rng, nullptr)) (problem.candidates[c] == 0 ? a : b) += 1;
  CHECK(a + b == 12);
  return {a, b};
}

}  // namespace

TEST_CASE("the solid-first order keeps shapes whose solidities differ by rounding noise in the shuffled order",
          "[placement]") {
  // 1 and the next double below it (1 − 1.1e-16): sorted by value, all 12 would be a's.
  const auto [a, b] = solid_first_pick(1.0, std::nextafter(1.0, 0.0));
  CHECK(a > 0);
  CHECK(b > 0);
  // 0.9751 and 0.9749 straddle a line of a 0.05 grid (0.975): rounding to the
  // grid would sort them apart, the tolerance keeps them mixed.
  const auto [high, low] = solid_first_pick(0.9751, 0.9749);
  CHECK(high > 0);
  CHECK(low > 0);
  // A real difference still sorts: 1 before 0.9.
  const auto [solid, hollow] = solid_first_pick(1.0, 0.9);
  CHECK(solid == 12);
  CHECK(hollow == 0);
}

TEST_CASE("solidity classes split where neighbouring solidities differ by more than 0.02", "[placement]") {
  Params params;
  std::vector<ShapeInput> shapes;
  for (const char* name : {"s0.off", "s1.off", "s2.off", "s3.off", "s4.off"})
    shapes.push_back({name, geometry::make_cube(0.1), 1});
  auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Ones()), std::move(shapes), params);
  REQUIRE(built.ok());
  Problem& problem = *built.value();
  const std::array<double, 5> solidities = {0.9, 1.0, 0.985, 0.5, 0.97};
  for (int s = 0; s < 5; ++s) problem.shapes[s].hull_volume = problem.shapes[s].volume / solidities[s];
  // 1.0, 0.985, 0.97 chain within 0.015 steps: one class; 0.9 and 0.5 each their own.
  CHECK(solidity_classes(problem) == std::vector<int>{1, 0, 0, 2, 0});
}

TEST_CASE("the selection takes the most solid shapes first; shapes about as solid stay mixed", "[placement]") {
  // 50 L-pieces (solidity 0.75 or less) and 50 cubes (1) in a unit box; r = 0.1
  // of volume holds 12 cubes.
  auto pick = [](bool solid_first, const geometry::Mesh& second, double hull_noise = 0.0) {
    Params params;
    params.placement.solid_first = solid_first;
    params.placement.initial_coverage = 0.1;
    std::vector<ShapeInput> shapes;
    shapes.push_back({"cube.off", geometry::make_cube(0.2), 50});
    shapes.push_back({"second.off", second, 50});
    auto built = build_problem("box.off", geometry::make_box(Vec3::Zero(), Vec3::Ones()), std::move(shapes), params);
    REQUIRE(built.ok());
    built.value()->shapes[1].hull_volume *= 1.0 + hull_noise;  // rounding in a hull's volume
    geometry::Rng rng(5);
    int cubes = 0, others = 0;
    for (int c : select_for_growth(*built.value(), params, rng, nullptr))
      (built.value()->candidates[c] == 0 ? cubes : others) += 1;
    return std::pair<int, int>(cubes, others);
  };
  const geometry::Mesh l = geometry::make_l_piece(0.25, 0);
  const auto [solid_cubes, solid_ls] = pick(true, l);
  CHECK(solid_cubes > 0);
  CHECK(solid_ls == 0);
  const auto [random_cubes, random_ls] = pick(false, l);
  CHECK(random_ls > 0);
  CHECK(random_cubes > 0);
  // A second convex shape whose solidity is 1 up to rounding is not sorted
  // below the cubes by that noise.
  const auto [cubes, spheres] = pick(true, geometry::make_sphere(0.12, 24, 12), 1e-9);
  CHECK(cubes > 0);
  CHECK(spheres > 0);
}
