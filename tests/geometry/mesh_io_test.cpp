#include "geometry/mesh_io.h"

#include "geometry/random.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

using namespace ipack;
using namespace ipack::geometry;
namespace fs = std::filesystem;

namespace {

/// Coordinates with full 53-bit mantissas, so a lossy writer cannot pass.
Mesh awkward_mesh() {
  Mesh m = make_sphere(1.0 / 3.0, 7, 5);
  geometry::Rng rng(7);
  auto d = [&] { return geometry::uniform(rng, -1e-3, 1e-3); };
  for (Vec3& v : m.vertices) v += Vec3(d(), d(), d()) + Vec3(1e5 / 7.0, -std::acos(-1.0), 1e-7);
  return m;
}

}  // namespace

TEST_CASE("OFF, OBJ and PLY round-trip coordinates exactly", "[mesh_io]") {
  const test::TempDir dir("io_roundtrip");
  const Mesh m = awkward_mesh();
  for (const char* ext : {".off", ".obj", ".ply", ".OFF"}) {
    const std::string path = dir.file(std::string("m") + ext);
    REQUIRE(write_mesh(path, m).ok());
    Result<Mesh> back = read_mesh(path);
    INFO(ext << (back ? "" : back.error().message));
    REQUIRE(back.ok());
    CHECK(back->faces == m.faces);
    CHECK(back->vertices == m.vertices);
  }
  // Atomic write leaves no temporary files behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file() ? 1 : 0;
  CHECK(files == 4);
}

TEST_CASE("binary STL round-trips at float precision with welded vertices", "[mesh_io]") {
  const test::TempDir dir("io_stl");
  const Mesh m = make_torus(2.0, 0.5, 12, 8);
  const std::string path = dir.file("t.stl");
  REQUIRE(write_mesh(path, m).ok());
  CHECK(fs::file_size(path) == 84 + 50 * m.faces.size());
  Result<Mesh> back = read_mesh(path);
  REQUIRE(back.ok());
  CHECK(back->vertices.size() == m.vertices.size());
  REQUIRE(back->faces.size() == m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      CHECK((back->vertices[back->faces[f][k]] - m.vertices[m.faces[f][k]]).norm() < 1e-6);
}

TEST_CASE("ASCII STL is read and welded", "[mesh_io]") {
  const test::TempDir dir("io_stla");
  const std::string tet =
      "solid t\n"
      "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n endloop\nendfacet\n"
      "facet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n endloop\nendfacet\n"
      "facet normal -1 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n endloop\nendfacet\n"
      "facet normal 1 1 1\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n  vertex 0 0 1\n endloop\nendfacet\n"
      "endsolid t\n";
  Result<Mesh> m = read_mesh(dir.write("t.stl", tet));
  REQUIRE(m.ok());
  CHECK(m->vertices.size() == 4);
  CHECK(m->faces.size() == 4);
  CHECK(signed_volume(*m) == Approx(1.0 / 6.0));
  Result<Mesh> cut = read_mesh(dir.write("cut.stl", tet.substr(0, tet.size() / 2)));
  REQUIRE_FALSE(cut.ok());
  CHECK(cut.error().kind == ErrorKind::kParse);
}

TEST_CASE("COFF and NOFF extra columns are ignored, polygons fan-triangulated", "[mesh_io]") {
  const test::TempDir dir("io_coff");
  const std::string coff =
      "COFF\n# a comment\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n1 1 0 0 0 255\n0 1 0 1 1 1 1\n"
      "4 0 1 2 3 200 10 10\n3 0 2 1\n";
  Result<Mesh> m = read_mesh(dir.write("c.off", coff));
  REQUIRE(m.ok());
  CHECK(m->vertices.size() == 4);
  CHECK(m->faces.size() == 3);
  CHECK(m->faces[1] == Face{0, 2, 3});
  const std::string noff = "NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
  Result<Mesh> n = read_mesh(dir.write("n.off", noff));
  REQUIRE(n.ok());
  CHECK(n->vertices[1] == Vec3(1, 0, 0));
}

TEST_CASE("OBJ with slashes and negative indices", "[mesh_io]") {
  const test::TempDir dir("io_obj");
  const std::string obj = "o t\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf 1/1/1 2//1 -1\n";
  Result<Mesh> m = read_mesh(dir.write("t.obj", obj));
  REQUIRE(m.ok());
  REQUIRE(m->faces.size() == 1);
  CHECK(m->faces[0] == Face{0, 1, 2});
}

TEST_CASE("binary PLY (both endians) with extra properties is read", "[mesh_io]") {
  const test::TempDir dir("io_ply");
  auto make = [](bool little) {
    std::string s = std::string("ply\nformat ") + (little ? "binary_little_endian" : "binary_big_endian") +
                    " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    auto put = [&](const void* p, size_t n) {
      std::string b(static_cast<const char*>(p), n);
      if (!little) std::reverse(b.begin(), b.end());
      s += b;
    };
    const float v[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 2.5f, 0}};
    for (const auto& p : v) {
      for (float c : p) put(&c, 4);
      s += char(7);
    }
    s += char(3);
    for (int i : {0, 1, 2}) put(&i, 4);
    return s;
  };
  for (bool little : {true, false}) {
    Result<Mesh> m = read_mesh(dir.write(little ? "le.ply" : "be.ply", make(little)));
    INFO((m ? "" : m.error().message));
    REQUIRE(m.ok());
    CHECK(m->vertices[2] == Vec3(0, 2.5, 0));
    CHECK(m->faces[0] == Face{0, 1, 2});
    const std::string full = make(little);
    Result<Mesh> cut = read_mesh(dir.write("cut.ply", full.substr(0, full.size() - 3)));
    REQUIRE_FALSE(cut.ok());
    CHECK(cut.error().kind == ErrorKind::kParse);
  }
}

