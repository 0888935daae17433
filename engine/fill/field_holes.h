#pragma once
// Holes from the free-space distance field (vdb/free_space.h, issue 12 §1):
// the field's medial balls, refined with exact distances. The field takes
// every object of the scene once and each newcomer as it comes (an insert
// visits only the voxels the newcomer is nearest to). The balls are fetched
// in batches, largest first; each is checked against the field again when it
// comes up (a newcomer may have filled it since) and measured exactly.

#include "engine/fill/hole_source.h"
#include "engine/fill/placed_scene.h"

#include <memory>

namespace ipack::engine {

struct FieldHoleParams {
  double voxel = 0.05;      ///< the field's voxel size, mesh units
  double max_radius = 1.0;  ///< exact distances are measured up to here
  int batch = 256;          ///< medial balls fetched at a time
  int refetch_after = 64;   ///< insertions after which the batch is fetched again (room left near them resurfaces)
};

/// The field of `scene`'s container and objects so far (objects added later
/// come through on_added). Both must outlive the source.
std::unique_ptr<HoleSource> make_field_holes(const Problem& problem, const PlacedScene& scene,
                                             const FieldHoleParams& params);

}  // namespace ipack::engine
