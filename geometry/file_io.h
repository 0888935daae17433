#pragma once
// Whole files in and out, safely. Every reader (meshes, 3MF, layout and scene
// JSON) opens its input here, so that a named pipe, a device or a directory
// given as a path is refused at once instead of blocking or reading forever,
// and no file larger than a stated cap is read into memory. Writers replace
// their target atomically, so no reader ever sees a half-written file.

#include "geometry/result.h"

#include <cstdint>
#include <functional>
#include <string>

namespace ipack::geometry {

/// Largest mesh file (OFF, OBJ, STL, PLY, 3MF) read: 2 GiB.
inline constexpr std::uint64_t kMaxMeshFileBytes = std::uint64_t(2) << 30;
/// Largest JSON file (layout, scene) read: 256 MiB.
inline constexpr std::uint64_t kMaxJsonFileBytes = std::uint64_t(256) << 20;

/// Checks that `path` names an existing regular file of at most `max_bytes`,
/// without opening it (for libraries that open the file themselves).
/// @param path       the file
/// @param max_bytes  size cap, named in the error
/// @param noun       what the file is for messages, e.g. "mesh file"
/// @return Ok; kIo naming the file when it is missing, unreadable, not a
///         regular file (directory, named pipe, device, socket) or too large
Status check_input_file(const std::string& path, std::uint64_t max_bytes, const char* noun);

/// Reads the whole of a regular file of at most `max_bytes`. The file is
/// opened non-blocking and checked again after opening, so a path swapped for
/// a pipe in between cannot block either.
/// @param path       the file
/// @param max_bytes  size cap, named in the error
/// @param noun       what the file is for messages, e.g. "layout file"
/// @return the bytes (possibly empty); the errors of check_input_file, or kIo
///         on a read error
Result<std::string> read_input_file(const std::string& path, std::uint64_t max_bytes, const char* noun);

/// Replaces `path` atomically: `write` fills a temporary file in the same
/// directory, which is then renamed over `path`; on failure it is removed.
/// @param path   the target (a directory there is refused)
/// @param write  writes the whole content to the temporary path it is given
/// @return Ok; the error of `write`, or kIo when the target is a directory
///         or the rename fails
Status replace_file_atomically(const std::string& path, const std::function<Status(const std::string&)>& write);

/// Writes `bytes` to `path` atomically (replace_file_atomically).
/// @return Ok, or kIo naming `path` (cannot create, disk full, rename)
Status write_file_atomically(const std::string& path, const std::string& bytes);

/// "2 GiB", "256 MiB", "1.5 KiB", "12 bytes": sizes in error messages.
std::string describe_bytes(std::uint64_t bytes);

}  // namespace ipack::geometry
