// 3MF in and out through lib3mf 1.8's C interface. Every lib3mf call returns
// a result code; each one is checked, and a failure is reported with
// lib3mf's own message, because a getter that fails leaves its output
// unset (a vertex count of garbage, an empty transform) rather than throwing.

#include "geometry/mesh_io_3mf.h"

#include "geometry/file_io.h"
#include "geometry/mesh_io.h"

#include <Model/COM/NMR_DLLInterfaces.h>

#include <cmath>
#include <map>
#include <utility>

namespace ipack::geometry {
namespace {

Error err(ErrorKind kind, const std::string& path, const std::string& what) {
  return make_error(kind, path + ": " + what);
}

/// Owns one lib3mf reference and releases it on scope exit.
class Lib3mfHandle {
 public:
  Lib3mfHandle() = default;
  explicit Lib3mfHandle(NMR::PLib3MFBase* p) : p_(p) {}
  Lib3mfHandle(Lib3mfHandle&& o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
  Lib3mfHandle& operator=(Lib3mfHandle&& o) noexcept {
    std::swap(p_, o.p_);
    return *this;
  }
  Lib3mfHandle(const Lib3mfHandle&) = delete;
  Lib3mfHandle& operator=(const Lib3mfHandle&) = delete;
  ~Lib3mfHandle() {
    if (p_) NMR::lib3mf_release(p_);
  }

 private:
  NMR::PLib3MFBase* p_ = nullptr;
};

/// `what`, followed by lib3mf's last error on `obj` when it has one.
std::string lib3mf_message(NMR::PLib3MFBase* obj, const std::string& what) {
  ::DWORD code = 0;
  LPCSTR msg = nullptr;
  if (obj && NMR::lib3mf_getlasterror(obj, &code, &msg) == LIB3MF_OK && msg && *msg)
    return what + " (lib3mf: " + msg + ")";
  return what;
}

bool is_identity(const Build3mfItem& item) {
  return item.linear == Mat3::Identity() && item.translation == Vec3::Zero();
}

// lib3mf's MODELTRANSFORM holds rows of [linear | translation]:
// world_r = sum_c fields[r][c] * v_c + fields[r][3].
NMR::MODELTRANSFORM to_lib3mf(const Build3mfItem& item) {
  NMR::MODELTRANSFORM t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.m_fFields[r][c] = float(item.linear(r, c));
    t.m_fFields[r][3] = float(item.translation[r]);
  }
  return t;
}

void from_lib3mf(const NMR::MODELTRANSFORM& t, Build3mfItem& item) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) item.linear(r, c) = double(t.m_fFields[r][c]);
    item.translation[r] = double(t.m_fFields[r][3]);
  }
}

constexpr NMR::eModelUnit kUnitOfName[] = {NMR::MODELUNIT_MICROMETER, NMR::MODELUNIT_MILLIMETER,
                                           NMR::MODELUNIT_CENTIMETER, NMR::MODELUNIT_INCH,
                                           NMR::MODELUNIT_FOOT, NMR::MODELUNIT_METER};

/// kUnits3mf's index of a 3MF unit name, or -1.
int unit_index(const std::string& name) {
  for (int k = 0; k < int(std::size(kUnits3mf)); ++k)
    if (name == kUnits3mf[k]) return k;
  return -1;
}

Status check_build(const std::string& path, const Build3mf& build) {
  if (unit_index(build.unit) < 0)
    return err(ErrorKind::kInvalidArgument, path, "refusing to write: unknown 3MF unit '" + build.unit + "'");
  if (!build.names.empty() && build.names.size() != build.objects.size())
    return err(ErrorKind::kInvalidArgument, path,
               "refusing to write: " + std::to_string(build.names.size()) + " names for " +
                   std::to_string(build.objects.size()) + " objects");
  for (size_t i = 0; i < build.objects.size(); ++i) {
    const Mesh& m = build.objects[i];
    for (size_t f = 0; f < m.faces.size(); ++f)
      for (int v : m.faces[f])
        if (v < 0 || v >= int(m.vertices.size()))
          return err(ErrorKind::kBadIndex, path,
                     "refusing to write: object " + std::to_string(i) + " face " + std::to_string(f) +
                         " refers to vertex " + std::to_string(v));
  }
  for (size_t i = 0; i < build.items.size(); ++i)
    if (build.items[i].object < 0 || build.items[i].object >= int(build.objects.size()))
      return err(ErrorKind::kBadIndex, path,
                 "refusing to write: build item " + std::to_string(i) + " refers to object " +
                     std::to_string(build.items[i].object) + " of " + std::to_string(build.objects.size()));
  return Ok{};
}

