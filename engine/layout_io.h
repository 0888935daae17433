#pragma once
// The ipack.layout/1 file format (DESIGN.md "Layout file"). Other tools read
// it: it changes only with a new version number.

#include "engine/rotation_mode.h"
#include "geometry/transform.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::engine {

inline constexpr const char* kLayoutFormat = "ipack.layout/1";

struct LayoutItem {
  int id = 0;
  std::string mesh;  ///< path relative to the layout file, as written
  geometry::RigidTransform pose;
  /// How the packer was allowed to turn the item: written as
  /// "rotation_mode": "z" | "none" when restricted (absent: free, as in every
  /// earlier file), for `ipack validate --check-rotation`.
  RotationMode rotation_mode = RotationMode::kFree;
};

struct UnplacedEntry {
  std::string mesh;
  int count = 0;
};

struct LayoutStats {
  double coverage = 0.0;
  double container_volume = 0.0;
  double packed_volume = 0.0;
  double seconds = 0.0;
  std::uint64_t seed = 0;
};

struct Layout {
  std::string container_mesh;  ///< path relative to the layout file
  std::vector<LayoutItem> items;
  std::vector<UnplacedEntry> unplaced;
  LayoutStats stats;
};

/// Reads and checks a layout file (format tag, fields, finite numbers, 3x3
/// rotations). Does not load meshes. Errors name the file and the field.
Result<Layout> read_layout(const std::string& path);

/// Writes atomically (temp file + rename), numbers with 17 significant digits.
Status write_layout(const std::string& path, const Layout& layout);

/// `relative` resolved against the directory of `layout_path` (absolute paths unchanged).
std::string resolve_relative(const std::string& layout_path, const std::string& relative);

/// Writes `text` to `path` atomically (temp file in the same directory + rename).
Status write_file_atomically(const std::string& path, const std::string& text);

}  // namespace ipack::engine
