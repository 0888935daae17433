#pragma once
// Mesh files: OFF (also COFF/NOFF), OBJ, STL (ASCII and binary), PLY in;
// OFF, OBJ, STL, PLY and 3MF out. OpenMesh and lib3mf stay in the .cpp.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>

namespace ipack::geometry {

/// Reads a triangle mesh by extension (.off .obj .stl .ply, case-insensitive).
/// Polygons are fan-triangulated. No topological checks (see mesh_check.h),
/// but unreadable/truncated files, bad indices and non-finite coordinates are
/// errors that name the file and the defect.
Result<Mesh> read_mesh(const std::string& path);

/// Writes by extension (.off .obj .stl .ply .3mf). Text formats use 17
/// significant digits so coordinates round-trip exactly; STL is binary
/// (float). Written atomically (temp file + rename).
Status write_mesh(const std::string& path, const Mesh& mesh);

/// Several meshes (one object each) into one 3MF build for printers.
Status write_3mf(const std::string& path, const std::vector<Mesh>& meshes);

}  // namespace ipack::geometry
