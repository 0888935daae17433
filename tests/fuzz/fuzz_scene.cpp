// libFuzzer harness of apps/scene_file.h read_scene (the `pack` scene JSON).
// No flag is "given", so every setting in the file is applied. The oracle: a
// scene that reads back has a container, objects with count >= 1, and
// parameters inside their documented ranges; errors name the file.

#include "apps/param_table.h"
#include "apps/scene_file.h"
#include "fuzz_file.h"

#include <string>
#include <variant>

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
  if (scene->container.empty() || scene->objects.empty()) std::abort();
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
