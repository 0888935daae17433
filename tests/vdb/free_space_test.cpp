#include "vdb/free_space.h"

#include "geometry/exact_intersect.h"
#include "geometry/random.h"
#include "geometry/shapes.h"
#include "geometry/transform.h"

#include <catch2/catch.hpp>

#include <memory>

using namespace ipack;
using geometry::Vec3;

namespace {

struct Placed {
  geometry::ScaledPose pose;
  geometry::PlacedMesh mesh;
  std::unique_ptr<geometry::MeshQuery> query;
};

// An object of `shape` (pivot = its centroid) at `pose`, for the exact distances.
Placed place(const geometry::Mesh& shape, const geometry::ScaledPose& pose) {
  Placed out;
  out.pose = pose;
  const Vec3 pivot = geometry::volume_centroid(shape);
  std::vector<Vec3> points;
  for (const Vec3& v : shape.vertices) points.push_back(pose.apply(v, pivot));
  out.mesh = geometry::make_placed_mesh(shape, std::move(points));
  out.query = std::make_unique<geometry::MeshQuery>(out.mesh);
  return out;
}

// Exact distance to the boundary of W for a point inside the box [lo, hi] and outside every object.
double exact_free(const Vec3& p, const Vec3& lo, const Vec3& hi, const std::vector<Placed>& objects) {
  double d = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
  for (const Placed& o : objects) {
    if (o.query->side(p) != geometry::Side::kOutside) return -1.0;
    d = std::min(d, o.query->distance(p));
  }
  return d;
}

geometry::ScaledPose pose_at(const Vec3& position, double scale, const Vec3& angles) {
  geometry::ScaledPose pose;
  pose.position = position;
  pose.scale = scale;
  pose.rotation = geometry::paper_rotation(angles);
  return pose;
}

// Ellipsoids (radius ≤ 0.5) on the centres of a grid of 1.25-wide cells in
// [0, cells·1.25]³, turned and scaled at random, the cell `skip` left empty.
struct GridScene {
  geometry::Mesh container, shape;
  Vec3 lo, hi;
  std::vector<Placed> objects;
};

GridScene grid_scene(int cells, int skip, std::uint64_t seed) {
  GridScene scene;
  scene.lo = Vec3::Zero();
  scene.hi = Vec3::Constant(1.25 * cells);
  scene.container = geometry::make_box(scene.lo, scene.hi);
  scene.shape = geometry::make_ellipsoid(0.5, 0.35, 0.25, 24, 12);
  int index = 0;
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i, ++index) {
        if (index == skip) continue;
        // Seeded by the cell, so a corner's neighbourhood is the same in any grid size.
        geometry::Rng rng(seed * 1000003u + i + 101u * j + 10007u * k);
        const Vec3 angles(geometry::uniform(rng, 0, 3), geometry::uniform(rng, 0, 3), geometry::uniform(rng, 0, 3));
        scene.objects.push_back(
            place(scene.shape, pose_at(1.25 * Vec3(i + 0.5, j + 0.5, k + 0.5), geometry::uniform(rng, 0.7, 1.0), angles)));
      }
  return scene;
}

// The scene's field; `ids` (may be null) receives each object's instance id.
vdb::FreeSpaceField field_of(const GridScene& scene, double h, std::vector<int>* ids = nullptr) {
  vdb::FreeSpaceField field(scene.container, h);
  const int shape = field.add_shape(scene.shape);
  const Vec3 pivot = geometry::volume_centroid(scene.shape);
  // In random order: each voxel then changes hands O(log n) times, not O(n)
  // as when a sweep keeps flooding the empty rest.
  std::vector<std::size_t> order(scene.objects.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  geometry::Rng rng(3);
  for (std::size_t q = order.size(); q > 1; --q) std::swap(order[q - 1], order[geometry::uniform_index(rng, q)]);
  if (ids) ids->assign(order.size(), -1);
  for (std::size_t q : order) {
    const int id = field.insert(shape, scene.objects[q].pose, pivot);
    if (ids) (*ids)[q] = id;
  }
  return field;
}

}  // namespace

TEST_CASE("free space field: distances within the stated bound of the exact ones on random points", "[vdb]") {
  const GridScene scene = grid_scene(3, -1, 3);
  const double h = 0.05;
  const vdb::FreeSpaceField field = field_of(scene, h);
  geometry::Rng rng(11);
  int checked = 0;
  double worst = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 p(geometry::uniform(rng, 0.0, 3.75), geometry::uniform(rng, 0.0, 3.75), geometry::uniform(rng, 0.0, 3.75));
    const double exact = exact_free(p, scene.lo, scene.hi, scene.objects);
    if (exact < 0.0) continue;  // inside an object: the field is negative there, checked below
    worst = std::max(worst, std::abs(field.distance(p) - exact));
    ++checked;
  }
  CHECK(checked > 1500);
  CHECK(worst <= field.error_bound());
  // Inside an object and outside the container the field is negative.
  CHECK(field.distance(scene.objects.front().pose.position) < 0.0);
  CHECK(field.distance(Vec3(-0.05, 1.0, 1.0)) < 0.0);
}

