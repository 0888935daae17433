#include "geometry/mesh_io.h"

#include "geometry/random.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <chrono>
#include <filesystem>
#include <random>
#include <sys/stat.h>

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

namespace {

/// An ASCII STL solid: the unit-corner tetrahedron moved by `dx` along x.
std::string stl_tetrahedron_solid(const std::string& name, double dx) {
  const double corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string s = "solid " + name + "\n";
  for (const auto& f : faces) {
    s += "facet normal 0 0 0\n outer loop\n";
    for (int c : f)
      s += "  vertex " + std::to_string(corners[c][0] + dx) + " " + std::to_string(corners[c][1]) + " " +
           std::to_string(corners[c][2]) + "\n";
    s += " endloop\nendfacet\n";
  }
  return s + "endsolid " + name + "\n";
}

}  // namespace

TEST_CASE("ASCII STL with several solids gives one mesh of all their facets", "[mesh_io]") {
  const test::TempDir dir("io_stl_solids");
  const std::string two = stl_tetrahedron_solid("a", 0.0) + stl_tetrahedron_solid("b", 5.0);
  Result<Mesh> m = read_mesh(dir.write("two.stl", two));
  INFO((m ? "" : m.error().message));
  REQUIRE(m.ok());
  CHECK(m->faces.size() == 8);
  CHECK(m->vertices.size() == 8);
  CHECK(signed_volume(*m) == Approx(2.0 / 6.0));
  CHECK(bounding_box(*m).hi.x() == Approx(6.0));

  // A second solid that never ends, or one begun inside another, is an error, not half a mesh.
  const std::string open_second = two.substr(0, two.rfind("endsolid"));
  Result<Mesh> cut = read_mesh(dir.write("cut.stl", open_second));
  REQUIRE_FALSE(cut.ok());
  CHECK(cut.error().kind == ErrorKind::kParse);
  CHECK(cut.error().message.find("endsolid") != std::string::npos);
  const std::string nested = "solid a\n" + stl_tetrahedron_solid("b", 0.0) + "endsolid a\n";
  Result<Mesh> inner = read_mesh(dir.write("nested.stl", nested));
  REQUIRE_FALSE(inner.ok());
  CHECK(inner.error().message.find("line 2") != std::string::npos);
  Result<Mesh> trailing = read_mesh(dir.write("trailing.stl", two + "facet normal 0 0 1\n"));
  REQUIRE_FALSE(trailing.ok());
  CHECK(trailing.error().message.find("outside a 'solid'") != std::string::npos);
}

TEST_CASE("a named pipe, a device or an oversized file as a mesh path is refused at once", "[mesh_io]") {
  const test::TempDir dir("io_special");
  for (const char* name : {"pipe.off", "pipe.stl", "pipe.3mf"}) {
    const std::string fifo = dir.file(name);
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  }
  for (const char* name : {"pipe.off", "pipe.stl"}) {
    Result<Mesh> m = read_mesh(dir.file(name));
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().kind == ErrorKind::kIo);
    CHECK(m.error().message.find("named pipe") != std::string::npos);
  }
  Result<std::vector<Mesh>> piped_3mf = read_3mf(dir.file("pipe.3mf"));
  REQUIRE_FALSE(piped_3mf.ok());
  CHECK(piped_3mf.error().kind == ErrorKind::kIo);
  Result<Build3mf> piped_build = read_3mf_build(dir.file("pipe.3mf"));
  REQUIRE_FALSE(piped_build.ok());
  CHECK(piped_build.error().kind == ErrorKind::kIo);

  // A sparse 3 GiB file takes no disk space but is over the 2 GiB cap.
  const std::string huge = dir.write("huge.ply", "ply\n");
  std::error_code ec;
  fs::resize_file(huge, std::uintmax_t(3) << 30, ec);
  if (!ec) {
    Result<Mesh> m = read_mesh(huge);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().kind == ErrorKind::kIo);
    CHECK(m.error().message.find("3 GiB, more than the 2 GiB limit") != std::string::npos);
  }
}

