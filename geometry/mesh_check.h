#pragma once
// Input checks: every defect named with the file it came from.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::geometry {

struct MeshReport {
  int vertices = 0;
  int faces = 0;
  double volume = 0.0;
  Box3 box;
  bool closed = false;
  bool manifold = false;
  bool oriented = false;
  bool self_intersecting = false;
  bool flipped = false;  ///< was inverted and has been turned outward
};

/// Checks, in this order: empty, non-finite, bad index, degenerate faces,
/// non-manifold edges/vertices, open boundary, inconsistent orientation,
/// zero volume, self-intersection (CGAL). Zero volume comes before the
/// self-intersection test so that a flat closed mesh (whose faces overlap) is
/// named as flat. A mesh with negative volume is flipped in place (warning
/// added), not rejected. `name` goes into messages.
/// @param mesh      checked; flipped in place when inverted
/// @param name      file name used as the prefix of every message
/// @param warnings  receives non-fatal findings (flip), may be null
/// @param report    filled with what was learnt, also on failure, may be null
/// @return Ok, or the first defect found (ErrorKind + one-line message)
Status check_mesh(Mesh& mesh, const std::string& name, std::vector<std::string>* warnings = nullptr,
                  MeshReport* report = nullptr);

/// read_mesh + check_mesh.
Result<Mesh> load_checked_mesh(const std::string& path, std::vector<std::string>* warnings = nullptr,
                               MeshReport* report = nullptr);

}  // namespace ipack::geometry
