#pragma once
// `pack --repair`: meshes that check_mesh refuses are repaired in memory
// (geometry/mesh_repair.h), and the repaired ones are written into the output
// directory so that the layout refers to the mesh that was packed and
// certified, and a later `ipack validate` reads that mesh.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::apps {

/// A repaired mesh waiting to be written beside the layout.
struct RepairedFile {
  std::string input;  ///< the file it was repaired from
  std::string path;  ///< OUT_DIR/STEM.repaired.off (OFF: 17 digits, read back exactly)
  geometry::Mesh mesh;
};

/// Reads and checks `path`. A mesh that passes check_mesh (inward meshes are
/// flipped, as always) keeps its path. Otherwise, with `repair`, it is
/// repaired and queued in `to_write`, and `source` becomes the repaired
/// file's path; a file given twice is repaired and written once.
/// @param path      the mesh file given by the user
/// @param repair    repair what check_mesh refuses (else refuse it)
/// @param out_dir   where repaired meshes go
/// @param source    receives the path the layout should refer to
/// @param to_write  repaired meshes, appended to
/// @param notes     receives warnings and what the repair changed, one line each
/// @return the checked (or repaired) mesh, or the defect naming the file
Result<geometry::Mesh> load_input_mesh(const std::string& path, bool repair, const std::string& out_dir,
                                       std::string* source, std::vector<RepairedFile>* to_write,
                                       std::vector<std::string>* notes);

/// Writes every queued repaired mesh (atomically, each).
Status write_repaired(const std::vector<RepairedFile>& files);

}  // namespace ipack::apps
