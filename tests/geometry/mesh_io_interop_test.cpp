// The mesh files ipack writes, read by another program's reader. ipack's own
// round trip (mesh_io_test.cpp) cannot catch a bug its writer and reader share
// (a misread header field, faces reversed both ways); OpenMesh's readers can.

#include "geometry/mesh_io.h"

#include "geometry/random.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <catch2/catch.hpp>

#include <random>

using namespace ipack;
using namespace ipack::geometry;

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

Vec3 to_vec(const OpenMesh::Vec3d& p) { return Vec3(p[0], p[1], p[2]); }

// A closed torus with coordinates that use all 53 bits, off the origin.
Mesh awkward_torus() {
  Mesh m = make_torus(1.0 / 3.0, 0.1, 16, 8);
  ipack::geometry::Rng rng(3);
  auto d = [](ipack::geometry::Rng& r) { return ipack::geometry::uniform(r, -1e-4, 1e-4); };
  for (Vec3& v : m.vertices) v += Vec3(d(rng), d(rng), d(rng)) + Vec3(1e3 / 7.0, -std::acos(-1.0), 0.1);
  return m;
}

// Largest distance between the corners of face f of `ours` and the corners
// OpenMesh read for its face f, over the three cyclic shifts (a half-edge
// structure may start a face at any corner, but never reverses it).
double face_mismatch(const Mesh& ours, const OmMesh& theirs, int f) {
  std::vector<Vec3> corners;
  for (auto v : theirs.fv_range(theirs.face_handle(f))) corners.push_back(to_vec(theirs.point(v)));
  if (corners.size() != 3) return INFINITY;
  double best = INFINITY;
  for (int shift = 0; shift < 3; ++shift) {
    double worst = 0.0;
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, (corners[(k + shift) % 3] - ours.vertices[ours.faces[f][k]]).norm());
    best = std::min(best, worst);
  }
  return best;
}

}  // namespace

TEST_CASE("OpenMesh reads the OFF, OBJ, PLY and STL files ipack writes: same triangles, same orientation", "[mesh_io]") {
  omlog().disable();  // OpenMesh reports every file it reads
  omout().disable();
  const test::TempDir dir("io_interop");
  const Mesh mesh = awkward_torus();
  // OpenMesh 9's readers parse coordinates as float, even into double points
  // (and STL stores floats): half an ulp of 143 is 7.6e-6. What this test
  // asserts exactly is the structure: counts, faces in order, orientation.
  const double tolerance = 1e-5;
  for (const char* ext : {".off", ".obj", ".ply", ".stl"}) {
    INFO(ext);
    const std::string path = dir.file(std::string("torus") + ext);
    REQUIRE(write_mesh(path, mesh).ok());
    OmMesh theirs;
    REQUIRE(OpenMesh::IO::read_mesh(theirs, path));
    CHECK(theirs.n_vertices() == mesh.vertices.size());  // STL too: its reader welds equal corners
    REQUIRE(theirs.n_faces() == mesh.faces.size());       // a face it could not insert would be missing
    double worst = 0.0;
    for (int f = 0; f < int(mesh.faces.size()); ++f) worst = std::max(worst, face_mismatch(mesh, theirs, f));
    CHECK(worst <= tolerance);
  }
  // The comparison sees orientation: the same torus with every face reversed does not match.
  Mesh reversed = mesh;
  flip_orientation(reversed);
  const std::string path = dir.file("reversed.off");
  REQUIRE(write_mesh(path, reversed).ok());
  OmMesh theirs;
  REQUIRE(OpenMesh::IO::read_mesh(theirs, path));
  REQUIRE(theirs.n_faces() == mesh.faces.size());
  CHECK(face_mismatch(mesh, theirs, 0) > 0.01);
}
