#pragma once
// The packing problem: checked container and shapes, built once and read by
// every stage.

#include "engine/fit_check.h"
#include "engine/params.h"
#include "engine/rotation_mode.h"
#include "geometry/exact_intersect.h"
#include "geometry/lod.h"
#include "geometry/result.h"
#include "vdb/level_set.h"

#include <memory>
#include <string>

namespace ipack::engine {

using geometry::Mat3;
using geometry::Mesh;
using geometry::Vec3;

/// Exact surface queries of a shape's original mesh in its rest coordinates,
/// built once: growth maps a world point into an object's rest frame
/// (rest_point) and asks these, instead of building a tree of every placed
/// copy at every step. Owns its copy of the mesh, so the Shape may move.
struct RestSurface {
  explicit RestSurface(const Mesh& mesh);
  RestSurface(const RestSurface&) = delete;
  RestSurface& operator=(const RestSurface&) = delete;
  Mesh mesh;
  geometry::PlacedMesh placed;  ///< `mesh` at the identity
  geometry::MeshQuery query;    ///< on `placed`
};

/// One input shape (several candidates may share it).
struct Shape {
  std::string source;           ///< path as given (written to the layout)
  Mesh mesh;                    ///< checked original mesh
  double volume = 0.0;
  /// Volume of the convex hull of its vertices: the room a spindly or
  /// branching shape keeps from others (the initial selection counts it).
  double hull_volume = 0.0;
  Vec3 centroid = Vec3::Zero(); ///< volume centroid: the pivot of every pose
  double radius = 0.0;          ///< max distance of a vertex from the centroid
  /// Coarsest first; the last is the solver's finest level: the original, or
  /// its proxy when the original has more than LodParams::max_solver_vertices.
  std::vector<geometry::LodLevel> lods;
  /// Surface samples (rest coordinates) of each LOD level, vertices first.
  std::vector<std::vector<Vec3>> lod_samples;
  /// One vertex per connected component of `mesh` (every placement shares it).
  std::shared_ptr<const std::vector<int>> components;
  /// Signed distance field of the original mesh in rest coordinates (voxel
  /// radius / Params::screen_voxels_per_radius), for the guard's overlap screen.
  std::shared_ptr<const vdb::LevelSet> level_set;
  /// The original mesh's exact queries in rest coordinates (growth's neighbour planes).
  std::shared_ptr<const RestSurface> rest_surface;
  /// How every stage may turn objects of this shape (restrict_rotation).
  RotationMode rotation = RotationMode::kFree;
};

/// Volume over convex hull volume, in (0, 1]: how much of the room it keeps
/// from others a shape fills.
inline double solidity(const Shape& shape) { return shape.volume / shape.hull_volume; }

struct Problem {
  std::string container_source;
  Mesh container;
  double container_volume = 0.0;
  geometry::Box3 container_box;
  std::unique_ptr<geometry::PlacedMesh> container_placed;  ///< identity placement
  std::unique_ptr<geometry::MeshQuery> container_query;    ///< exact side/intersection queries
  std::unique_ptr<vdb::LevelSet> container_level_set;       ///< for the guard's inside screen
  std::vector<Shape> shapes;
  std::vector<int> candidates;  ///< shape index of every candidate object
  /// Shapes asked for that cannot fit at full size (fit_check.h): they are
  /// not among `shapes` and have no candidates; reports name them.
  std::vector<Misfit> misfits;
  /// Copies asked for in all: the candidates and the misfits' copies.
  int requested() const {
    int n = int(candidates.size());
    for (const Misfit& m : misfits) n += m.count;
    return n;
  }
  /// What the float files written from the layout (STL, and the 3MF build of
  /// build_file.h, whose transforms get 6 significant digits) need on top of
  /// the asked gaps to certify as written: 2.5 times
  /// geometry::written_build_shift of the largest shape radius and the
  /// container's coordinates (two parts may each move by one shift).
  double written_margin = 0.0;
  /// The gap every result keeps between items, certified: the asked one
  /// (Params::clearance) plus written_margin.
  double clearance = 0.0;
  /// The gap every result keeps to the container's wall, certified: the
  /// asked one (Params::wall_clearance, by default Params::clearance) plus
  /// written_margin.
  double wall_clearance = 0.0;
  /// The gaps the solver's own checks keep: half a margin above the
  /// certified ones, so that what they passed the certifier passes (their
  /// distances are summed in other orders).
  double solver_clearance() const { return clearance + 0.5 * written_margin; }
  double solver_wall_clearance() const { return wall_clearance + 0.5 * written_margin; }
  /// The gaps asked by the user, which the growth programs keep room for.
  double asked_clearance() const { return clearance - written_margin; }
  double asked_wall_clearance() const { return wall_clearance - written_margin; }
};

/// A shape and how many candidates of it to consider.
struct ShapeInput {
  std::string path;  ///< for messages and the layout
  Mesh mesh;         ///< already read and checked
  int count = 1;
  RotationMode rotation = RotationMode::kFree;
};

/// Builds LOD chains and samples. A shape that cannot fit the container at
/// full size (cannot_fit) is left out and listed in Problem::misfits. Fails on
/// a container or shape the solver cannot use (zero volume), and when no
/// shape can fit (kInvalidArgument naming each with its reason).
Result<std::unique_ptr<Problem>> build_problem(std::string container_path, Mesh container,
                                               std::vector<ShapeInput> shapes, const Params& params);

}  // namespace ipack::engine
