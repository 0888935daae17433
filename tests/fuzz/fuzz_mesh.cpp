// libFuzzer harness of one mesh reader (geometry/mesh_io.h read_mesh), chosen
// by the file extension IPACK_FUZZ_EXT (".off", ".obj", ".stl", ".ply").
// With IPACK_FUZZ_STL_BINARY the harness rewrites the triangle count of an
// input of at least 84 bytes so that the size matches exactly (trailing bytes
// of a partial record dropped): random mutations almost never keep
// 84 + 50 n == size, and without it the binary STL path would go unfuzzed.
//
// Besides the sanitizers, a mesh that reads back must be usable: every face
// index in range, every coordinate finite; an error must name the file.

#include "fuzz_file.h"
#include "geometry/mesh_io.h"

#include <cstring>
#include <string>
#include <vector>

#ifndef IPACK_FUZZ_EXT
#error "IPACK_FUZZ_EXT must name the extension of the reader under test"
#endif

namespace {

void require_usable(const ipack::geometry::Mesh& mesh) {
  const long long nv = (long long)mesh.vertices.size();
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) {
      std::fprintf(stderr, "reader returned a non-finite vertex\n");
      std::abort();
    }
  for (const auto& f : mesh.faces)
    for (int i : f)
      if (i < 0 || i >= nv) {
        std::fprintf(stderr, "reader returned face index %d of %lld vertices\n", i, nv);
        std::abort();
      }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
#ifdef IPACK_FUZZ_STL_BINARY
  std::vector<uint8_t> fixed(data, data + size);
  if (size >= 84) {
    const uint32_t n = uint32_t((size - 84) / 50);
    std::memcpy(fixed.data() + 80, &n, 4);  // little-endian hosts only, as the fuzz build is
    fixed.resize(84 + size_t(n) * 50);
  }
  data = fixed.data();
  size = fixed.size();
#endif
  const std::string path = ipack::fuzz::write_input(std::string("input") + IPACK_FUZZ_EXT, data, size);
  const ipack::Result<ipack::geometry::Mesh> mesh = ipack::geometry::read_mesh(path);
  if (mesh.ok())
    require_usable(*mesh);
  else
    ipack::fuzz::require_names_file(mesh.error().message, path);
  return 0;
}
