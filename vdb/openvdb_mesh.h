#pragma once
// Internal to vdb/: what the OpenVDB-backed grids share — OpenVDB's one-time
// initialization and a mesh in OpenVDB's float arrays. Includes OpenVDB:
// never include it from a public header.

#include "geometry/mesh.h"

#include <openvdb/openvdb.h>

#include <mutex>
#include <vector>

namespace ipack::vdb::detail {

inline void initialize_openvdb_once() {
  static std::once_flag flag;
  std::call_once(flag, [] { openvdb::initialize(); });
}

/// A mesh as OpenVDB's mesh-to-volume tools take it, with `origin`
/// subtracted in double before the float conversion, so that float rounding
/// is relative to the mesh's size, not to its distance from 0.
struct OpenVdbMesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
};

inline OpenVdbMesh openvdb_mesh(const geometry::Mesh& mesh, const geometry::Vec3& origin) {
  OpenVdbMesh out;
  out.points.reserve(mesh.vertices.size());
  for (const geometry::Vec3& v : mesh.vertices) {
    const geometry::Vec3 u = v - origin;
    out.points.emplace_back(static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z()));
  }
  out.triangles.reserve(mesh.faces.size());
  for (const geometry::Face& f : mesh.faces)
    out.triangles.emplace_back(static_cast<openvdb::Index32>(f[0]), static_cast<openvdb::Index32>(f[1]),
                               static_cast<openvdb::Index32>(f[2]));
  return out;
}

}  // namespace ipack::vdb::detail
