#pragma once
// Holes by probing, kept up to date as objects are added: a jittered grid of
// interior points, each with a lower bound of its distance to the nearest
// surface (container or object; 0 inside an object) from the objects' boxes
// and level sets. The probe with the largest bound is measured exactly
// (AABB trees) and moved uphill on the exact distance: that is the next hole.
// Adding an object re-measures only the probes within reach of it, so an
// insertion costs what its neighbourhood costs, not what the scene costs.

#include "engine/fill/hole_source.h"
#include "engine/fill/placed_scene.h"

#include <cstdint>
#include <memory>

namespace ipack::engine {

struct ProbeHoleParams {
  double spacing = 0.1;       ///< distance between probes (grid step), mesh units
  double max_radius = 1.0;    ///< distances are measured up to here: larger holes count as this large
  int max_probes = 2000000;   ///< the spacing grows until the container's box holds at most this many
  std::uint64_t seed = 1;     ///< the grid's jitter
};

/// Probes the free space of `scene` (objects added so far). Both must
/// outlive the source; objects added later are reported by on_added.
std::unique_ptr<HoleSource> make_probe_holes(const Problem& problem, const PlacedScene& scene,
                                             const ProbeHoleParams& params);

}  // namespace ipack::engine