TEST_CASE("free space field: the empty cell of a grid is its largest hole", "[vdb]") {
  // Cell 13 is the centre of the 3×3×3 grid: its empty ball is centred at
  // (1.875, 1.875, 1.875) and reaches the neighbours' surfaces, ≥ 1.25 − 0.5 away.
  const GridScene scene = grid_scene(3, 13, 3);
  const vdb::FreeSpaceField field = field_of(scene, 0.05);
  const std::vector<vdb::Ball> holes = field.holes(0.1, 10);
  REQUIRE(!holes.empty());
  const Vec3 centre = Vec3::Constant(1.875);
  const double exact = exact_free(holes.front().centre, scene.lo, scene.hi, scene.objects);
  CHECK((holes.front().centre - centre).norm() < 0.3);
  CHECK(holes.front().radius >= 0.75 - field.error_bound());
  CHECK(std::abs(holes.front().radius - exact) <= field.error_bound());
  // Largest first, none crossing a larger one.
  for (std::size_t a = 0; a < holes.size(); ++a)
    for (std::size_t b = a + 1; b < holes.size(); ++b) {
      CHECK(holes[a].radius >= holes[b].radius);
      CHECK((holes[a].centre - holes[b].centre).norm() >= holes[a].radius + holes[b].radius);
    }
  CHECK(field.holes(0.1, 2).size() == 2);
  CHECK(field.holes(5.0, 10).empty());
}

TEST_CASE("free space field: insert then remove gives back the old field, and move is remove plus insert", "[vdb]") {
  const GridScene scene = grid_scene(3, 13, 5);
  std::vector<int> ids;
  vdb::FreeSpaceField field = field_of(scene, 0.05, &ids);
  geometry::Rng rng(2);
  std::vector<Vec3> points;
  for (int n = 0; n < 4000; ++n)
    points.push_back(
        Vec3(geometry::uniform(rng, 0.0, 3.75), geometry::uniform(rng, 0.0, 3.75), geometry::uniform(rng, 0.0, 3.75)));
  std::vector<double> before;
  for (const Vec3& p : points) before.push_back(field.distance(p));
  const Vec3 pivot = geometry::volume_centroid(scene.shape);
  const int id = field.insert(0, pose_at(Vec3::Constant(1.875), 1.0, Vec3(0.3, 0.2, 0.1)), pivot);
  CHECK(field.distance(Vec3::Constant(1.875)) < 0.0);
  CHECK(field.instances() == 27);
  field.remove(id);
  CHECK(field.instances() == 26);
  int differ = 0;
  for (std::size_t n = 0; n < points.size(); ++n) differ += field.distance(points[n]) != before[n];
  CHECK(differ == 0);
  // A resident moved into the hole and back: the same field again.
  const geometry::ScaledPose home = scene.objects[4].pose;
  field.move(ids[4], pose_at(Vec3::Constant(1.875), 0.9, Vec3(1, 2, 3)), pivot);
  CHECK(field.distance(Vec3::Constant(1.875)) < 0.0);
  CHECK(field.distance(home.position) > 0.2);
  field.move(ids[4], home, pivot);
  differ = 0;
  for (std::size_t n = 0; n < points.size(); ++n) differ += field.distance(points[n]) != before[n];
  CHECK(differ == 0);
}

TEST_CASE("free space field: an insert visits only voxels near the instance, as many in a scene 7 times larger", "[vdb]") {
  const Vec3 pivot = [] { return geometry::volume_centroid(geometry::make_ellipsoid(0.5, 0.35, 0.25, 24, 12)); }();
  long visited[2] = {0, 0}, voxels[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    const int cells = s == 0 ? 3 : 6;
    const GridScene scene = grid_scene(cells, 0, 7);  // the corner cell left empty
    vdb::FreeSpaceField field = field_of(scene, 0.1);
    field.insert(0, pose_at(Vec3::Constant(0.625), 0.8, Vec3(0.1, 0.2, 0.3)), pivot);
    visited[s] = field.last_update().visited;
    voxels[s] = field.voxels();
    // What it changed is near it: inside its box grown by the hole's size.
    CHECK(field.last_update().changed <= visited[s]);
  }
  CHECK(voxels[1] > 6 * voxels[0]);
  // The instance's box (~10³ voxels) and the hole's shell around it.
  CHECK(visited[0] < voxels[0] / 10);
  CHECK(std::abs(visited[1] - visited[0]) < visited[0] / 10);
}

TEST_CASE("free space field: a shape's inscribed radius and memory", "[vdb]") {
  vdb::FreeSpaceField field(geometry::make_box(Vec3::Zero(), Vec3::Constant(2.0)), 0.05);
  const int sphere = field.add_shape(geometry::make_sphere(0.5, 48, 24));
  const int slab = field.add_shape(geometry::make_box(Vec3::Zero(), Vec3(1.0, 1.0, 0.2)));
  CHECK(field.inscribed_radius(sphere) == Approx(0.5).margin(0.03));
  CHECK(field.inscribed_radius(slab) == Approx(0.1).margin(0.03));
  CHECK(field.voxels() > 40L * 40 * 40);
  CHECK(field.memory_bytes() >= 16 * field.voxels());
  // The empty container's largest ball: its centre, radius 1.
  const std::vector<vdb::Ball> holes = field.holes(0.0, 1);
  REQUIRE(holes.size() == 1);
  CHECK((holes.front().centre - Vec3::Constant(1.0)).norm() < 0.06);
  CHECK(holes.front().radius == Approx(1.0).margin(0.06));
}

TEST_CASE("free space field: a container's inner shell is an obstacle", "[vdb]") {
  geometry::Mesh obstacle = geometry::make_box(Vec3::Constant(1.0), Vec3::Constant(2.0));
  geometry::flip_orientation(obstacle);  // an inner shell faces into the obstacle
  const geometry::Mesh container = geometry::merge_meshes({geometry::make_box(Vec3::Zero(), Vec3::Constant(3.0)), obstacle});
  const vdb::FreeSpaceField field(container, 0.05);
  CHECK(field.distance(Vec3::Constant(1.5)) < 0.0);
  CHECK(field.distance(Vec3(0.5, 1.5, 1.5)) == Approx(0.5).margin(field.error_bound()));
  CHECK(field.distance(Vec3(1.5, 1.5, 2.6)) == Approx(0.4).margin(field.error_bound()));
}
