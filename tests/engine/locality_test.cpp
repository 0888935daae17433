// Locality (issue 12 §3): a stage step that changes one object touches its
// neighbourhood only — objects far from it keep their poses bit for bit and
// are not even placed — and the relaxation's margin follows the free space.

#include "engine/combinatorial/hole_filling.h"
#include "engine/combinatorial/hole_pool.h"
#include "engine/combinatorial/overlap_relaxation.h"
#include "engine/combinatorial/relaxed_insertion.h"
#include "engine/continuous/growth.h"
#include "engine/continuous/overlap_guard.h"
#include "engine/object_geometry.h"
#include "geometry/shapes.h"

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <atomic>

using namespace ipack;
using namespace ipack::engine;
using geometry::Mat3;
using geometry::Vec3;

namespace {

Params fast_params() {
  Params params;
  params.lod.edge_ratios = {};
  params.threads = 1;
  return params;
}

// `count` cubes of side 0.5 in a row along x, 1 apart, each turned a little
// differently (orthonormalize would change their last bits), in a box of
// 0.9 × 0.9 cross-section (a cube fits at any turn) with room for one more
// cube at the row's end.
struct Row {
  std::unique_ptr<Problem> problem;
  State state;
};

Row cube_row(int count) {
  const Params params = fast_params();
  const double length = count + 1.0;
  auto pr = build_problem("box.off", geometry::make_box(Vec3(0, -0.45, -0.45), Vec3(length, 0.45, 0.45)),
                          {{"cube.off", geometry::make_cube(0.5), count + 1}}, params);
  REQUIRE(pr.ok());
  Row row{std::move(pr.value()), {}};
  for (int k = 0; k < count; ++k) {
    ObjectState o;
    o.candidate = k;
    o.shape = 0;
    o.pose.position = Vec3(k + 0.5, 0.0, 0.0);
    o.pose.rotation = Eigen::AngleAxisd(0.05 + 0.01 * k, Vec3(0.3, 0.5, 0.8).normalized()).toRotationMatrix();
    row.state.objects.push_back(o);
  }
  row.state.unplaced = {count};
  return row;
}

bool same_pose(const ObjectState& a, const ObjectState& b) {
  return a.pose.scale == b.pose.scale && a.pose.rotation == b.pose.rotation && a.pose.position == b.pose.position;
}

}  // namespace

TEST_CASE("locality: insertion by relaxation moves only the newcomer's neighbourhood, far objects bit for bit",
          "[locality]") {
  Row row = cube_row(90);
  const Problem& problem = *row.problem;
  // The last cube pushed 0.1 toward the free end's wall: the newcomer, at the
  // free cell, must push it (and maybe the next) back.
  row.state.objects.back().pose.position.x() += 0.1;
  Params params = fast_params();
  params.relax.attempts = 2;
  Observer observer;
  const State out = insert_by_relaxation(problem, row.state, params, observer);
  REQUIRE(out.objects.size() == row.state.objects.size() + 1);
  CHECK(conflicting_objects(problem, out, std::vector<char>(out.objects.size(), 1)).empty());
  // The 64 cubes nearest to the newcomer may move; the 20 farthest never do.
  int far = 0;
  for (std::size_t k = 0; k < row.state.objects.size(); ++k) {
    if (row.state.objects[k].pose.position.x() > 20.0) continue;
    ++far;
    CHECK(same_pose(out.objects[k], row.state.objects[k]));
  }
  CHECK(far == 20);
}

TEST_CASE("locality: a local growth step places only its neighbourhood and leaves the rest bit for bit",
          "[locality]") {
  Row row = cube_row(20);
  const Problem& problem = *row.problem;
  State state = row.state;
  state.objects[10].pose.scale = 0.7;
  std::vector<char> active(state.objects.size(), 0);
  active[10] = 1;
  Params params = fast_params();
  Observer observer;
  GrowthStats stats;
  const State out = grow_iteration(problem, state, 1.0, params, observer, &stats, active);
  CHECK(out.objects[10].pose.scale > 0.7);
  // The cube and its neighbours within reach (1.5 radii of its box), not the 20.
  CHECK(stats.placed <= 5);
  for (std::size_t k = 0; k < state.objects.size(); ++k)
    if (k != 10) CHECK(same_pose(out.objects[k], state.objects[k]));
}

TEST_CASE("locality: the relaxation's energy of some objects leaves out pairs of the others", "[locality]") {
  Row row = cube_row(6);
  const Problem& problem = *row.problem;
  State state = row.state;
  state.objects[1].pose.position.x() -= 0.7;  // cubes 0 and 1 overlap; the others are apart
  const OverlapRelaxation relaxation(problem, 24, 0.08, 0.01);
  REQUIRE(relaxation.energy(state) > 0.0);
  CHECK(relaxation.energy_of(state, std::vector<char>(state.objects.size(), 1)) == relaxation.energy(state));
  std::vector<char> far(state.objects.size(), 0);
  far[5] = 1;
  CHECK(relaxation.energy_of(state, far) == 0.0);
  std::vector<char> one(state.objects.size(), 0);
  one[1] = 1;
  CHECK(relaxation.energy_of(state, one) > 0.0);
  // Relaxing cube 5 alone settles at once: the overlap of 0 and 1 is not its business.
  const RelaxationResult r = relaxation.relax(state, far, 200);
  CHECK(r.settled);
  for (int k = 0; k < 5; ++k) CHECK(same_pose(r.state.objects[k], state.objects[k]));
}

