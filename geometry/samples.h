#pragma once
// Surface samples used as tetrahedralization sites and as growth constraints.

#include "geometry/mesh.h"

#include <cstdint>

namespace ipack::geometry {

/// The mesh's vertices followed by extra points on its faces, so that no
/// point of the surface is farther than about `spacing` from a sample
/// (long edges and large faces get points; small faces none). Deterministic.
std::vector<Vec3> surface_samples(const Mesh& mesh, double spacing);

/// `count` points uniformly distributed by area on the surface (seeded).
std::vector<Vec3> random_surface_points(const Mesh& mesh, int count, std::uint64_t seed);

}  // namespace ipack::geometry
