#include "engine/fill/placed_scene.h"

#include "engine/continuous/overlap_guard.h"
#include "engine/continuous/overlap_screen.h"
#include "engine/object_geometry.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace ipack::engine {

PlacedScene::PlacedScene(const Problem& problem, double cell) : problem_(problem), cell_(cell > 0.0 ? cell : 1.0) {}

PlacedScene::~PlacedScene() = default;

PlacedScene::Key PlacedScene::key(int x, int y, int z) const {
  // 21 bits per axis: a container 2 million cells wide is far beyond any scene.
  auto part = [](int v) { return static_cast<Key>(v + (1 << 20)) & ((Key(1) << 21) - 1); };
  return (part(x) << 42) | (part(y) << 21) | part(z);
}

std::array<int, 3> PlacedScene::cell_of(const Vec3& p) const {
  return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_)),
          static_cast<int>(std::floor(p.z() / cell_))};
}

void PlacedScene::insert_into_grid(int index) {
  const geometry::Box3& box = placed_[index]->box;
  const auto lo = cell_of(box.lo), hi = cell_of(box.hi);
  for (int x = lo[0]; x <= hi[0]; ++x)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int z = lo[2]; z <= hi[2]; ++z) grid_[key(x, y, z)].push_back(index);
}

void PlacedScene::remove_from_grid(int index) {
  const geometry::Box3& box = placed_[index]->box;
  const auto lo = cell_of(box.lo), hi = cell_of(box.hi);
  for (int x = lo[0]; x <= hi[0]; ++x)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int z = lo[2]; z <= hi[2]; ++z) {
        const auto it = grid_.find(key(x, y, z));
        if (it == grid_.end()) continue;
        it->second.erase(std::remove(it->second.begin(), it->second.end(), index), it->second.end());
        if (it->second.empty()) grid_.erase(it);
      }
}

void PlacedScene::move(int i, const ObjectState& object) {
  remove_from_grid(i);
  const Shape& shape = problem_.shapes[object.shape];
  objects_[i] = object;
  placed_[i] = std::make_unique<geometry::PlacedMesh>(geometry::make_placed_mesh(
      shape.mesh, geometry::transformed_vertices(shape.mesh, object.pose.rigid(shape.centroid)), shape.components));
  {
    const std::lock_guard<std::mutex> lock(query_mutex_);
    query_[i].reset();
  }
  insert_into_grid(i);
}

int PlacedScene::add(const ObjectState& object, const geometry::RigidTransform* pose) {
  const Shape& shape = problem_.shapes[object.shape];
  const geometry::RigidTransform rigid = pose ? *pose : object.pose.rigid(shape.centroid);
  objects_.push_back(object);
  placed_.push_back(std::make_unique<geometry::PlacedMesh>(
      geometry::make_placed_mesh(shape.mesh, geometry::transformed_vertices(shape.mesh, rigid), shape.components)));
  query_.emplace_back();
  const int index = size() - 1;
  insert_into_grid(index);
  return index;
}

void PlacedScene::add_all(const std::vector<ObjectState>& objects, const std::vector<geometry::RigidTransform>& poses) {
  const int first = size(), n = static_cast<int>(objects.size());
  objects_.insert(objects_.end(), objects.begin(), objects.end());
  placed_.resize(first + n);
  query_.resize(first + n);
  tbb::parallel_for(0, n, [&](int j) {
    const Shape& shape = problem_.shapes[objects[j].shape];
    placed_[first + j] = std::make_unique<geometry::PlacedMesh>(geometry::make_placed_mesh(
        shape.mesh, geometry::transformed_vertices(shape.mesh, poses[j]), shape.components));
  });
  for (int j = 0; j < n; ++j) insert_into_grid(first + j);
}

const geometry::MeshQuery& PlacedScene::query(int i) const {
  const std::lock_guard<std::mutex> lock(query_mutex_);
  if (!query_[i]) query_[i] = std::make_unique<geometry::MeshQuery>(*placed_[i]);
  return *query_[i];
}

std::vector<int> PlacedScene::near(const geometry::Box3& box, double margin) const {
  std::vector<int> out;
  const Vec3 pad = Vec3::Constant(margin);
  const auto lo = cell_of(box.lo - pad), hi = cell_of(box.hi + pad);
  for (int x = lo[0]; x <= hi[0]; ++x)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int z = lo[2]; z <= hi[2]; ++z) {
        const auto it = grid_.find(key(x, y, z));
        if (it == grid_.end()) continue;
        for (int i : it->second)
          if (placed_[i]->box.overlaps(box, margin)) out.push_back(i);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double PlacedScene::free_radius(const Vec3& x, double cap) const {
  double r = std::min(cap, problem_.container_query->distance(x));
  geometry::Box3 point;
  point.extend(x);
  std::vector<std::pair<double, int>> order;
  for (int i : near(point, r)) order.push_back({placed_[i]->box.distance(x), i});
  std::sort(order.begin(), order.end());
  for (const auto& [box_distance, i] : order) {
    if (box_distance >= r) break;
    const ObjectState& o = objects_[i];
    const double bound = problem_.shapes[o.shape].level_set->distance_bound(rest_point(problem_, o, x));
    if (bound <= 0.0) return 0.0;  // inside, or too close to tell
    if (bound >= r) continue;
    r = std::min(r, query(i).distance(x));
  }
  return r;
}

bool PlacedScene::is_free(const ObjectState& object) const { return is_free(object, placed_object(problem_, object)); }

bool PlacedScene::is_free(const ObjectState& object, const geometry::PlacedMesh& placed) const {
  return is_free(object, placed, {});
}

bool PlacedScene::is_free(const ObjectState& object, const geometry::PlacedMesh& placed,
                          const std::vector<int>& ignored) const {
  return crossings(object, placed, ignored, false).empty();
}

std::vector<int> PlacedScene::crossed(const ObjectState& object, const geometry::PlacedMesh& placed,
                                      const std::vector<int>& ignored) const {
  return crossings(object, placed, ignored, true);
}

std::vector<int> PlacedScene::crossings(const ObjectState& object, const geometry::PlacedMesh& placed,
                                        const std::vector<int>& ignored, bool all) const {
  const double gap = problem_.solver_clearance();
  std::vector<int> out;
  // Neighbours first: a crossing there is the common failure and cheaper to
  // find than the container's tests.
  for (int i : near(placed.box, gap)) {
    if (std::binary_search(ignored.begin(), ignored.end(), i)) continue;
    if (screen_apart(problem_, object, placed, objects_[i], *placed_[i])) continue;
    if (objects_disjoint(placed, *placed_[i], gap)) continue;
    out.push_back(i);
    if (!all) return out;
  }
  if (!screen_inside_container(problem_, placed) && !inside_container(problem_, placed)) out.push_back(-1);
  return out;
}

}  // namespace ipack::engine
