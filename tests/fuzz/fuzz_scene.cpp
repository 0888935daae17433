// libFuzzer harness of apps/scene_file.h read_scene (the `pack` and `fill`
// scene JSON). No flag is "given", so every setting in the file is applied.
// The oracle: a scene that reads back is one of the three kinds the CLI runs
// (a container for `pack`, a "footprint" for `pack --minimize-height`, a
// "layout" for `fill`), objects have count >= 1, and parameters lie inside
// their documented ranges; errors name the file.

#include "apps/param_table.h"
#include "apps/scene_file.h"
#include "fuzz_file.h"

#include <cmath>
#include <string>
#include <variant>

namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

// Empty when `scene` is exactly one kind, with the values that kind needs;
// else what is wrong. Mirrors apps/cmd_pack.cpp (strip_defect, the layout
// refusal) and apps/cmd_fill.cpp (a fill scene needs "layout").
std::string kind_defect(const ipack::apps::Scene& scene) {
  const int kinds = int(!scene.container.empty()) + int(!scene.footprint.empty()) + int(!scene.layout.empty());
  if (kinds != 1) return "the scene is " + std::to_string(kinds) + " kinds (container, footprint, layout), not 1";
  if (!scene.footprint.empty() &&
      (scene.footprint.size() != 2 || !finite_positive(scene.footprint[0]) || !finite_positive(scene.footprint[1])))
    return "the footprint is not two finite sides > 0";
  if (!(scene.max_height == 0.0 || (finite_positive(scene.max_height) && !scene.footprint.empty())))
    return "max_height is set without a footprint, or is not finite and > 0";
  return "";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = ipack::fuzz::write_input("scene.json", data, size);
  ipack::engine::Params params;
  double time_limit = 0.0;
  long long work_limit = 0;
  const auto scene =
      ipack::apps::read_scene(path, params, &time_limit, &work_limit, [](const std::string&) { return false; });
  if (!scene.ok()) {
    ipack::fuzz::require_names_file(scene.error().message, path);
    return 0;
  }
  if (const std::string defect = kind_defect(*scene); !defect.empty()) {
    std::fprintf(stderr, "%s\n", defect.c_str());
    std::abort();
  }
  if (scene->objects.empty()) std::abort();
  if (work_limit < 0 || !(time_limit >= 0.0)) std::abort();
  for (const auto& o : scene->objects)
    if (o.count < 1) std::abort();
  for (const ipack::apps::ParamField& f : ipack::apps::param_fields(params)) {
    const double v = std::visit([](auto* field) { return double(*field); }, f.field);
    if (!(v >= f.lo && v <= f.hi)) {
      std::fprintf(stderr, "parameter %s = %g outside [%g, %g]\n", f.name, v, f.lo, f.hi);
      std::abort();
    }
  }
  return 0;
}
