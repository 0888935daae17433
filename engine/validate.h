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
  int threads = 0;         ///< every parallel loop (mesh checks while loading included) runs in a task arena of this many threads; 0 = all cores
};

enum class ViolationKind {
  kSurfaceIntersection,  ///< two items' surfaces meet (touching counts)
  kNested,               ///< one item inside another without touching
  kContainerCrossing,    ///< an item's surface meets the container's
  kOutsideContainer,     ///< an item lies outside the container (no crossing)
  kClearance,            ///< closer than the requested clearance
  kBadRotation,          ///< rotation not orthonormal with det +1
};
const char* violation_kind_name(ViolationKind kind);

struct Violation {
  ViolationKind kind;
  int item_a = -1;  ///< index into the items
  int item_b = -1;  ///< -1 = the container (or none)
  double penetration = 0.0;  ///< estimated depth (overlaps) or gap shortfall (clearance)
};

/// One item to certify: its mesh (outlives the call) and pose.
struct ValidateItem {
  const geometry::Mesh* mesh = nullptr;
  geometry::RigidTransform pose;
  double volume = 0.0;  ///< for coverage
};

struct ValidationReport {
  bool certified = false;
  std::vector<Violation> violations;  ///< sorted by (kind, a, b)
  double min_clearance = 0.0;         ///< smallest gap seen between close surfaces (+inf if none within the screen)
  double container_volume = 0.0;
  double packed_volume = 0.0;
  double coverage = 0.0;
  double seconds = 0.0;
};

/// Certifies items in a container. Broad phase over item boxes, then
/// triangle boxes per close pair, exact tests, parallel (TBB).
ValidationReport validate_items(const geometry::Mesh& container, const std::vector<ValidateItem>& items,
                                const ValidateOptions& options);

/// Loads the layout's meshes (checked) and certifies it. Errors are bad input
/// (unreadable layout or mesh), never violations.
Result<ValidationReport> validate_layout_file(const std::string& layout_path, const ValidateOptions& options);

}  // namespace ipack::engine
