#pragma once
// 3MF files (lib3mf stays in the .cpp): mesh objects placed by build items,
// the format printers take. Read back as written, a build can be certified
// exactly as it will be printed (`ipack validate FILE.3mf --container C`).

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::geometry {

/// One build item: an object placed by the item's 3x4 transform.
struct Build3mfItem {
  int object = 0;  ///< index into Build3mf::objects
  /// world point = linear * v + translation. The linear part is whatever the
  /// file holds (3MF allows any affine map): a rotation only if the file's is.
  Mat3 linear = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
};

/// The mesh objects and build items of a 3MF file. 3MF stores decimal text
/// that readers take as single-precision floats: read, every coordinate and
/// transform entry is the float lib3mf parses from the file's text, widened to
/// double exactly. Written through lib3mf 1.8, coordinates get 6 digits after
/// the decimal point and transform entries 6 significant digits (measured;
/// tests/geometry/mesh_io_test.cpp pins it): less than a float holds.
struct Build3mf {
  std::vector<Mesh> objects;        ///< mesh objects, in the file's resource order
  std::vector<Build3mfItem> items;  ///< build items, in the file's order
  /// One name per object (written as its "name"; read back as the file holds
  /// it). Empty when writing: "object K".
  std::vector<std::string> names;
  /// The unit of the file's numbers, a 3MF unit name (kUnits3mf). Meshes carry
  /// none: the user says which one their numbers are in.
  std::string unit = "millimeter";
};

/// The 3MF unit names, as the file spells them.
inline constexpr const char* kUnits3mf[] = {"micron", "millimeter", "centimeter", "inch", "foot", "meter"};

/// The 3MF unit `name` means: a 3MF unit name or an abbreviation (um, mm, cm,
/// in, ft, m). @return the 3MF name, or empty for an unknown unit
std::string unit_3mf(const std::string& name);

/// A bound on how far a vertex moves when a build is written by
/// write_3mf_build and read back: vertex coordinates (object frame, at most
/// `object_radius` from the object's origin) get 6 decimals, and a build item
/// whose linear part is a rotation and whose translation entries are below
/// `translation_magnitude` gets 6 significant digits per entry, all through
/// floats. The linear part's rounding moves a vertex by about 2e-6 * radius,
/// the translation's by up to half a unit of the 6th digit (5e-7 for entries
/// below 1, 5e-6 below 10, 5e-4 below 1000).
double written_build_shift(double object_radius, double translation_magnitude);

/// How far from a proper rotation (|L·Lᵀ − I| and |det L − 1|) a rotation's
/// transform is once written to 3MF with 6 significant digits and read back
/// as floats: a bound with a factor 3 of room.
inline constexpr double kWrittenRotationDefect = 1e-5;

/// Several meshes (one object each, identity transforms) into one 3MF build.
/// Written atomically. Errors: kBadIndex for a face index out of range, kIo.
Status write_3mf(const std::string& path, const std::vector<Mesh>& meshes);

/// Writes objects, their names, build items and the unit atomically (at
/// lib3mf's precision, above).
/// @return Ok; kBadIndex for a face index or item object out of range,
///         kInvalidArgument for an unknown unit or a names list that does not
///         match the objects, kIo when the file cannot be written, kInternal
///         when lib3mf fails
Status write_3mf_build(const std::string& path, const Build3mf& build);

/// Reads every mesh object of a 3MF file (for checking 3MF output).
/// @param path  a .3mf file (regular file, at most kMaxMeshFileBytes)
/// @return one Mesh per mesh object (float precision, as 3MF stores it);
///         kIo if missing or not a regular file, kParse if lib3mf cannot read
///         it or a lib3mf call fails, kBadIndex for a triangle out of range
Result<std::vector<Mesh>> read_3mf(const std::string& path);

/// Reads a 3MF build as written: mesh objects with their names, build items
/// with their transforms (identity where an item has none), and the unit.
/// @param path  a .3mf file (regular file, at most kMaxMeshFileBytes)
/// @return the build; errors as read_3mf, and kUnsupportedFormat when a build
///         item places a components object (only mesh objects are supported)
Result<Build3mf> read_3mf_build(const std::string& path);

}  // namespace ipack::geometry