// ---------------------------------------------------------------- writing

/// Adds one mesh object to the model; `object` receives lib3mf's handle.
Status add_mesh_object(const std::string& path, NMR::PLib3MFModel* model, const Mesh& m, const std::string& name,
                       NMR::PLib3MFModelMeshObject** object) {
  *object = nullptr;
  if (NMR::lib3mf_model_addmeshobject(model, object) != LIB3MF_OK || !*object)
    return err(ErrorKind::kInternal, path, lib3mf_message(model, "lib3mf could not add a mesh object"));
  if (NMR::lib3mf_object_setnameutf8(*object, name.c_str()) != LIB3MF_OK)
    return err(ErrorKind::kInternal, path, lib3mf_message(*object, "lib3mf could not name " + name));
  std::vector<NMR::MODELMESHVERTEX> verts(m.vertices.size());
  for (size_t v = 0; v < m.vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) verts[v].m_fPosition[k] = float(m.vertices[v][k]);
  std::vector<NMR::MODELMESHTRIANGLE> tris(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) tris[f].m_nIndices[k] = ::DWORD(m.faces[f][size_t(k)]);
  if (NMR::lib3mf_meshobject_setgeometry(*object, verts.data(), ::DWORD(verts.size()), tris.data(),
                                         ::DWORD(tris.size())) != LIB3MF_OK)
    return err(ErrorKind::kInternal, path, lib3mf_message(*object, "lib3mf rejected the geometry of " + name));
  return Ok{};
}

Status write_model(const std::string& path, NMR::PLib3MFModel* model) {
  NMR::PLib3MFModelWriter* writer = nullptr;
  if (NMR::lib3mf_model_querywriter(model, "3mf", &writer) != LIB3MF_OK || !writer)
    return err(ErrorKind::kInternal, path, lib3mf_message(model, "lib3mf has no 3mf writer"));
  const Lib3mfHandle writer_ref(writer);
  return replace_file_atomically(path, [&](const std::string& tmp) -> Status {
    if (NMR::lib3mf_writer_writetofileutf8(writer, tmp.c_str()) != LIB3MF_OK)
      return err(ErrorKind::kIo, path, lib3mf_message(writer, "cannot write 3MF"));
    return Ok{};
  });
}

// ---------------------------------------------------------------- reading

/// A model read from `path` (through read_input_file, so only a regular file
/// within the size cap reaches lib3mf).
Result<Lib3mfHandle> read_model(const std::string& path, NMR::PLib3MFModel** model) {
  Result<std::string> bytes = read_input_file(path, kMaxMeshFileBytes, "3MF file");
  if (!bytes) return bytes.error();
  if (bytes->empty()) return err(ErrorKind::kParse, path, "file is empty (0 bytes)");
  *model = nullptr;
  if (NMR::lib3mf_createmodel(model) != LIB3MF_OK || !*model)
    return err(ErrorKind::kInternal, path, "lib3mf could not create a model");
  Lib3mfHandle model_ref(*model);
  NMR::PLib3MFModelReader* reader = nullptr;
  if (NMR::lib3mf_model_queryreader(*model, "3mf", &reader) != LIB3MF_OK || !reader)
    return err(ErrorKind::kInternal, path, lib3mf_message(*model, "lib3mf has no 3mf reader"));
  const Lib3mfHandle reader_ref(reader);
  if (NMR::lib3mf_reader_readfrombuffer(reader, reinterpret_cast<::BYTE*>(bytes->data()), bytes->size()) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(reader, "not a readable 3MF file"));
  return model_ref;
}

