#include "engine/validate_build.h"

#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"

#include <algorithm>
#include <chrono>

namespace ipack::engine {

Result<BuildValidation> validate_3mf_file(const std::string& build_path, const std::string& container_path,
                                          const ValidateOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Result<geometry::Build3mf> build = geometry::read_3mf_build(build_path);
  if (!build) return build.error();
  Result<geometry::Mesh> container = geometry::load_checked_mesh(container_path);
  if (!container) return container.error();

  // The certifier's exact tests assume closed, oriented, self-intersection-free
  // surfaces: each object is checked as a layout's meshes are.
  std::vector<double> volumes(build->objects.size(), 0.0);
  std::vector<char> used(build->objects.size(), 0);
  for (const geometry::Build3mfItem& item : build->items) used[std::size_t(item.object)] = 1;
  for (std::size_t k = 0; k < build->objects.size(); ++k) {
    if (!used[k]) continue;
    const std::string name = build_path + ": mesh object " + std::to_string(k);
    if (Status s = geometry::check_mesh(build->objects[k], name); !s) return s.error();
    volumes[k] = geometry::signed_volume(build->objects[k]);
  }

  BuildValidation out;
  std::vector<ValidateItem> items;
  items.reserve(build->items.size());
  for (const geometry::Build3mfItem& item : build->items) {
    geometry::RigidTransform pose;
    pose.rotation = item.linear;  // as written: validate_items flags it unless it is a proper rotation
    pose.translation = item.translation;
    items.push_back({&build->objects[std::size_t(item.object)], pose, volumes[std::size_t(item.object)]});
    out.item_objects.push_back(item.object);
  }
  // A rotation written with 6 significant digits is a rotation to about 1e-6;
  // what is certified is the transform as written, whatever its defect, and
  // the check still refuses a scaling or a mirror.
  ValidateOptions build_options = options;
  build_options.rotation_tolerance = std::max(options.rotation_tolerance, geometry::kWrittenRotationDefect);
  out.report = validate_items(*container, items, build_options);
  out.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ipack::engine
