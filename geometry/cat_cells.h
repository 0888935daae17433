#pragma once
// Chordal Axis Transform (CAT) facets and CDT cells of a labelled
// tetrahedralization (paper §4.2.1, ALGORITHM.md "CAT facets per tetrahedron").
// Label 0 is the container, label j+1 is solver object j.

#include "geometry/mesh.h"

#include <array>

namespace ipack::geometry {

/// Tetrahedralization of labelled sample points.
struct LabelledTets {
  std::vector<Vec3> points;
  std::vector<int> labels;                  ///< one per point
  std::vector<std::array<int, 4>> tets;     ///< finite tetrahedra, point indices
};

/// One CAT facet piece inside one tetrahedron: a planar triangle separating
/// label `owner` (on the side `normal` points to) from label `other`.
/// Non-planar quads of Fig. 2 are split into two triangles.
struct CatTriangle {
  std::array<Vec3, 3> corners;
  Vec3 normal;  ///< unit, toward the owner's side
  int owner = -1;
  int other = -1;
};

/// The CAT triangles of one tetrahedron with the given corner labels, for
/// each owner label present: case 1+3, 2+2, 1+1+2 or 1+1+1+1 of Fig. 2.
/// Returns nothing when all four labels are equal. Each separating facet
/// appears twice, once per owner, with opposite normals.
std::vector<CatTriangle> cat_triangles_of_tet(const std::array<Vec3, 4>& corners, const std::array<int, 4>& labels);

/// Half-space (x - q)·n >= 0; n unit.
struct HalfSpace {
  Vec3 q;
  Vec3 n;
  int other = -1;  ///< label on the far side of the facet (0 = the container)
};

/// Per-point constraints in compressed rows: the half-spaces of point i are
/// planes[offsets[i] .. offsets[i+1]). They are the CAT facets owned by the
/// point's label in every tetrahedron incident to the point, one half-space
/// per facet: the two triangles of a Fig. 2 quad lie on one plane
/// (Σ_X λ = Σ_Y λ in barycentric coordinates), so this is the triangles'
/// constraint set without duplicates. q is the facet's corner mean. Rows
/// follow ascending tetrahedron index, then facet order.
struct PointConstraints {
  std::vector<int> offsets;
  std::vector<HalfSpace> planes;
};

/// Constraints of every point whose label is in [first_label, ...) (label 0,
/// the container, gets none). Parallel over tetrahedra (TBB), deterministic.
PointConstraints cat_point_constraints(const LabelledTets& tets);

/// All CAT triangles of the tetrahedralization (for pictures and tests).
std::vector<CatTriangle> all_cat_triangles(const LabelledTets& tets);

/// CDT cell of each label: indices of the tetrahedra with at least one vertex
/// of that label (paper §4.3). cells[label] for label in [0, max label].
std::vector<std::vector<int>> cdt_cells(const LabelledTets& tets);

}  // namespace ipack::geometry