/// The vertices and triangles of one mesh object, each call checked.
Result<Mesh> read_mesh_object(const std::string& path, NMR::PLib3MFModelMeshObject* obj, const std::string& name) {
  ::DWORD nv = 0, nt = 0;
  if (NMR::lib3mf_meshobject_getvertexcount(obj, &nv) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(obj, "cannot read the vertex count of " + name));
  if (NMR::lib3mf_meshobject_gettrianglecount(obj, &nt) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(obj, "cannot read the triangle count of " + name));
  std::vector<NMR::MODELMESHVERTEX> verts(nv);
  std::vector<NMR::MODELMESHTRIANGLE> tris(nt);
  ::DWORD got = 0;
  if (nv && (NMR::lib3mf_meshobject_getvertices(obj, verts.data(), nv, &got) != LIB3MF_OK || got != nv))
    return err(ErrorKind::kParse, path, lib3mf_message(obj, "cannot read the vertices of " + name));
  if (nt && (NMR::lib3mf_meshobject_gettriangleindices(obj, tris.data(), nt, &got) != LIB3MF_OK || got != nt))
    return err(ErrorKind::kParse, path, lib3mf_message(obj, "cannot read the triangles of " + name));
  Mesh m;
  m.vertices.reserve(nv);
  for (const auto& v : verts) m.vertices.emplace_back(v.m_fPosition[0], v.m_fPosition[1], v.m_fPosition[2]);
  m.faces.reserve(nt);
  for (size_t t = 0; t < tris.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      if (tris[t].m_nIndices[k] >= nv)
        return err(ErrorKind::kBadIndex, path,
                   name + " triangle " + std::to_string(t) + " refers to vertex " +
                       std::to_string(tris[t].m_nIndices[k]) + " but the object has " + std::to_string(nv));
    m.faces.push_back({int(tris[t].m_nIndices[0]), int(tris[t].m_nIndices[1]), int(tris[t].m_nIndices[2])});
  }
  return m;
}

/// The object's name as the file holds it (empty when it has none).
Result<std::string> read_object_name(const std::string& path, NMR::PLib3MFModelObjectResource* obj,
                                     const std::string& what) {
  ::ULONG needed = 0;
  if (NMR::lib3mf_object_getnameutf8(obj, nullptr, 0, &needed) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(obj, "cannot read the name of " + what));
  if (needed == 0) return std::string();
  std::string name(needed + 1, '\0');
  if (NMR::lib3mf_object_getnameutf8(obj, name.data(), ::ULONG(name.size()), &needed) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(obj, "cannot read the name of " + what));
  name.resize(std::min<std::size_t>(needed, name.size()));
  while (!name.empty() && name.back() == '\0') name.pop_back();
  return name;
}

struct ReadObject {
  ::DWORD id = 0;
  Mesh mesh;
  std::string name;
};

/// Every mesh object in resource order, with its resource id and name.
Result<std::vector<ReadObject>> read_mesh_objects(const std::string& path, NMR::PLib3MFModel* model) {
  NMR::PLib3MFModelResourceIterator* iter = nullptr;
  if (NMR::lib3mf_model_getmeshobjects(model, &iter) != LIB3MF_OK || !iter)
    return err(ErrorKind::kParse, path, lib3mf_message(model, "lib3mf cannot list the mesh objects"));
  const Lib3mfHandle iter_ref(iter);
  std::vector<ReadObject> out;
  for (;;) {
    ::BOOL has_next = false;
    if (NMR::lib3mf_resourceiterator_movenext(iter, &has_next) != LIB3MF_OK)
      return err(ErrorKind::kParse, path, lib3mf_message(iter, "lib3mf cannot step through the mesh objects"));
    if (!has_next) break;
    NMR::PLib3MFModelResource* res = nullptr;
    const std::string name = "mesh object " + std::to_string(out.size());
    if (NMR::lib3mf_resourceiterator_getcurrent(iter, &res) != LIB3MF_OK || !res)
      return err(ErrorKind::kParse, path, lib3mf_message(iter, "lib3mf cannot return " + name));
    const Lib3mfHandle res_ref(res);
    ::DWORD id = 0;
    if (NMR::lib3mf_resource_getresourceid(res, &id) != LIB3MF_OK)
      return err(ErrorKind::kParse, path, lib3mf_message(res, "cannot read the resource id of " + name));
    const std::string what = name + " (id " + std::to_string(id) + ")";
    Result<Mesh> m = read_mesh_object(path, static_cast<NMR::PLib3MFModelMeshObject*>(res), what);
    if (!m) return m.error();
    Result<std::string> object_name = read_object_name(path, static_cast<NMR::PLib3MFModelObjectResource*>(res), what);
    if (!object_name) return object_name.error();
    out.push_back({id, std::move(m).value(), std::move(object_name).value()});
  }
  return out;
}