TEST_CASE("headers declaring more than the file holds are refused before reading", "[mesh_io]") {
  const test::TempDir dir("io_liars");
  Result<Mesh> off = read_mesh(dir.write("liar.off", "OFF\n2000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  REQUIRE_FALSE(off.ok());
  CHECK(off.error().kind == ErrorKind::kParse);
  CHECK(off.error().message.find("header declares 2000000000 vertices") != std::string::npos);
  CHECK(off.error().message.find("need at least") != std::string::npos);

  const std::string ply_head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Result<Mesh> ply = read_mesh(dir.write("liar.ply", ply_head + std::string(100, '\0')));
  REQUIRE_FALSE(ply.ok());
  CHECK(ply.error().kind == ErrorKind::kParse);
  CHECK(ply.error().message.find("2000000000 'vertex'") != std::string::npos);
  CHECK(ply.error().message.find("24000000001 bytes") != std::string::npos);

  const std::string ascii =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1000000\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  Result<Mesh> ascii_liar = read_mesh(dir.write("liar_ascii.ply", ascii));
  REQUIRE_FALSE(ascii_liar.ok());
  CHECK(ascii_liar.error().message.find("1000000 'face'") != std::string::npos);
}

TEST_CASE("PLY elements without properties are skipped however large their count", "[mesh_io]") {
  const test::TempDir dir("io_ply_empty");
  // Each such element once took ~2^31 empty loop turns; forty of them spun for minutes.
  std::string ply = "ply\nformat ascii 1.0\n";
  for (int k = 0; k < 40; ++k) ply += "element nothing" + std::to_string(k) + " 2147483647\n";
  ply +=
      "element vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const auto start = std::chrono::steady_clock::now();
  Result<Mesh> m = read_mesh(dir.write("empty_elements.ply", ply));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO((m ? "" : m.error().message));
  REQUIRE(m.ok());
  CHECK(m->vertices.size() == 3);
  CHECK(m->faces.size() == 1);
  CHECK(seconds < 1.0);
}

TEST_CASE("read_mesh takes a 3MF file as one mesh of its build items at their transforms", "[mesh_io]") {
  const test::TempDir dir("io_3mf_mesh");
  Build3mf build;
  build.objects = {make_cube(1.0)};
  Build3mfItem left, right;
  left.translation = Vec3(-2, 0, 0);
  right.linear << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  right.translation = Vec3(2, 0, 0.5);
  build.items = {left, right};
  REQUIRE(write_3mf_build(dir.file("two.3mf"), build).ok());
  Result<Mesh> two = read_mesh(dir.file("two.3mf"));
  INFO((two ? "" : two.error().message));
  REQUIRE(two.ok());
  CHECK(two->vertices.size() == 16);
  CHECK(two->faces.size() == 24);
  const Box3 box = bounding_box(*two);
  CHECK(box.lo == Vec3(-2.5, -0.5, -0.5));
  CHECK(box.hi == Vec3(2.5, 0.5, 1.0));
  // What write_mesh writes as .3mf reads back as the same mesh (coordinates as floats).
  REQUIRE(write_mesh(dir.file("cube.3mf"), make_cube(0.5)).ok());
  Result<Mesh> cube = read_mesh(dir.file("cube.3mf"));
  REQUIRE(cube.ok());
  CHECK(cube->vertices == make_cube(0.5).vertices);
  CHECK(cube->faces == make_cube(0.5).faces);
}

TEST_CASE("a 3MF build's objects and item transforms read back as written", "[mesh_io]") {
  const test::TempDir dir("io_3mf_build");
  Build3mf build;
  build.objects = {make_cube(1.0), make_box(Vec3(0, 0, 0), Vec3(0.25, 0.5, 2))};
  Build3mfItem turned;
  turned.object = 0;
  turned.linear << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // a quarter turn about z
  turned.translation = Vec3(1.5, 0.25, -3.0);
  Build3mfItem plain;
  plain.object = 1;
  Build3mfItem tilted;  // short decimals, not floats: the file holds "0.6", read back as the float nearest to it
  tilted.object = 0;
  tilted.linear << 0.6, -0.8, 0, 0.8, 0.6, 0, 0, 0, 1;
  tilted.translation = Vec3(0.1, 2.5, -3.25);
  build.items = {turned, plain, tilted};
  const std::string path = dir.file("build.3mf");
  REQUIRE(write_3mf_build(path, build).ok());

  Result<Build3mf> back = read_3mf_build(path);
  INFO((back ? "" : back.error().message));
  REQUIRE(back.ok());
  REQUIRE(back->objects.size() == 2);
  REQUIRE(back->items.size() == 3);
  for (size_t k = 0; k < 2; ++k) {
    CHECK(back->objects[k].faces == build.objects[k].faces);
    CHECK(back->objects[k].vertices == build.objects[k].vertices);
  }
  for (size_t i = 0; i < 3; ++i) {
    INFO("item " << i);
    CHECK(back->items[i].object == build.items[i].object);
    CHECK(back->items[i].linear == build.items[i].linear.cast<float>().cast<double>());
    CHECK(back->items[i].translation == build.items[i].translation.cast<float>().cast<double>());
  }
  CHECK(back->items[0].linear(0, 1) == -1.0);
  CHECK(back->items[0].translation == Vec3(1.5, 0.25, -3.0));
  CHECK(back->items[1].linear == Mat3::Identity());

  // write_3mf: one object per mesh, identity transforms.
  REQUIRE(write_3mf(dir.file("plain.3mf"), build.objects).ok());
  Result<Build3mf> plain_back = read_3mf_build(dir.file("plain.3mf"));
  REQUIRE(plain_back.ok());
  REQUIRE(plain_back->items.size() == 2);
  CHECK(plain_back->items[1].object == 1);
  CHECK(plain_back->items[1].translation == Vec3::Zero());

  Build3mf dangling = build;
  dangling.items[2].object = 7;
  Status refused = write_3mf_build(dir.file("dangling.3mf"), dangling);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().kind == ErrorKind::kBadIndex);
  Result<Build3mf> garbage = read_3mf_build(dir.write("garbage.3mf", "PK\x03\x04 not really a zip"));
  REQUIRE_FALSE(garbage.ok());
  CHECK(garbage.error().kind == ErrorKind::kParse);
  CHECK(garbage.error().message.find(dir.file("garbage.3mf")) == 0);
}

TEST_CASE("lib3mf 1.8 writes 3MF coordinates with 6 decimals, transforms with 6 digits", "[mesh_io]") {
  // Measured, and pinned so that a change of writer is noticed: a 3MF written
  // here holds less than a float. What `ipack validate FILE.3mf` certifies is
  // what the file holds.
  const test::TempDir dir("io_3mf_precision");
  Build3mf build;
  build.objects = {make_cube(1.0)};
  build.objects[0].vertices[0] = Vec3(1.0 / 3.0, 1.23456789e-5, 0.5);
  Build3mfItem item;
  item.translation = Vec3(1e5 / 7.0, 0, 0);
  build.items = {item};
  REQUIRE(write_3mf_build(dir.file("p.3mf"), build).ok());
  Result<Build3mf> back = read_3mf_build(dir.file("p.3mf"));
  REQUIRE(back.ok());
  const Vec3 v = back->objects[0].vertices[0];
  CHECK(v.x() == double(0.333333f));
  CHECK(v.y() == double(0.000012f));
  CHECK(v.z() == 0.5);
  CHECK(back->items[0].translation.x() == double(14285.7f));
}

TEST_CASE("a 3MF build keeps its object names and its unit", "[mesh_io]") {
  const test::TempDir dir("io_3mf_names");
  Build3mf build;
  build.objects = {make_cube(1.0), make_cube(0.5)};
  build.names = {"bunny", "gear"};
  build.unit = "inch";
  build.items = {Build3mfItem{0}, Build3mfItem{1}, Build3mfItem{1}};
  REQUIRE(write_3mf_build(dir.file("named.3mf"), build).ok());
  Result<Build3mf> back = read_3mf_build(dir.file("named.3mf"));
  REQUIRE(back.ok());
  CHECK(back->names == build.names);
  CHECK(back->unit == "inch");
  CHECK(back->items.size() == 3);

  build.unit = "furlong";
  Status refused = write_3mf_build(dir.file("furlong.3mf"), build);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().kind == ErrorKind::kInvalidArgument);
  build.unit = "millimeter";
  build.names = {"only one"};
  CHECK_FALSE(write_3mf_build(dir.file("names.3mf"), build).ok());

  CHECK(unit_3mf("mm") == "millimeter");
  CHECK(unit_3mf("in") == "inch");
  CHECK(unit_3mf("meter") == "meter");
  CHECK(unit_3mf("yard").empty());
}

