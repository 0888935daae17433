#pragma once
// Repair of slightly broken real-world meshes (scans, CAD exports) with CGAL's
// Polygon Mesh Processing: merge duplicate vertices, drop duplicate and
// degenerate faces, make the faces orientable, stitch borders, close small
// holes, remove self-intersections where CGAL can, orient outward. Success is
// decided by check_mesh (mesh_check.h), the same test every input passes.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::geometry {

struct RepairParams {
  /// Holes are closed only while the patches that close them (all holes of
  /// the mesh together) cover at most this fraction of the closed surface's
  /// area. 0.25 closes a cube with one face missing (1/6) and refuses one
  /// with two missing (1/3) or an open hemisphere (1/3): beyond that the
  /// "part" is mostly invented. Area rather than boundary length, because
  /// a perimeter test cannot tell those apart (cube 2.3, hemisphere 2.1
  /// bounding-box diagonals).
  double max_hole_area_fraction = 0.25;
  /// Try CGAL's experimental self-intersection removal (local patch
  /// re-filling, then autorefinement of a closed mesh).
  bool remove_self_intersections = true;
};

/// What repair_mesh changed, counted on the way and by comparing the output
/// faces with the input faces by their corner coordinates (exact).
struct RepairReport {
  bool changed = false;          ///< false: the input passed check_mesh as it was, output == input
  int vertices_before = 0, faces_before = 0;
  int vertices_after = 0, faces_after = 0;
  int vertices_merged = 0;       ///< duplicate vertices (same coordinates) merged into one
  int duplicate_faces_removed = 0;   ///< faces on the same vertices as another, either orientation
  int degenerate_faces_removed = 0;  ///< repeated corner, or zero area (collinear corners)
  int vertices_split = 0;        ///< added to separate non-manifold edges/vertices (orient_polygon_soup)
  int edges_stitched = 0;        ///< pairs of coincident border edges joined
  int holes_closed = 0, hole_faces_added = 0;
  int holes_left = 0;            ///< holes too large to close (see RepairParams::max_hole_area_fraction)
  double hole_area_fraction = 0.0;  ///< area of the patches of all holes / area of the closed surface
  bool self_intersections_found = false;
  bool self_intersections_removed = false;
  int isolated_vertices_removed = 0;
  // The exact difference of the output against the input, faces compared as
  // sets of corner coordinates.
  int faces_kept = 0;            ///< output faces that are input faces (either orientation)
  int faces_reoriented = 0;      ///< of those, how many have the reverse orientation
  int faces_added = 0;           ///< output faces that are no input face
  int faces_removed = 0;         ///< input faces (duplicates counted once) that are no output face
  double volume_before = 0.0;    ///< signed volume of the input (meaningless when open)
  double volume_after = 0.0;     ///< enclosed volume of the output
  bool input_closed = false;     ///< the input had no boundary edge
};

/// Repairs `mesh` (as read by read_mesh: finite coordinates, valid indices).
/// When `mesh` passes check_mesh with outward faces it is returned
/// unchanged (report.changed = false). Otherwise the repair steps run and
/// the result must pass check_mesh; it is returned with outward faces.
/// @param mesh    the mesh to repair
/// @param name    file name used as the prefix of every message
/// @param params  repair settings
/// @param report  receives what changed, also on failure; may be null
/// @return the repaired mesh, or the defect that is left (ErrorKind of the
///         check that still fails, message "NAME: cannot be repaired: ...")
Result<Mesh> repair_mesh(const Mesh& mesh, const std::string& name, const RepairParams& params = {},
                         RepairReport* report = nullptr);

/// The report as lines for an operator, e.g. "merged 12 duplicate vertices";
/// the first says whether anything changed, the last gives the volume.
std::vector<std::string> describe_repair(const RepairReport& report);

}  // namespace ipack::geometry