/// One build item: which mesh object (by resource id) and its transform.
Result<Build3mfItem> read_build_item(const std::string& path, NMR::PLib3MFModelBuildItem* item, size_t index,
                                     const std::map<::DWORD, int>& object_of_id) {
  const std::string name = "build item " + std::to_string(index);
  ::DWORD id = 0;
  if (NMR::lib3mf_builditem_getobjectresourceid(item, &id) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(item, "cannot read the object id of " + name));
  const auto found = object_of_id.find(id);
  if (found == object_of_id.end())
    return err(ErrorKind::kUnsupportedFormat, path,
               name + " places object id " + std::to_string(id) +
                   ", which is not a mesh object (components objects are not supported)");
  Build3mfItem out;
  out.object = found->second;
  ::BOOL has_transform = false;
  if (NMR::lib3mf_builditem_hasobjecttransform(item, &has_transform) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(item, "cannot read whether " + name + " has a transform"));
  if (has_transform) {
    NMR::MODELTRANSFORM t;
    if (NMR::lib3mf_builditem_getobjecttransform(item, &t) != LIB3MF_OK)
      return err(ErrorKind::kParse, path, lib3mf_message(item, "cannot read the transform of " + name));
    from_lib3mf(t, out);
    if (!out.linear.allFinite() || !out.translation.allFinite())
      return err(ErrorKind::kNonFinite, path, name + " has a non-finite transform entry");
  }
  return out;
}

Result<std::vector<Build3mfItem>> read_build_items(const std::string& path, NMR::PLib3MFModel* model,
                                                   const std::map<::DWORD, int>& object_of_id) {
  NMR::PLib3MFModelBuildItemIterator* iter = nullptr;
  if (NMR::lib3mf_model_getbuilditems(model, &iter) != LIB3MF_OK || !iter)
    return err(ErrorKind::kParse, path, lib3mf_message(model, "lib3mf cannot list the build items"));
  const Lib3mfHandle iter_ref(iter);
  std::vector<Build3mfItem> items;
  for (;;) {
    ::BOOL has_next = false;
    if (NMR::lib3mf_builditemiterator_movenext(iter, &has_next) != LIB3MF_OK)
      return err(ErrorKind::kParse, path, lib3mf_message(iter, "lib3mf cannot step through the build items"));
    if (!has_next) break;
    NMR::PLib3MFModelBuildItem* raw = nullptr;
    if (NMR::lib3mf_builditemiterator_getcurrent(iter, &raw) != LIB3MF_OK || !raw)
      return err(ErrorKind::kParse, path,
                 lib3mf_message(iter, "lib3mf cannot return build item " + std::to_string(items.size())));
    const Lib3mfHandle item_ref(raw);
    Result<Build3mfItem> item = read_build_item(path, raw, items.size(), object_of_id);
    if (!item) return item.error();
    items.push_back(*item);
  }
  return items;
}

}  // namespace

std::string unit_3mf(const std::string& name) {
  static const std::pair<const char*, const char*> kAbbreviations[] = {
      {"um", "micron"}, {"mm", "millimeter"}, {"cm", "centimeter"}, {"in", "inch"}, {"ft", "foot"}, {"m", "meter"}};
  if (unit_index(name) >= 0) return name;
  for (const auto& [abbreviation, unit] : kAbbreviations)
    if (name == abbreviation) return unit;
  return {};
}

double written_build_shift(double object_radius, double translation_magnitude) {
  constexpr double kFloatRounding = 0x1p-24;  // half an ulp of a float, relative
  // A rotation entry (|x| <= 1) through a float, "%g" (6 digits: 5e-7 at most
  // below 1) and a float again.
  constexpr double kEntryError = 5e-7 + 2.0 * kFloatRounding;
  const double r = std::abs(object_radius), t = std::abs(translation_magnitude);
  // A translation entry below t in magnitude: 6 significant digits round by
  // half a unit of the 6th digit of the decade below 10^ceil(log10 t) (5e-7
  // for entries below 1, 5e-6 from 1 to 10: 1.000005 -> 1.00000), plus the
  // two float roundings.
  const double sixth_digit = t > 0.0 ? 0.5 * std::pow(10.0, std::ceil(std::log10(t)) - 6.0) : 0.0;
  const double translation_error = sixth_digit + 2.0 * kFloatRounding * t;
  const double linear_norm = 1.0 + 3.0 * kEntryError;  // Frobenius bound of the written linear part
  return linear_norm * written_vertex_shift(r) + 3.0 * kEntryError * r + std::sqrt(3.0) * translation_error;
}

