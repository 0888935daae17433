#include "apps/scene_file.h"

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
      SceneObject so{resolve(o["mesh"].get<std::string>()), o.value("count", 1)};
      if (so.count < 1) return scene_error(path, "\"count\" of " + so.mesh + " must be at least 1");
      scene.objects.push_back(so);
    }
    if (j.contains("seed") && !given("--seed")) params.seed = j["seed"].get<std::uint64_t>();
    if (j.contains("time_limit") && !given("--time-limit")) *time_limit = j["time_limit"].get<double>();
    if (j.contains("params")) {
      const auto& p = j["params"];
      if (!p.is_object()) return scene_error(path, "\"params\" must be an object");
      auto set = [&](const char* key, auto& field) {
        const std::string flag = "--" + std::string(key);
        std::string json_key = key;
        for (char& c : json_key) c = c == '-' ? '_' : c;
        if (p.contains(json_key) && !given(flag)) field = p[json_key].get<std::decay_t<decltype(field)>>();
      };
      set("initial-coverage", params.placement.initial_coverage);
      set("initial-scale", params.placement.initial_scale);
      set("samples-per-object", params.placement.samples_per_object);
      set("lloyd-rounds", params.placement.lloyd_rounds);
      set("initial-rotation", params.placement.initial_rotation);
      set("barrier-step", params.growth.barrier_step);
      set("iterations", params.growth.iterations_per_barrier);
      set("final-iterations", params.growth.final_iterations);
      set("max-rotation", params.growth.max_rotation);
      set("sample-spacing", params.growth.sample_spacing);
      set("contact-life", params.growth.contact_life);
      set("regrow-rounds", params.growth.regrow_rounds);
      set("regrow-shrink", params.growth.regrow_shrink);
      set("lod-alpha", params.lod.alpha);
      set("lod-beta", params.lod.beta);
      for (auto it = p.begin(); it != p.end(); ++it) {
        static const char* known[] = {"initial_coverage", "initial_scale", "samples_per_object", "lloyd_rounds",
                                      "initial_rotation", "barrier_step", "iterations", "final_iterations", "max_rotation", "sample_spacing", "contact_life", "regrow_rounds", "regrow_shrink",
                                      "lod_alpha", "lod_beta"};
        if (std::find(std::begin(known), std::end(known), it.key()) == std::end(known))
          return scene_error(path, "unknown parameter \"" + it.key() + "\" in \"params\"");
      }
    }
    return scene;
  } catch (const nlohmann::json::exception& e) {
    return scene_error(path, std::string("wrong value type (") + e.what() + ")");
  }
}

}  // namespace ipack::apps
