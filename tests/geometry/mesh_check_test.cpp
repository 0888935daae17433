// One test per malformed-input kind, each from a file written by the test, so
// that the whole path (read_mesh + check_mesh) is exercised.

#include "geometry/mesh_check.h"

#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

using namespace ipack;
using namespace ipack::geometry;
namespace fs = std::filesystem;

namespace {

// One directory for the whole binary: every file written here has its own name.
const test::TempDir& dir() {
  static const test::TempDir d("check");
  return d;
}

/// OFF text for any vertex/face lists, including invalid ones.
std::string off(const std::vector<Vec3>& v, const std::vector<std::vector<int>>& f) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << v.size() << " " << f.size() << " 0\n";
  for (const Vec3& p : v) s << p[0] << " " << p[1] << " " << p[2] << "\n";
  for (const auto& face : f) {
    s << face.size();
    for (int i : face) s << " " << i;
    s << "\n";
  }
  return s.str();
}

std::string off(const Mesh& m) {
  std::vector<std::vector<int>> f;
  for (const Face& x : m.faces) f.push_back({x[0], x[1], x[2]});
  return off(m.vertices, f);
}

const std::vector<Vec3> kTetV = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<std::vector<int>> kTetF = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

/// Loads `text` as file `name` and returns the error (test fails if it loads).
Error load_error(const std::string& name, const std::string& text) {
  const std::string path = dir().write(name, text);
  Result<Mesh> m = load_checked_mesh(path);
  REQUIRE_FALSE(m.ok());
  INFO(m.error().message);
  CHECK(m.error().message.rfind(path + ": ", 0) == 0);  // names the file first
  return m.error();
}

}  // namespace

TEST_CASE("the reference tetrahedron passes", "[mesh_check]") {
  MeshReport r;
  Result<Mesh> m = load_checked_mesh(dir().write("tet.off", off(kTetV, kTetF)), nullptr, &r);
  REQUIRE(m.ok());
  CHECK(r.vertices == 4);
  CHECK(r.faces == 4);
  CHECK(r.volume == Approx(1.0 / 6.0));
  CHECK(r.closed);
  CHECK(r.manifold);
  CHECK(r.oriented);
  CHECK_FALSE(r.self_intersecting);
  CHECK_FALSE(r.flipped);
  CHECK(r.box.hi == Vec3(1, 1, 1));
}

TEST_CASE("missing or unreadable file -> kIo", "[mesh_check]") {
  Result<Mesh> m = load_checked_mesh((dir().path / "nope.off").string());
  REQUIRE_FALSE(m.ok());
  CHECK(m.error().kind == ErrorKind::kIo);
  CHECK(m.error().message.find("nope.off") != std::string::npos);
  Result<Mesh> d = load_checked_mesh(dir().path.string() + "/");
  REQUIRE_FALSE(d.ok());
}

TEST_CASE("truncated file -> kParse", "[mesh_check]") {
  const std::string full = off(kTetV, kTetF);
  const Error e = load_error("trunc.off", full.substr(0, full.size() - 12));
  CHECK(e.kind == ErrorKind::kParse);
  CHECK(e.message.find("truncated") != std::string::npos);
  CHECK(load_error("trunc2.off", "OFF\n4 4 0\n0 0 0\n1 0").kind == ErrorKind::kParse);
}

TEST_CASE("bad indices -> kBadIndex", "[mesh_check]") {
  auto f = kTetF;
  f[2][1] = 4;
  const Error e = load_error("index.off", off(kTetV, f));
  CHECK(e.kind == ErrorKind::kBadIndex);
  CHECK(e.message.find("vertex 4") != std::string::npos);
  f[2][1] = -1;
  CHECK(load_error("neg.off", off(kTetV, f)).kind == ErrorKind::kBadIndex);
}

TEST_CASE("NaN or infinite coordinate -> kNonFinite", "[mesh_check]") {
  CHECK(load_error("nan.off", "OFF\n4 4 0\n0 0 0\n1 0 nan\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n").kind ==
        ErrorKind::kNonFinite);
  CHECK(load_error("inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n").kind == ErrorKind::kNonFinite);
  Mesh m = make_cube(1.0);
  m.vertices[3][0] = std::numeric_limits<double>::quiet_NaN();
  const Status s = check_mesh(m, "in-memory");
  REQUIRE_FALSE(s.ok());
  CHECK(s.error().kind == ErrorKind::kNonFinite);
}

TEST_CASE("empty mesh -> kEmpty", "[mesh_check]") {
  CHECK(load_error("empty.off", "OFF\n0 0 0\n").kind == ErrorKind::kEmpty);
  CHECK(load_error("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n").kind == ErrorKind::kEmpty);
}

