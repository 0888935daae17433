// pack --repair: check, repair if asked, queue the repaired mesh for writing.

#include "apps/repair_inputs.h"

#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/mesh_repair.h"

#include <filesystem>

namespace ipack::apps {
namespace {

namespace fs = std::filesystem;

/// OUT_DIR/STEM.repaired.off, with -2, -3 ... when another input of the same
/// stem took that name.
std::string repaired_path(const std::string& path, const std::string& out_dir, const std::vector<RepairedFile>& taken) {
  const std::string stem = fs::path(path).stem().string();
  for (int n = 1;; ++n) {
    const std::string name = stem + (n == 1 ? "" : "-" + std::to_string(n)) + ".repaired.off";
    const std::string candidate = (fs::path(out_dir) / name).string();
    bool used = false;
    for (const RepairedFile& f : taken) used = used || f.path == candidate;
    if (!used) return candidate;
  }
}

}  // namespace

Result<geometry::Mesh> load_input_mesh(const std::string& path, bool repair, const std::string& out_dir,
                                       std::string* source, std::vector<RepairedFile>* to_write,
                                       std::vector<std::string>* notes) {
  *source = path;
  Result<geometry::Mesh> mesh = geometry::read_mesh(path);
  if (!mesh) return mesh;
  geometry::Mesh checked = *mesh;
  const Status status = geometry::check_mesh(checked, path, notes);
  if (status) return checked;
  if (!repair) return status.error();

  for (const RepairedFile& f : *to_write)
    if (f.input == path) {
      *source = f.path;
      return f.mesh;
    }
  geometry::RepairReport report;
  Result<geometry::Mesh> repaired = geometry::repair_mesh(*mesh, path, {}, &report);
  if (!repaired) return repaired;
  for (const std::string& line : geometry::describe_repair(report)) notes->push_back("repaired " + path + ": " + line);
  *source = repaired_path(path, out_dir, *to_write);
  to_write->push_back({path, *source, *repaired});
  notes->push_back("repaired " + path + ": packed as " + *source);
  return repaired;
}

Status write_repaired(const std::vector<RepairedFile>& files) {
  for (const RepairedFile& f : files)
    if (Status s = geometry::write_mesh(f.path, f.mesh); !s) return s;
  return Ok{};
}

}  // namespace ipack::apps
