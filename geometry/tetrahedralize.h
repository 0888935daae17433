#pragma once
// Delaunay tetrahedralization of labelled surface samples.

#include "geometry/cat_cells.h"
#include "geometry/result.h"

#include <cstdint>

namespace ipack::geometry {

struct TetrahedralizeParams {
  /// Relative jitter of the samples (times the bounding-box diagonal), seeded;
  /// breaks the co-sphericity of cube corners and sphere tessellations that
  /// makes Delaunay slow (ALGORITHM.md, "Degenerate inputs").
  double jitter = 1e-7;
  std::uint64_t seed = 1;
  /// Insert in parallel (CGAL::Parallel_tag, TBB). Off by default: on the
  /// 2-core target the lock contention made it 2-5x slower than sequential
  /// (55k points). The output is identical either way (canonical order).
  bool parallel = false;
};

/// Tetrahedralizes the points (all finite cells kept). The CAT only needs
/// point samples, for which the constrained Delaunay tetrahedralization of the
/// paper equals the Delaunay one (there are no constraint segments or facets),
/// so CGAL's Delaunay_triangulation_3 is used (faster than TetGen and does not
/// crash on degenerate input). Points keep their order; the jitter changes the
/// connectivity only, `points` in the result are the input points.
/// Tetrahedra are positively oriented, each starts with its smallest index,
/// and the list is sorted (deterministic for any thread count).
/// Fails (kInvalidArgument) on fewer than 4 points, all coplanar, or non-finite input.
Result<LabelledTets> tetrahedralize(std::vector<Vec3> points, std::vector<int> labels, const TetrahedralizeParams& params = {});

}  // namespace ipack::geometry