TEST_CASE("zero-area or repeated-vertex face -> kDegenerateFace", "[mesh_check]") {
  auto v = kTetV;
  v.push_back({0.5, 0.5, 0});  // on the hypotenuse of face {0,2,1}'s edge 1-2
  auto f = kTetF;
  f.push_back({1, 4, 2});
  const Error e = load_error("sliver.off", off(v, f));
  CHECK(e.kind == ErrorKind::kDegenerateFace);
  CHECK(e.message.find("1 degenerate") != std::string::npos);
  auto g = kTetF;
  g[3] = {1, 1, 3};
  CHECK(load_error("repeat.off", off(kTetV, g)).kind == ErrorKind::kDegenerateFace);
}

TEST_CASE("open boundary -> kOpenBoundary", "[mesh_check]") {
  auto f = kTetF;
  f.pop_back();
  const Error e = load_error("open.off", off(kTetV, f));
  CHECK(e.kind == ErrorKind::kOpenBoundary);
  CHECK(e.message.find("3 open boundary edges (first at vertices 1-2)") != std::string::npos);
}

TEST_CASE("non-manifold edge and vertex -> kNonManifold", "[mesh_check]") {
  // Two tetrahedra sharing the edge 0-1: four faces on that edge.
  std::vector<Vec3> v = kTetV;
  v.push_back({0.3, -1, -0.2});
  v.push_back({0.4, -0.2, -1});
  std::vector<std::vector<int>> f = kTetF;
  for (auto face : std::vector<std::vector<int>>{{0, 5, 1}, {0, 1, 4}, {0, 4, 5}, {1, 5, 4}}) f.push_back(face);
  const Error edge = load_error("nm_edge.off", off(v, f));
  CHECK(edge.kind == ErrorKind::kNonManifold);
  CHECK(edge.message.find("edge") != std::string::npos);

  // Two tetrahedra touching at vertex 0 only: every edge is fine, vertex 0 is pinched.
  std::vector<Vec3> w = kTetV;
  for (const Vec3& p : {Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)}) w.push_back(p);
  std::vector<std::vector<int>> g = kTetF;
  for (auto face : std::vector<std::vector<int>>{{0, 4, 5}, {0, 5, 6}, {0, 6, 4}, {4, 6, 5}}) g.push_back(face);
  const Error vertex = load_error("nm_vertex.off", off(w, g));
  CHECK(vertex.kind == ErrorKind::kNonManifold);
  CHECK(vertex.message.find("vertex 0") != std::string::npos);
}

TEST_CASE("inconsistent orientation -> kInconsistentOrientation", "[mesh_check]") {
  auto f = kTetF;
  std::swap(f[1][1], f[1][2]);
  CHECK(load_error("orient.off", off(kTetV, f)).kind == ErrorKind::kInconsistentOrientation);
}

TEST_CASE("flat closed mesh -> kZeroVolume", "[mesh_check]") {
  // A square "pillow": top and bottom triangulated along different diagonals,
  // so every edge has two opposite faces and no face is degenerate, yet the
  // solid is flat. Zero volume is checked before self-intersection on purpose.
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<std::vector<int>> f = {{0, 1, 2}, {0, 2, 3}, {1, 0, 3}, {1, 3, 2}};
  CHECK(load_error("flat.off", off(v, f)).kind == ErrorKind::kZeroVolume);
}

TEST_CASE("two overlapping cubes in one file -> kSelfIntersection", "[mesh_check]") {
  Mesh a = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Mesh b = make_box(Vec3(0.5, 0.25, 0.3), Vec3(1.5, 1.2, 1.1));
  const int offset = int(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Face f : b.faces) a.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  MeshReport r;
  const std::string path = dir().write("overlap.off", off(a));
  Result<Mesh> m = load_checked_mesh(path, nullptr, &r);
  REQUIRE_FALSE(m.ok());
  CHECK(m.error().kind == ErrorKind::kSelfIntersection);
  CHECK(r.self_intersecting);
  CHECK(r.closed);
  // Two disjoint cubes in one file are fine.
  Mesh c = make_box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const Mesh d = make_box(Vec3(2, 0, 0), Vec3(3, 1, 1));
  c.vertices.insert(c.vertices.end(), d.vertices.begin(), d.vertices.end());
  for (Face f : d.faces) c.faces.push_back({f[0] + 8, f[1] + 8, f[2] + 8});
  CHECK(check_mesh(c, "two").ok());
}

TEST_CASE("inverted mesh is flipped with a warning", "[mesh_check]") {
  Mesh cube = make_cube(2.0);
  flip_orientation(cube);
  std::vector<std::string> warnings;
  MeshReport r;
  Result<Mesh> m = load_checked_mesh(dir().write("inverted.off", off(cube)), &warnings, &r);
  REQUIRE(m.ok());
  CHECK(r.flipped);
  CHECK(r.volume == 8.0);
  CHECK(signed_volume(*m) == 8.0);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("inverted.off") != std::string::npos);
  CHECK(m->faces == make_cube(2.0).faces);
}