TEST_CASE("written_build_shift bounds how far written transforms move far vertices", "[mesh_io]") {
  // Rotated build items of a cube whose corners are 0.9 from its origin, at
  // translations up to 300: each vertex as read back, L·v + t with the file's
  // floats, stays within the bound of where the doubles put it; and the
  // rotation as written is within kWrittenRotationDefect of a proper one.
  const test::TempDir dir("io_3mf_shift");
  Build3mf build;
  build.objects = {make_box(Vec3::Constant(-0.5), Vec3(0.5, 0.5, 0.3))};
  Rng rng(11);
  for (int i = 0; i < 40; ++i) {
    Build3mfItem item;
    Eigen::Quaterniond q(standard_normal(rng), standard_normal(rng), standard_normal(rng), standard_normal(rng));
    item.linear = q.normalized().toRotationMatrix();
    const double magnitude = i < 20 ? 1.0 : 300.0;
    item.translation = Vec3(uniform(rng, 0.9, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, 0.99, 1.0)) * magnitude;
    build.items.push_back(item);
  }
  REQUIRE(write_3mf_build(dir.file("shift.3mf"), build).ok());
  Result<Build3mf> back = read_3mf_build(dir.file("shift.3mf"));
  REQUIRE(back.ok());
  REQUIRE(back->items.size() == build.items.size());
  double radius = 0.0;
  for (const Vec3& v : build.objects[0].vertices) radius = std::max(radius, v.norm());
  double worst_ratio = 0.0;
  for (size_t i = 0; i < build.items.size(); ++i) {
    const Build3mfItem& a = build.items[i];
    const Build3mfItem& b = back->items[i];
    const double bound = written_build_shift(radius, a.translation.cwiseAbs().maxCoeff());
    for (size_t k = 0; k < build.objects[0].vertices.size(); ++k) {
      const Vec3 exact = a.linear * build.objects[0].vertices[k] + a.translation;
      const Vec3 written = b.linear * back->objects[0].vertices[k] + b.translation;
      worst_ratio = std::max(worst_ratio, (written - exact).norm() / bound);
    }
    const Mat3 l = b.linear;
    CHECK((l * l.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() < kWrittenRotationDefect);
    CHECK(std::abs(l.determinant() - 1.0) < kWrittenRotationDefect);
  }
  CHECK(worst_ratio <= 1.0);
  // The bound is not loose by orders of magnitude: translations near 1 and
  // 300 are rounded at their 6th digit.
  CHECK(worst_ratio > 0.05);
}
