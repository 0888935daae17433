#pragma once
// Mesh files: OFF (also COFF/NOFF), OBJ, STL (ASCII and binary), PLY in;
// OFF, OBJ, STL, PLY and 3MF out. lib3mf stays in the .cpp; the other formats are parsed by hand.

#include "geometry/mesh.h"
#include "geometry/result.h"

#include <string>
#include <vector>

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

/// Reads every mesh object of a 3MF file (lib3mf), for checking 3MF output.
/// @param path  a .3mf file
/// @return one Mesh per mesh object (float precision, as 3MF stores it);
///         kIo if missing, kParse if lib3mf cannot read it.
Result<std::vector<Mesh>> read_3mf(const std::string& path);

/// How far a vertex whose coordinates are at most `magnitude` in absolute
/// value can move when written to STL or 3MF: single-precision floats round
/// each coordinate by up to 2^-24 relative, and lib3mf 1.8 prints 3MF
/// coordinates with six decimals (5e-7 absolute); over three coordinates.
/// Two parts written at least twice this apart cannot touch in the file.
double written_vertex_shift(double magnitude);

}  // namespace ipack::geometry
