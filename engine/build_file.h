#pragma once
// The build file a printer takes: a packed state as a 3MF build, one mesh
// object per shape and one build item per placed object.

#include "engine/problem.h"
#include "engine/state.h"
#include "geometry/mesh_io_3mf.h"

#include <string>

namespace ipack::engine {

/// The objects of `state` (each at scale 1) as a 3MF build: one mesh object
/// per shape that has a placed object, named after its source file's stem
/// ("bunny" for data/bunny.off) and stored about its volume centroid, and one
/// build item per placed object, in state order, with the transform
/// world = R·(v − c0) + p of its pose. Centring the objects keeps what the
/// written transforms' rounding moves small (geometry::written_build_shift of
/// the shape's radius and the container's coordinates: Problem::clearance
/// is sized for it).
/// @param unit  a 3MF unit name (geometry::kUnits3mf): the unit the meshes' numbers are in
geometry::Build3mf build_of(const Problem& problem, const State& state, const std::string& unit = "millimeter");

}  // namespace ipack::engine
