#pragma once
// The objects of a fill job, placed once: their world meshes, exact queries
// and a uniform grid over their boxes, so that a newcomer is checked against
// its neighbours only and the cost of a check does not grow with the scene.

#include "engine/problem.h"
#include "engine/state.h"
#include "geometry/exact_intersect.h"

#include <array>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

namespace ipack::engine {

class PlacedScene {
 public:
  /// @param problem outlives the scene
  /// @param cell    side of the broad-phase grid's cells (about the largest object's diameter)
  PlacedScene(const Problem& problem, double cell);
  ~PlacedScene();
  PlacedScene(const PlacedScene&) = delete;
  PlacedScene& operator=(const PlacedScene&) = delete;

  /// Adds `object` (scale 1) placed at `pose` exactly (world = R·v + t by
  /// the layout's arithmetic), or at object.pose.rigid() when `pose` is null.
  /// @return its index
  int add(const ObjectState& object, const geometry::RigidTransform* pose = nullptr);
  /// Adds many at once (placed meshes and queries built in parallel), each at
  /// its exact pose. Same indices as calling add() in order.
  void add_all(const std::vector<ObjectState>& objects, const std::vector<geometry::RigidTransform>& poses);
  /// Object i moved (`fill --move near`): it becomes `object` (scale 1) at
  /// object.pose.rigid(), its box and grid cells follow. Same index.
  void move(int i, const ObjectState& object);

  int size() const { return static_cast<int>(objects_.size()); }
  const ObjectState& object(int i) const { return objects_[i]; }
  const geometry::PlacedMesh& placed(int i) const { return *placed_[i]; }
  /// Exact side and distance queries of object i (an AABB tree, built on
  /// first use: most objects of a large scene never need one). Thread-safe.
  const geometry::MeshQuery& query(int i) const;

  /// Indices of the objects whose box comes within `margin` of `box`, ascending.
  std::vector<int> near(const geometry::Box3& box, double margin) const;

  /// Distance from x to the nearest surface (container or object), up to
  /// `cap`: exact (AABB trees) where it exceeds what the objects' level sets
  /// tell; 0 inside an object or within a few voxels of its surface.
  /// @param x a point inside the container
  double free_radius(const Vec3& x, double cap) const;

  /// True when `object` at its pose lies inside the container and keeps
  /// problem.solver_clearance() from every object of the scene (level-set
  /// screen first, exact tests for what it cannot clear; broad phase by the grid).
  bool is_free(const ObjectState& object) const;
  /// is_free for an object already placed (its world mesh at its pose).
  bool is_free(const ObjectState& object, const geometry::PlacedMesh& placed) const;
  /// is_free ignoring the scene's objects listed in `ignored` (ascending):
  /// those that move with `object` and are checked at their new poses.
  bool is_free(const ObjectState& object, const geometry::PlacedMesh& placed, const std::vector<int>& ignored) const;
  /// What is_free(object, placed, ignored) tests, all of it: the objects
  /// `object` comes within the clearance of, ascending, then -1 when it is
  /// not inside the container (empty: free).
  std::vector<int> crossed(const ObjectState& object, const geometry::PlacedMesh& placed,
                           const std::vector<int>& ignored) const;

 private:
  using Key = long long;
  Key key(int x, int y, int z) const;
  void insert_into_grid(int index);
  void remove_from_grid(int index);
  std::array<int, 3> cell_of(const Vec3& p) const;
  /// crossed(), or only the first crossing found when !all.
  std::vector<int> crossings(const ObjectState& object, const geometry::PlacedMesh& placed,
                             const std::vector<int>& ignored, bool all) const;

  const Problem& problem_;
  double cell_;
  std::vector<ObjectState> objects_;
  std::vector<std::unique_ptr<geometry::PlacedMesh>> placed_;
  mutable std::vector<std::unique_ptr<geometry::MeshQuery>> query_;
  mutable std::mutex query_mutex_;
  std::unordered_map<Key, std::vector<int>> grid_;
};

}  // namespace ipack::engine