TEST_CASE("locality: the relaxation's margin shrinks where the free space around the object is tight",
          "[locality]") {
  Row row = cube_row(12);
  const OverlapRelaxation relaxation(*row.problem, 24, 0.08, 0.01);
  const double full = relaxation.margin();
  // A cube in the middle of the row, half a side from its neighbours: ample room.
  CHECK(relaxation_margin(*row.problem, row.state, 6, full) == full);
  // 64 cubes of side 0.2475 on the 4 × 4 × 4 lattice of the unit box: gaps of 0.0025.
  const auto problem = test::cubes_in_unit_box(0.2475, 64);
  REQUIRE(problem);
  State lattice;
  for (int k = 0; k < 64; ++k) {
    ObjectState o;
    o.candidate = k;
    o.shape = 0;
    o.pose.position = Vec3(k % 4 + 0.5, (k / 4) % 4 + 0.5, k / 16 + 0.5) * 0.25;
    lattice.objects.push_back(o);
  }
  const double lattice_full = 0.01 * problem->shapes[0].radius;
  const double m = relaxation_margin(*problem, lattice, 21, lattice_full);  // an inner cube
  CHECK(m < lattice_full);
  CHECK(m >= 0.25 * lattice_full);
}

TEST_CASE("locality: holes found with the level-set screen are empty balls", "[locality]") {
  Row row = cube_row(12);
  const Problem& problem = *row.problem;
  const std::vector<Hole> holes = find_holes(problem, row.state, 4000, 7, 0.0, 3);
  REQUIRE(!holes.empty());
  // The largest is at the free end, clear of every cube (exact distances).
  CHECK(holes.front().centre.x() > 12.0);
  for (const Hole& h : holes)
    for (const ObjectState& o : row.state.objects) {
      const geometry::PlacedMesh m = placed_object(problem, o);
      const geometry::MeshQuery q(m);
      CHECK(q.side(h.centre) == geometry::Side::kOutside);
      CHECK(q.distance(h.centre) >= h.radius * (1.0 - 1e-12));
    }
}

TEST_CASE("locality: a hole pool kept in step measures again only what the change reaches, exactly",
          "[locality]") {
  Row row = cube_row(12);
  const Problem& problem = *row.problem;
  HolePool pool(problem, 3000, 5);
  pool.sync(row.state);
  CHECK(pool.last_measured() == pool.probes().size());
  CHECK(pool.holes(0.0, 6) == keep_apart(pool.probes(), 0.0, 6, {}));
  pool.sync(row.state);  // nothing changed
  CHECK(pool.last_measured() == 0);

  // One cube moves a little, one leaves, one comes at the free end.
  State changed = row.state;
  changed.objects[3].pose.position.y() += 0.1;
  changed.objects.erase(changed.objects.begin() + 7);
  ObjectState newcomer = row.state.objects.back();
  newcomer.candidate = 12;
  newcomer.pose.position.x() = 12.5;
  changed.objects.push_back(newcomer);
  changed.unplaced = {7};
  pool.sync(changed);
  // Their neighbourhoods only: three cells of the thirteen and the probes whose balls reach them.
  CHECK(pool.last_measured() > 0);
  CHECK(pool.last_measured() < pool.probes().size() / 2);
  // Every probe as a fresh measure of the changed state gives it, bit for bit.
  const ExactFreeSpace exact(problem, changed);
  int differ = 0;
  for (const Hole& probe : pool.probes()) differ += probe.radius != exact.radius(probe.centre, false);
  CHECK(differ == 0);
  // The search reads the top of the pool as find_holes' choice over all of it
  // would, also when the first prefix it reads is too short (many balls ask
  // for more than 64 probes each: most cross a larger one).
  for (int count : {1, 6, 20, 40, 60, 400}) {
    INFO(count);
    CHECK(pool.holes(0.0, count) == keep_apart(pool.probes(), 0.0, count, {}));
  }
  CHECK(pool.holes(0.05, 40) == keep_apart(pool.probes(), 0.05, 40, {}));
  const std::vector<Hole> exclude = {pool.holes(0.0, 1).front()};
  CHECK(pool.holes(0.0, 6, exclude) == keep_apart(pool.probes(), 0.0, 6, exclude));
}

TEST_CASE("locality: an interrupted hole pool sync forgets its radii and the next one measures them all",
          "[locality]") {
  Row row = cube_row(12);
  const Problem& problem = *row.problem;
  HolePool pool(problem, 3000, 5);
  std::atomic<int> asked{0};  // asked from the sync's threads
  CHECK_FALSE(pool.sync(row.state, [&] { return ++asked > 2; }));
  CHECK(asked > 2);
  CHECK(pool.holes(0.0, 6).empty());  // no radius kept from a part-measured sync
  CHECK(pool.sync(row.state, [] { return false; }));
  CHECK(pool.last_measured() == pool.probes().size());
  const ExactFreeSpace exact(problem, row.state);
  int differ = 0;
  for (const Hole& probe : pool.probes()) differ += probe.radius != exact.radius(probe.centre, false);
  CHECK(differ == 0);
}

TEST_CASE("locality: the hole pool takes over where a scene needs more probes than the search draws",
          "[locality]") {
  CHECK_FALSE(wants_hole_pool(1000, 4000));
  CHECK(wants_hole_pool(1001, 4000));
}
