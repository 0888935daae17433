// libFuzzer harness of geometry/mesh_io.h read_3mf (lib3mf underneath).
//
// The input is the 3D model part (3D/3dmodel.model, XML); the harness packs it
// with fixed [Content_Types].xml and _rels/.rels into a zip (libzip, with
// correct CRCs), so mutations reach lib3mf's model parser and our use of its
// results instead of dying at the zip checksum. The zip layer is libzip's,
// fuzzed upstream. The oracle: meshes that read back have in-range face
// indices and finite coordinates; errors name the file.

#include "fuzz_file.h"
#include "geometry/mesh_io.h"

#include <zip.h>

#include <string>

namespace {

const char kContentTypes[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Types "
    "xmlns=\"http://schemas.openxmlformats.org/package/2006/content-types\"><Default Extension=\"rels\" "
    "ContentType=\"application/vnd.openxmlformats-package.relationships+xml\"/><Default Extension=\"model\" "
    "ContentType=\"application/vnd.ms-package.3dmanufacturing-3dmodel+xml\"/></Types>";
const char kRels[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Relationships "
    "xmlns=\"http://schemas.openxmlformats.org/package/2006/relationships\"><Relationship "
    "Target=\"/3D/3dmodel.model\" Id=\"rel0\" Type=\"http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel\"/>"
    "</Relationships>";

void add_entry(zip_t* z, const char* name, const void* data, size_t size) {
  zip_source_t* src = zip_source_buffer(z, data, size, 0);
  if (!src || zip_file_add(z, name, src, ZIP_FL_OVERWRITE) < 0) {
    std::fprintf(stderr, "libzip: %s\n", zip_strerror(z));
    std::abort();
  }
}

/// Writes a 3MF package holding `model` as its model part to `path`.
void write_package(const std::string& path, const uint8_t* model, size_t size) {
  int code = 0;
  zip_t* z = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!z) std::abort();
  add_entry(z, "[Content_Types].xml", kContentTypes, sizeof kContentTypes - 1);
  add_entry(z, "_rels/.rels", kRels, sizeof kRels - 1);
  add_entry(z, "3D/3dmodel.model", model, size);
  if (zip_close(z) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = (ipack::fuzz::scratch_dir() / "input.3mf").string();
  write_package(path, data, size);
  const auto meshes = ipack::geometry::read_3mf(path);
  if (!meshes.ok()) {
    ipack::fuzz::require_names_file(meshes.error().message, path);
    return 0;
  }
  for (const ipack::geometry::Mesh& m : *meshes) {
    for (const auto& v : m.vertices)
      if (!v.allFinite()) std::abort();
    for (const auto& f : m.faces)
      for (int i : f)
        if (i < 0 || i >= int(m.vertices.size())) std::abort();
  }
  return 0;
}
