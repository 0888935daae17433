// Inputs that once crashed or hung a mesh reader under the fuzzer
// (tests/fuzz/regressions/<harness>/): each must now give a clean error or a
// usable mesh, quickly. The fuzz harnesses run the same files first on every
// fuzz run; this test keeps them checked in the ordinary build too.

#include "geometry/mesh_io.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>

using namespace ipack;
using namespace ipack::geometry;
namespace fs = std::filesystem;

namespace {

const fs::path kRegressions = fs::path(IPACK_SOURCE_DIR) / "tests/fuzz/regressions";

/// Reads `file` as a mesh of extension `ext` and checks the reader's promise.
/// @return the seconds the read took
double check_clean_read(const fs::path& file, const std::string& ext, const test::TempDir& dir) {
  const std::string path = dir.write("input" + ext, test::read_text(file));
  const auto start = std::chrono::steady_clock::now();
  const Result<Mesh> mesh = read_mesh(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(file.string() << ": " << (mesh ? "read" : mesh.error().message));
  if (mesh.ok()) {
    for (const Face& f : mesh->faces)
      for (int v : f) CHECK((v >= 0 && v < int(mesh->vertices.size())));
    for (const Vec3& v : mesh->vertices) CHECK(v.allFinite());
  } else {
    CHECK(mesh.error().message.find(path) != std::string::npos);
  }
  return seconds;
}

}  // namespace

TEST_CASE("every mesh-reader fuzz regression reads cleanly and fast", "[mesh_io][fuzz]") {
  const test::TempDir dir("fuzz_regressions");
  const std::pair<const char*, const char*> harnesses[] = {{"off", ".off"},       {"obj", ".obj"},
                                                           {"stl_ascii", ".stl"}, {"stl_binary", ".stl"},
                                                           {"ply_ascii", ".ply"}, {"ply_binary", ".ply"}};
  int files = 0;
  for (const auto& [harness, ext] : harnesses) {
    const fs::path folder = kRegressions / harness;
    if (!fs::is_directory(folder)) continue;
    for (const auto& entry : fs::directory_iterator(folder)) {
      INFO(entry.path().string());
      CHECK(check_clean_read(entry.path(), ext, dir) < 2.0);  // the hangs took minutes
      ++files;
    }
  }
  CHECK(files >= 2);  // the folder is found: a wrong path must not pass vacuously
}

TEST_CASE("a PLY element without properties is skipped however many rows it declares", "[mesh_io][fuzz]") {
  // Found by fuzz_ply_ascii (timeout): 1.1e9 rows of nothing were looped over one by one.
  const test::TempDir dir("ply_no_props");
  const std::string path = dir.write(
      "m.ply",
      "ply\nformat ascii 1.0\nelement junk 2147483647\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto start = std::chrono::steady_clock::now();
  const Result<Mesh> mesh = read_mesh(path);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 1.0);
  REQUIRE(mesh.ok());
  CHECK(mesh->vertices.size() == 3);
  CHECK(mesh->faces.size() == 1);
}