Status write_3mf(const std::string& path, const std::vector<Mesh>& meshes) {
  Build3mf build;
  build.objects = meshes;
  for (size_t i = 0; i < meshes.size(); ++i) build.items.push_back({int(i), Mat3::Identity(), Vec3::Zero()});
  return write_3mf_build(path, build);
}

Status write_3mf_build(const std::string& path, const Build3mf& build) {
  if (Status s = check_build(path, build); !s) return s;
  NMR::PLib3MFModel* model = nullptr;
  if (NMR::lib3mf_createmodel(&model) != LIB3MF_OK || !model)
    return err(ErrorKind::kInternal, path, "lib3mf could not create a model");
  const Lib3mfHandle model_ref(model);
  if (NMR::lib3mf_model_setunit(model, kUnitOfName[unit_index(build.unit)]) != LIB3MF_OK)
    return err(ErrorKind::kInternal, path, lib3mf_message(model, "lib3mf could not set the unit"));
  std::vector<Lib3mfHandle> object_refs;
  std::vector<NMR::PLib3MFModelMeshObject*> objects;
  for (size_t i = 0; i < build.objects.size(); ++i) {
    NMR::PLib3MFModelMeshObject* object = nullptr;
    const std::string name = build.names.empty() ? "object " + std::to_string(i) : build.names[i];
    const Status added = add_mesh_object(path, model, build.objects[i], name, &object);
    if (object) object_refs.emplace_back(object);
    if (!added) return added;
    objects.push_back(object);
  }
  for (const Build3mfItem& item : build.items) {
    // No transform attribute for the identity: the file says "as the object is".
    NMR::MODELTRANSFORM t = to_lib3mf(item);
    NMR::PLib3MFModelBuildItem* raw = nullptr;
    if (NMR::lib3mf_model_addbuilditem(model, objects[size_t(item.object)], is_identity(item) ? nullptr : &t, &raw) !=
            LIB3MF_OK ||
        !raw)
      return err(ErrorKind::kInternal, path, lib3mf_message(model, "lib3mf could not add a build item"));
    const Lib3mfHandle item_ref(raw);
  }
  return write_model(path, model);
}

Result<std::vector<Mesh>> read_3mf(const std::string& path) {
  NMR::PLib3MFModel* model = nullptr;
  Result<Lib3mfHandle> model_ref = read_model(path, &model);
  if (!model_ref) return model_ref.error();
  Result<std::vector<ReadObject>> objects = read_mesh_objects(path, model);
  if (!objects) return objects.error();
  std::vector<Mesh> out;
  for (ReadObject& object : *objects) out.push_back(std::move(object.mesh));
  return out;
}

Result<Build3mf> read_3mf_build(const std::string& path) {
  NMR::PLib3MFModel* model = nullptr;
  Result<Lib3mfHandle> model_ref = read_model(path, &model);
  if (!model_ref) return model_ref.error();
  Result<std::vector<ReadObject>> objects = read_mesh_objects(path, model);
  if (!objects) return objects.error();
  Build3mf build;
  std::map<::DWORD, int> object_of_id;
  for (ReadObject& object : *objects) {
    object_of_id[object.id] = int(build.objects.size());
    build.objects.push_back(std::move(object.mesh));
    build.names.push_back(std::move(object.name));
  }
  ::DWORD unit = 0;
  if (NMR::lib3mf_model_getunit(model, &unit) != LIB3MF_OK)
    return err(ErrorKind::kParse, path, lib3mf_message(model, "cannot read the unit"));
  for (int k = 0; k < int(std::size(kUnits3mf)); ++k)
    if (::DWORD(kUnitOfName[k]) == unit) build.unit = kUnits3mf[k];
  Result<std::vector<Build3mfItem>> items = read_build_items(path, model, object_of_id);
  if (!items) return items.error();
  build.items = std::move(items).value();
  return build;
}

}  // namespace ipack::geometry
