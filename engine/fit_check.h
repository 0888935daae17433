#pragma once
// Which shapes can never fit the container at full size, whatever their pose:
// cheap necessary tests (volume, length along any direction, and for
// restricted rotations the extents that cannot turn), so that such a part is
// named with the reason and a scale that would fit, instead of being tried
// for the whole run and left out without a word.

#include "engine/rotation_mode.h"
#include "geometry/exact_intersect.h"
#include "geometry/mesh.h"

#include <optional>
#include <string>

namespace ipack::engine {

/// A shape left out because it cannot fit, with what a user needs to act on it.
struct Misfit {
  std::string source;      ///< the shape's path as given
  int count = 0;           ///< copies asked for
  std::string reason;      ///< e.g. "it is 3 long and no two points of the container are more than 1.73 apart"
  double max_scale = 0.0;  ///< above this scale it cannot fit (the tests' bound; necessary, not sufficient)
  double fit_scale = 0.0;  ///< at this scale it fits in the container's largest ball found (sufficient; 0: none found)
};

/// What bounds any placement in the container, measured once.
struct ContainerReach {
  double volume = 0.0;
  geometry::Vec3 size = geometry::Vec3::Zero();  ///< extents of its bounding box
  double diameter = 0.0;  ///< no two points of the container are farther apart (exact for <= 4000 vertices, else its box's diagonal)
  double horizontal_diameter = 0.0;  ///< the same in the xy plane
  geometry::Vec3 deepest = geometry::Vec3::Zero();  ///< an interior point far from the wall
  double depth = 0.0;  ///< its distance to the wall: a ball of this radius around it is inside (0: none found)
};

/// The container's interior point farthest from its surface, approximately:
/// the best of a 16^3 grid over `box`, refined by four finer grids around it.
/// @param query the container's exact queries
/// @param box   the container's bounding box
/// @param depth set to the point's distance to the surface (<= 0: no interior grid point)
/// @return the point
geometry::Vec3 deepest_point(const geometry::MeshQuery& query, const geometry::Box3& box, double* depth);

/// @param container the checked container mesh
/// @param query     exact queries on it, to search its deepest point; null:
///                  not searched (depth 0), which saves about 5000 queries
/// @param volume    its volume
ContainerReach container_reach(const geometry::Mesh& container, const geometry::MeshQuery* query, double volume);

/// Whether a shape certainly cannot fit the container at full size.
/// @param shape          the checked shape mesh
/// @param volume         its volume
/// @param radius         largest distance of a vertex from its pivot (volume centroid)
/// @param mode           how it may turn: kZ keeps its height, kNone its box
/// @param reach          the container's bounds
/// @param wall_clearance gap the wall asks for, in mesh units
/// @return nullopt when it may fit; otherwise reason, max_scale and fit_scale
///         (source and count are the caller's to fill)
std::optional<Misfit> cannot_fit(const geometry::Mesh& shape, double volume, double radius, RotationMode mode,
                                 const ContainerReach& reach, double wall_clearance);

}  // namespace ipack::engine