TEST_CASE("3MF holds several objects in one build", "[mesh_io]") {
  const test::TempDir dir("io_3mf");
  const std::vector<Mesh> meshes = {make_cube(1.0), make_tetrahedron(1.0), make_sphere(0.5, 8, 4)};
  const std::string path = dir.file("build.3mf");
  REQUIRE(write_3mf(path, meshes).ok());
  Result<std::vector<Mesh>> back = read_3mf(path);
  INFO((back ? "" : back.error().message));
  REQUIRE(back.ok());
  REQUIRE(back->size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    CHECK((*back)[i].faces == meshes[i].faces);
    CHECK(signed_volume((*back)[i]) == Approx(signed_volume(meshes[i])).epsilon(1e-5));
  }
  CHECK(write_mesh(dir.file("one.3mf"), make_cube(1.0)).ok());
  CHECK(read_3mf(dir.file("one.3mf"))->size() == 1);
}

TEST_CASE("garbage, truncated, empty, missing and directory inputs are errors, not crashes", "[mesh_io]") {
  const test::TempDir dir("io_garbage");
  std::mt19937 rng(42);
  // Random bytes, with and without a plausible header, in every format.
  for (int trial = 0; trial < 40; ++trial) {
    std::string bytes(size_t(rng() % 3000), '\0');
    for (char& c : bytes) c = char(rng());
    const char* heads[] = {"", "OFF\n", "ply\nformat ascii 1.0\nelement vertex 3\n", "solid x\n", "v 1 2 3\nf "};
    bytes = heads[trial % 5] + bytes;
    for (const char* ext : {".off", ".ply", ".stl", ".obj"}) {
      Result<Mesh> m = read_mesh(dir.write(std::string("g") + ext, bytes));
      if (m.ok()) {
        for (const Face& f : m->faces)
          for (int v : f) CHECK((v >= 0 && v < int(m->vertices.size())));
      } else {
        CHECK(m.error().message.find(dir.file("g")) == 0);
      }
    }
  }
  // A header that promises a billion vertices must fail fast, not allocate.
  Result<Mesh> liar = read_mesh(dir.write("liar.off", "OFF\n1000000000 1000000000 0\n0 0 0\n"));
  REQUIRE_FALSE(liar.ok());
  CHECK(liar.error().kind == ErrorKind::kParse);
  // Binary STL whose count exceeds the file size.
  std::string stl(84, '\0');
  stl[80] = char(0xff);
  Result<Mesh> s = read_mesh(dir.write("short.stl", stl));
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().kind == ErrorKind::kParse);

  Result<Mesh> zero = read_mesh(dir.write("zero.off", ""));
  REQUIRE_FALSE(zero.ok());
  CHECK(zero.error().kind == ErrorKind::kParse);
  Result<Mesh> missing = read_mesh(dir.file("missing.off"));
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind == ErrorKind::kIo);
  CHECK(missing.error().message.find("missing.off") != std::string::npos);
  fs::create_directories(dir.file("adir.off"));
  Result<Mesh> d = read_mesh(dir.file("adir.off"));
  REQUIRE_FALSE(d.ok());
  CHECK(d.error().kind == ErrorKind::kIo);
  Result<Mesh> ext = read_mesh(dir.write("x.xyz", "1 2 3"));
  REQUIRE_FALSE(ext.ok());
  CHECK(ext.error().kind == ErrorKind::kUnsupportedFormat);
}

TEST_CASE("writers refuse bad indices and unwritable paths", "[mesh_io]") {
  const test::TempDir dir("io_wfail");
  Mesh m = make_cube(1.0);
  m.faces[3][1] = 99;
  Status bad = write_mesh(dir.file("bad.off"), m);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().kind == ErrorKind::kBadIndex);
  CHECK_FALSE(fs::exists(dir.file("bad.off")));
  Status nodir = write_mesh(dir.file("no/such/dir/c.off"), make_cube(1.0));
  REQUIRE_FALSE(nodir.ok());
  CHECK(nodir.error().kind == ErrorKind::kIo);
  Status unknown = write_mesh(dir.file("c.xyz"), make_cube(1.0));
  REQUIRE_FALSE(unknown.ok());
  CHECK(unknown.error().kind == ErrorKind::kUnsupportedFormat);
}
