#pragma once
// The start of strip packing: every object at full size on shelves of a
// W × D footprint, bounding boxes apart, so that the height search begins
// from a layout that is intersection-free by construction.

#include "engine/problem.h"
#include "engine/state.h"
#include "geometry/result.h"

#include <vector>

namespace ipack::engine {

/// The strip: the footprint [0, width] × [0, depth] at z = 0, open upward.
struct Footprint {
  double width = 0.0;
  double depth = 0.0;
};

/// One object of the shelf layout: how it is turned and where its volume
/// centroid goes (an ObjectState's pose at scale 1).
struct ShelfPlacement {
  Mat3 rotation = Mat3::Identity();
  Vec3 position = Vec3::Zero();
};

struct ShelfLayout {
  std::vector<ShelfPlacement> placements;  ///< one per candidate, in the order of ShapeInput copies
  double height = 0.0;                     ///< top of the highest box, with the wall gap above it
};

/// Boxes on shelves: each candidate's shape in the quarter turn its rotation
/// mode allows (free: which axis is up, then a quarter turn about z; z: a
/// quarter turn about z; none: as given) that is lowest while its box fits
/// the footprint; tallest first, rows along x, rows of a layer along y,
/// layers up. Boxes stay `gap` apart and `wall_gap` from the walls and the
/// floor. Fails (kInvalidArgument, naming the mesh) when a shape fits the
/// footprint in none of its turns.
Result<ShelfLayout> shelf_layout(const std::vector<ShapeInput>& shapes, const Footprint& footprint, double gap,
                                 double wall_gap);

/// The state of a shelf layout for `problem` (built from the same shapes):
/// every candidate placed at full size, none unplaced.
State shelf_state(const Problem& problem, const ShelfLayout& layout);

}  // namespace ipack::engine
