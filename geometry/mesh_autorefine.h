#pragma once
// Autorefinement of a self-intersecting closed mesh, apart from the rest of
// the repair (mesh_repair.cpp) because it is built with CGAL's preconditions
// on: CGAL 5.5's autorefinement dereferences bad handles on configurations
// it does not handle, and with CGAL_DEBUG a precondition throws first.

#include "geometry/mesh.h"

namespace ipack::geometry {

/// Cuts `mesh` along its self-intersections and keeps the outer surface
/// (CGAL's experimental::autorefine_and_remove_self_intersections, exact
/// constructions), rounded back to doubles: rounding can bring an
/// intersection back, so the caller checks again.
/// @param mesh  a closed triangle mesh; replaced by the result on success
/// @return true when CGAL reports every self-intersection fixed; false (and
///         `mesh` untouched) when it reports failure or throws
bool autorefine_mesh(Mesh& mesh);

}  // namespace ipack::geometry
