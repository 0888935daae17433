#pragma once
// Orientation control per shape: free rotation, rotation about the
// container's z axis only (parts that keep their print orientation), or
// none. Every stage turns objects through these functions, so a restricted
// object's rotation stays exactly of its kind.

#include "geometry/mesh.h"
#include "geometry/random.h"

#include <optional>
#include <string>

namespace ipack::engine {

enum class RotationMode {
  kFree,  ///< any rotation (the paper's setting)
  kZ,     ///< about the z axis only: R's third row and column are exactly (0, 0, 1)
  kNone,  ///< the mesh's own orientation: R is exactly the identity
};

/// "free", "z" or "none".
const char* rotation_mode_name(RotationMode mode);

/// The mode called `name` ("free", "z", "none"), or nothing.
std::optional<RotationMode> rotation_mode_of(const std::string& name);

/// The rotation of `mode` closest to `r`: `r` itself when free; for z the
/// turn about z by r's angle in the xy plane, with exact zeros and one; the
/// identity for none.
geometry::Mat3 restrict_rotation(const geometry::Mat3& r, RotationMode mode);

/// A random start rotation of `mode`: when free, exactly
/// random_rotation(rng, max_angle) (initial_placement.h); for z a turn about
/// z by an angle uniform in [−max_angle, max_angle] (all turns from π on);
/// the identity for none (no draw).
geometry::Mat3 random_turn(RotationMode mode, geometry::Rng& rng, double max_angle);

/// Which components of a rotation vector (or of the growth step's angles,
/// each about one world axis) an object of `mode` may use: 1 each when
/// free, z only, none.
geometry::Vec3 turn_axes(RotationMode mode);

/// How far `r` is from a rotation of `mode`: 0 when free; for z the largest
/// deviation of its third row and column from (0, 0, 1); for none the
/// largest |R − I| entry.
double rotation_mode_defect(const geometry::Mat3& r, RotationMode mode);

}  // namespace ipack::engine
