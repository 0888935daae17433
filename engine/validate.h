#pragma once
// The certifier (DESIGN.md "Guarantees"): exact predicates on the layout's
// coordinates, R·v + t evaluated in double exactly as written.

#include "engine/layout_io.h"
#include "geometry/mesh.h"

#include <string>
#include <vector>

namespace ipack::engine {

struct ValidateOptions {
  double clearance = 0.0;  ///< required gap between items and to the wall (0 = touching forbidden only)
  double wall_clearance = -1.0;  ///< required gap to the wall instead, when >= 0
  double rotation_tolerance = 1e-9;  ///< largest |R·Rᵀ − I| or |det R − 1| of a proper rotation
  /// Also refuse an item whose rotation is not of its rotation_mode (z: third
  /// row and column (0, 0, 1); none: the identity; within 1e-9): kRotationMode.
  bool check_rotation = false;
  int threads = 0;         ///< every parallel loop (mesh checks while loading included) runs in a task arena of this many threads; 0 = all cores
  /// Empty: every item is certified. Else one flag per item: only the pairs
  /// with a flagged item and the flagged items' walls are tested, the rest
  /// being certified already (an incremental checkpoint: pack's items that
  /// did not move since the last certificate, at the same distance_tolerance
  /// or less). Rotations are checked for every item; min_clearance is then
  /// over the tested pairs and walls only.
  std::vector<char> tested;
};

enum class ViolationKind {
  kSurfaceIntersection,  ///< two items' surfaces meet (touching counts)
  kNested,               ///< one item inside another without touching
  kContainerCrossing,    ///< an item's surface meets the container's
  kOutsideContainer,     ///< a component of an item lies outside the container (no crossing)
  kContainerInside,      ///< a shell of the container (an obstacle) lies inside an item (no crossing)
  kClearance,            ///< closer than the requested clearance
  kBadRotation,          ///< rotation not orthonormal with det +1
  kRotationMode,         ///< rotation not of the item's RotationMode (with check_rotation)
};
const char* violation_kind_name(ViolationKind kind);

struct Violation {
  ViolationKind kind;
  int item_a = -1;  ///< index into the items
  int item_b = -1;  ///< -1 = the container (or none)
  /// How far the overlap reaches at least: the deepest vertex of one side
  /// inside the other (NaN when no vertex is, e.g. two edges crossing);
  /// the gap shortfall for clearance; the rotation defect for bad rotations.
  double penetration = 0.0;
};

/// One item to certify: its mesh (outlives the call) and pose.
struct ValidateItem {
  const geometry::Mesh* mesh = nullptr;
  geometry::RigidTransform pose;
  double volume = 0.0;  ///< for coverage
  RotationMode rotation_mode = RotationMode::kFree;  ///< what check_rotation holds the rotation to
};

struct ValidationReport {
  bool certified = false;
  std::vector<Violation> violations;  ///< sorted by (kind, a, b)
  /// Smallest gap over every pair of items that do not overlap and every
  /// item to the wall (triangle to triangle: vertex-face and edge-edge), when
  /// it is at most measured_up_to; +inf when every gap is larger than that.
  /// Does not depend on the options below that distance. Double precision:
  /// within distance_tolerance of the true value.
  double min_clearance = 0.0;
  double measured_up_to = 0.0;        ///< gaps are measured exactly up to here (max of clearance and a screen)
  double distance_tolerance = 0.0;    ///< bound on the rounding error of a measured gap
  double container_volume = 0.0;
  double packed_volume = 0.0;
  double coverage = 0.0;
  double seconds = 0.0;
};

/// Certifies items in a container. Intersections and containment are exact
/// (CGAL predicates on the doubles R·v + t): surfaces that meet (touching
/// counts), a component of an item inside another item, a component outside
/// the container, a shell of the container inside an item. Clearance is a
/// double-precision distance and errs toward refusing: a gap counts only when
/// it exceeds the clearance by distance_tolerance. Broad phase over item
/// boxes, then triangle boxes per close pair; parallel (TBB).
ValidationReport validate_items(const geometry::Mesh& container, const std::vector<ValidateItem>& items,
                                const ValidateOptions& options);

/// Loads the meshes of a layout already read (checked, each file once) and
/// certifies exactly that layout: the file is not read again, so the report's
/// item indices are indices into `layout.items`.
/// @param layout       the layout (read_layout)
/// @param layout_path  where it came from: mesh paths resolve against its directory, messages name it
/// @param options      clearance and threads
/// @return the report; errors are bad input (unreadable or defective mesh), never violations
Result<ValidationReport> validate_layout(const Layout& layout, const std::string& layout_path,
                                         const ValidateOptions& options);

/// read_layout + validate_layout. Errors are bad input (unreadable layout or
/// mesh), never violations.
Result<ValidationReport> validate_layout_file(const std::string& layout_path, const ValidateOptions& options);

}  // namespace ipack::engine
