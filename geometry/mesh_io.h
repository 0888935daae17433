#pragma once
// Mesh files: OFF (also COFF/NOFF), OBJ, STL (ASCII and binary), PLY, 3MF in;
// OFF, OBJ, STL, PLY and 3MF out. 3MF builds (objects and transforms) are in
// mesh_io_3mf.h, included here.

#include "geometry/mesh.h"
#include "geometry/mesh_io_3mf.h"
#include "geometry/result.h"

#include <string>
#include <vector>

namespace ipack::geometry {

/// Reads a triangle mesh by extension (.off .obj .stl .ply .3mf,
/// case-insensitive). Polygons are fan-triangulated; an ASCII STL with several
/// solids gives one mesh of all their facets; a 3MF file gives one mesh of its
/// build items at their transforms (its objects as they are if the build
/// places none), coordinates as floats as 3MF stores them. No topological checks (see mesh_check.h), but
/// unreadable/truncated files, headers declaring more than the file holds, bad
/// indices and non-finite coordinates are errors that name the file and the
/// defect. Only regular files of at most kMaxMeshFileBytes (2 GiB) are read:
/// a directory, named pipe or device is refused at once (kIo).
Result<Mesh> read_mesh(const std::string& path);

/// Writes by extension (.off .obj .stl .ply .3mf). Text formats use 17
/// significant digits so coordinates round-trip exactly; STL is binary
/// (float). Written atomically (temp file + rename).
Status write_mesh(const std::string& path, const Mesh& mesh);

/// How far a vertex whose coordinates are at most `magnitude` in absolute
/// value can move when written to STL or 3MF: single-precision floats round
/// each coordinate by up to 2^-24 relative, and lib3mf 1.8 prints 3MF
/// coordinates with six decimals (5e-7 absolute); over three coordinates.
/// Two parts written at least twice this apart cannot touch in the file.
double written_vertex_shift(double magnitude);

}  // namespace ipack::geometry
