#pragma once
// Certifying a 3MF build as written, the file a printer gets: what is
// certified is what gets printed, float coordinates and all.

#include "engine/validate.h"

#include <string>
#include <vector>

namespace ipack::engine {

/// The report on a build, with what it needs to name the items.
struct BuildValidation {
  ValidationReport report;        ///< item indices are build item indices, in the file's order
  std::vector<int> item_objects;  ///< per build item, the index of the mesh object it places
};

/// Reads a 3MF build (geometry::read_3mf_build) and a container mesh, checks
/// every mesh object (closed, manifold, ... as for layouts) and certifies the
/// build items: item i is object item_objects[i] at world = L·v + t with the
/// item's transform exactly as the file stores it (floats widened to double).
/// A linear part L farther than geometry::kWrittenRotationDefect (or the
/// options' tolerance, if larger) from a proper rotation is a kBadRotation
/// violation: a rotation written with 6 significant digits is one to about
/// 1e-6, a scaling or mirror is not. Objects no build item places are not
/// certified.
/// @param build_path      the .3mf file
/// @param container_path  the container mesh (OFF, OBJ, STL, PLY)
/// @param options         clearance and threads
/// @return the report; errors are bad input (unreadable file, defective mesh
///         object or container), never violations
Result<BuildValidation> validate_3mf_file(const std::string& build_path, const std::string& container_path,
                                          const ValidateOptions& options);

}  // namespace ipack::engine
