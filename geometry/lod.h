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
/// reach the ratio (tiny meshes) are dropped; the result is sorted by ratio.
Result<std::vector<LodLevel>> build_lod_chain(const Mesh& mesh, const std::vector<double>& edge_ratios);

/// The paper's ρ(k) = α (1 + α^(1/β) − k)^(−β): the fraction of edges to keep at scale k.
double lod_edge_ratio(double scale, double alpha, double beta);

/// Index of the coarsest level whose edge_ratio >= ratio (the last level if none is coarser).
int choose_lod_level(const std::vector<LodLevel>& chain, double ratio);

}  // namespace ipack::geometry
