#pragma once
// Level-of-detail chain of a shape (paper §4.2.3): meshes simplified with the
// Lindstrom–Turk cost (CGAL Surface_mesh_simplification), finest last.

#include "geometry/mesh.h"
#include "geometry/result.h"

namespace ipack::geometry {

struct LodLevel {
  Mesh mesh;
  double edge_ratio = 1.0;  ///< edges of this level / edges of the original
};

/// Levels for the given edge ratios (each in (0, 1]); the original mesh is
/// always the last level with ratio 1. Levels whose simplification cannot
/// reach the ratio (tiny meshes: no level goes below 12 vertices) and levels
/// no coarser than a finer one are dropped; the result is sorted by ratio.
/// edge_ratio holds the achieved ratio. Fails (kInvalidArgument) on a ratio
/// outside (0, 1], (kNonManifold, kBadIndex, kEmpty) on a mesh that is not
/// a manifold triangle mesh.
Result<std::vector<LodLevel>> build_lod_chain(const Mesh& mesh, const std::vector<double>& edge_ratios);

/// Lindstrom–Turk simplification to at most `target_vertices` vertices (exactly
/// that many for a closed mesh unless a collapse would break the topology).
/// Returns the mesh unchanged when it already has no more vertices.
/// Fails (kInvalidArgument) when the target is below 4, (kNonManifold,
/// kBadIndex, kEmpty) when the mesh cannot be converted to a halfedge mesh.
Result<Mesh> simplify_mesh(const Mesh& mesh, int target_vertices);

/// The paper's ρ(k) = α (1 + α^(1/β) − k)^(−β): the fraction of edges to keep at scale k.
double lod_edge_ratio(double scale, double alpha, double beta);

/// Index of the coarsest level whose edge_ratio >= ratio (the last level if none is coarser).
int choose_lod_level(const std::vector<LodLevel>& chain, double ratio);

}  // namespace ipack::geometry
