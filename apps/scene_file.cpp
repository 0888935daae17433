#include "apps/scene_file.h"

#include "apps/param_table.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

namespace ipack::apps {

namespace {

namespace fs = std::filesystem;

Error scene_error(const std::string& path, const std::string& what) {
  return make_error(ErrorKind::kParse, path + ": " + what);
}

}  // namespace

Result<Scene> scene_from_arguments(const std::string& container, const std::vector<std::string>& objects) {
  if (container.empty()) return make_error(ErrorKind::kInvalidArgument, "--container is required (or give a scene file)");
  if (objects.empty()) return make_error(ErrorKind::kInvalidArgument, "at least one --object is required");
  Scene scene;
  scene.container = container;
  for (const std::string& arg : objects) {
    SceneObject o;
    const size_t colon = arg.rfind(':');
    if (colon != std::string::npos && colon > 1) {
      const std::string count = arg.substr(colon + 1);
      size_t used = 0;
      long n = 0;
      try {
        n = std::stol(count, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != count.size() || n < 1 || n > 1000000)
        return make_error(ErrorKind::kInvalidArgument,
                          "--object " + arg + ": count after ':' must be a whole number from 1 to 1000000");
      o.mesh = arg.substr(0, colon);
      o.count = int(n);
    } else {
      o.mesh = arg;
    }
    scene.objects.push_back(o);
  }
  return scene;
}

Result<Scene> read_scene(const std::string& path, engine::Params& params, double* time_limit,
                         const std::function<bool(const std::string&)>& given) {
  std::ifstream in(path);
  if (!in) return make_error(ErrorKind::kIo, path + ": cannot open scene file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    return scene_error(path, std::string("not valid JSON (") + e.what() + ")");
  }
  const fs::path base = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (base / p).string(); };
  try {
    Scene scene;
    if (!j.is_object() || !j.contains("container") || !j["container"].is_string())
      return scene_error(path, "needs \"container\": \"MESH\"");
    scene.container = resolve(j["container"].get<std::string>());
    if (!j.contains("objects") || !j["objects"].is_array() || j["objects"].empty())
      return scene_error(path, "needs \"objects\": [{\"mesh\": ..., \"count\": N}, ...]");
    for (const auto& o : j["objects"]) {
      if (!o.is_object() || !o.contains("mesh") || !o["mesh"].is_string())
        return scene_error(path, "every entry of \"objects\" needs \"mesh\"");
      SceneObject so{resolve(o["mesh"].get<std::string>())};
      // Checked as a JSON integer before any conversion: 1e30 cast to int is undefined, 1.5 would become 1.
      const nlohmann::json count = o.value("count", nlohmann::json(1));
      if (!count.is_number_integer() || count.get<std::int64_t>() < 1 || count.get<std::int64_t>() > 1000000)
        return scene_error(path, "\"count\" of " + so.mesh + " must be a whole number from 1 to 1000000");
      so.count = int(count.get<std::int64_t>());
      scene.objects.push_back(so);
    }
    if (j.contains("seed") && !given("--seed")) {
      // Non-negative JSON integers parse as unsigned; anything else (-1, 1.5, 1e30) would wrap or be undefined.
      if (!j["seed"].is_number_unsigned())
        return scene_error(path, "\"seed\" must be a whole number from 0 to 18446744073709551615");
      params.seed = j["seed"].get<std::uint64_t>();
    }
    if (j.contains("time_limit") && !given("--time-limit")) *time_limit = j["time_limit"].get<double>();
    if (j.contains("params")) {
      const auto& p = j["params"];
      if (!p.is_object()) return scene_error(path, "\"params\" must be an object");
      const std::vector<ParamField> fields = param_fields(params);
      for (auto it = p.begin(); it != p.end(); ++it) {
        const auto f = std::find_if(fields.begin(), fields.end(), [&](const ParamField& x) { return json_key(x) == it.key(); });
        if (f == fields.end()) return scene_error(path, "unknown parameter \"" + it.key() + "\" in \"params\"");
        if (given(std::string("--") + f->name)) continue;
        const double value = it.value().get<double>();
        if (!(value >= f->lo && value <= f->hi))
          return scene_error(path, "parameter \"" + it.key() + "\" = " + it.value().dump() + " is outside [" +
                                       std::to_string(f->lo) + ", " + std::to_string(f->hi) + "]");
        std::visit([&](auto* field) { *field = static_cast<std::decay_t<decltype(*field)>>(value); }, f->field);
      }
    }
    return scene;
  } catch (const nlohmann::json::exception& e) {
    return scene_error(path, std::string("wrong value type (") + e.what() + ")");
  }
}

}  // namespace ipack::apps
