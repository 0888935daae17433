#pragma once
// Exact intersection and containment of placed triangle meshes. The
// coordinates are taken exactly as the doubles given; the predicates are
// exact (CGAL Epick), only distances are approximate. CGAL stays in the .cpp.

#include "geometry/mesh.h"

#include <memory>
#include <optional>

namespace ipack::geometry {

/// A mesh in world coordinates: its own copy of the points, the faces of the
/// source mesh (which must outlive it), the bounding box of the points and one
/// vertex per connected component (component_representatives).
struct PlacedMesh {
  std::vector<Vec3> points;
  const std::vector<Face>* faces = nullptr;
  Box3 box;
  std::shared_ptr<const std::vector<int>> components;  ///< shared by every placement of one mesh
};

/// Places `mesh` with points already in world coordinates (same order as
/// mesh.vertices). `components` are mesh's component representatives when the
/// caller has them (computed here otherwise).
PlacedMesh make_placed_mesh(const Mesh& mesh, std::vector<Vec3> world_points,
                            std::shared_ptr<const std::vector<int>> components = nullptr);

/// True when a component of `x` lies in the solid bounded by `y` or on its
/// surface, assuming the two surfaces do not meet (then each component of x
/// is inside y or outside it as a whole, and its representative decides).
/// Exact; builds a MeshQuery of y only when some representative of x lies in
/// y's box.
bool component_inside(const PlacedMesh& x, const PlacedMesh& y);

/// A pair of intersecting triangles, by face index in each mesh.
struct TrianglePair {
  int face_a = -1;
  int face_b = -1;
};

/// First pair of closed triangles of `a` and `b` that share a point (touching
/// counts as intersecting), or nothing. Broad phase over triangle boxes
/// (CGAL box_intersection_d), so the cost follows the close triangle pairs.
std::optional<TrianglePair> first_surface_intersection(const PlacedMesh& a, const PlacedMesh& b);

/// True when first_surface_intersection finds a pair.
inline bool surfaces_intersect(const PlacedMesh& a, const PlacedMesh& b) {
  return first_surface_intersection(a, b).has_value();
}

/// Where a point lies relative to a closed mesh.
enum class Side { kInside, kOnBoundary, kOutside };

/// Reusable exact queries against one closed placed mesh (an AABB tree inside).
/// Build once, query from many threads.
class MeshQuery {
 public:
  /// `mesh` must stay alive and unchanged while the query is used.
  explicit MeshQuery(const PlacedMesh& mesh);
  ~MeshQuery();
  MeshQuery(MeshQuery&&) noexcept;
  MeshQuery& operator=(MeshQuery&&) noexcept;

  /// Exact side of p (robust ray parity, CGAL Side_of_triangle_mesh).
  Side side(const Vec3& p) const;
  /// Unsigned distance from p to the surface (double precision).
  double distance(const Vec3& p) const;
  /// Closest point of the surface to p (double precision); p itself for an empty mesh.
  Vec3 closest_point(const Vec3& p) const;
  /// Closest points of the triangles closer to p than `radius`, one per
  /// direction seen from p: nearest first, a point is skipped when its
  /// direction from p is within acos(same_direction_cos) of one already
  /// taken. These are the local tangent planes of the surface around p: in a
  /// corner the single closest point gives only one of its faces, while on a
  /// smooth, finely meshed surface every nearby triangle says the same.
  /// @param p query point (not on the surface)
  /// @param radius search distance
  /// @param same_direction_cos cosine under which two directions are distinct
  /// @param out receives the points, nearest first (cleared first)
  void nearby_points(const Vec3& p, double radius, double same_direction_cos, std::vector<Vec3>& out) const;
  /// True when any triangle of `other` meets a triangle of this mesh (exact).
  bool intersects(const PlacedMesh& other) const;
  /// Smallest distance from this surface to `other`'s, over triangle pairs
  /// whose boxes are within `cutoff` (+inf when none is). Uses the tree to
  /// find this mesh's nearby triangles, so it suits a large container.
  /// @param other mesh to measure against
  /// @param cutoff screen distance
  /// @return distance (double precision) or +inf
  double surface_distance(const PlacedMesh& other, double cutoff) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// component_inside with the query of `y` built already, for a caller that
/// holds one (the validator builds each item's query once for all its pairs).
/// @param x mesh whose component representatives are tested
/// @param y mesh whose solid is tested against
/// @param query_of_y a MeshQuery of `y`
/// @return as component_inside(x, y)
bool component_inside(const PlacedMesh& x, const PlacedMesh& y, const MeshQuery& query_of_y);

/// Smallest distance between the surfaces of a and b, considering only
/// triangle pairs whose boxes are within `cutoff`; returns +inf when none is.
double surface_distance(const PlacedMesh& a, const PlacedMesh& b, double cutoff);

}  // namespace ipack::geometry
