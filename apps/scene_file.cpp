#include "apps/scene_file.h"

#include "apps/param_table.h"
#include "engine/json_keys.h"
#include "geometry/file_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>

namespace ipack::apps {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kMaxCount = 1000000;  // as for MESH:COUNT on the command line

// Reading stops at the first defect; the key path ("objects[2].count") and
// the defect go into the message.
struct SceneError {
  ErrorKind kind;
  std::string key;
  std::string what;
};

// A misspelt key ("seeed") is refused, not silently ignored. `where` is
// "top-level" or "in objects[2]".
void only_keys(const json& obj, std::initializer_list<const char*> keys, const std::string& where) {
  const std::optional<std::string> key = engine::unknown_key(obj, keys);
  if (!key) return;
  const bool top = where == "top-level";
  throw SceneError{ErrorKind::kParse,
                   "unknown " + (top ? where + " key \"" + *key + "\"" : "key \"" + *key + "\" " + where),
                   "(expected " + engine::key_list(keys, "\"") + ")"};
}

std::string shown(const json& value) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  return text.size() > 40 ? text.substr(0, 40) + "..." : text;
}

// A JSON number within `range`; "3" (a string) or 1.5 for a count are refused, naming the key.
double number_in(const json& value, const ValueRange& range, const std::string& key) {
  if (!value.is_number()) throw SceneError{ErrorKind::kParse, key, "must be " + range.text() + ", not " + shown(value)};
  const double v = value.get<double>();
  if (!range.contains(v))
    throw SceneError{ErrorKind::kInvalidArgument, key, "must be " + range.text() + ", not " + shown(value)};
  return v;
}

std::string string_value(const json& value, const std::string& key) {
  if (!value.is_string())
    throw SceneError{ErrorKind::kParse, key, "must be a string (a mesh path), not " + shown(value)};
  return value.get<std::string>();
}

std::uint64_t seed_value(const json& value) {
  if (!value.is_number_unsigned() && !(value.is_number_integer() && value.get<std::int64_t>() >= 0))
    throw SceneError{ErrorKind::kInvalidArgument, "\"seed\"",
                     "must be a whole number from 0 to 18446744073709551615, not " + shown(value)};
  return value.get<std::uint64_t>();
}

// A finite number > 0: the footprint's sides, the height bound.
double positive_number(const json& value, const std::string& key) {
  const double v = number_in(value, {0.0, std::numeric_limits<double>::infinity(), false}, key);
  if (!(v > 0.0)) throw SceneError{ErrorKind::kInvalidArgument, key, "must be a number > 0, not " + shown(value)};
  return v;
}

// "footprint": [W, D], both > 0.
std::vector<double> footprint_value(const json& value) {
  if (!value.is_array() || value.size() != 2)
    throw SceneError{ErrorKind::kParse, "\"footprint\"", "must be [W, D] (two numbers), not " + shown(value)};
  return {positive_number(value[0], "\"footprint\"[0]"), positive_number(value[1], "\"footprint\"[1]")};
}

SceneObject object_entry(const json& o, std::size_t index,
                         const std::function<std::string(const std::string&)>& resolve) {
  const std::string where = "objects[" + std::to_string(index) + "]";
  if (!o.is_object()) throw SceneError{ErrorKind::kParse, where, "must be an object {\"mesh\": ..., \"count\": N}"};
  only_keys(o, {"mesh", "count", "rotation"}, "in " + where);
  if (!o.contains("mesh")) throw SceneError{ErrorKind::kParse, where, "needs \"mesh\""};
  SceneObject so;
  so.mesh = resolve(string_value(o["mesh"], where + ".mesh"));
  if (o.contains("count")) so.count = int(number_in(o["count"], {1, kMaxCount, true}, where + ".count"));
  if (o.contains("rotation")) {
    const json& r = o["rotation"];
    const std::optional<engine::RotationMode> mode =
        r.is_string() ? engine::rotation_mode_of(r.get<std::string>()) : std::nullopt;
    if (!mode)
      throw SceneError{ErrorKind::kInvalidArgument, where + ".rotation",
                       "must be \"free\", \"z\" or \"none\", not " + shown(r)};
    so.rotation = *mode;
  }
  return so;
}

void apply_params(const json& p, engine::Params& params, const std::function<bool(const std::string&)>& given) {
  if (!p.is_object()) throw SceneError{ErrorKind::kParse, "\"params\"", "must be an object"};
  const std::vector<ParamField> fields = param_fields(params);
  for (auto it = p.begin(); it != p.end(); ++it) {
    const auto f =
        std::find_if(fields.begin(), fields.end(), [&](const ParamField& x) { return json_key(x) == it.key(); });
    if (f == fields.end())
      throw SceneError{ErrorKind::kParse, "parameter \"" + it.key() + "\" in \"params\"", "is unknown"};
    const double value = number_in(it.value(), value_range(*f), "parameter \"" + it.key() + "\"");
    if (given(std::string("--") + f->name)) continue;
    std::visit([&](auto* field) { *field = static_cast<std::decay_t<decltype(*field)>>(value); }, f->field);
  }
}

Scene parse_scene(const json& j, const fs::path& base, engine::Params& params, double* time_limit,
                  long long* work_limit, const std::function<bool(const std::string&)>& given) {
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (base / p).string(); };
  if (!j.is_object())
    throw SceneError{ErrorKind::kParse, "(root)", "must be an object {\"container\": ..., \"objects\": [...]}"};
  only_keys(j,
            {"container", "objects", "seed", "time_limit", "work_limit", "params", "footprint", "max_height", "layout"},
            "top-level");
  Scene scene;
  if (j.contains("layout")) {  // ipack fill
    scene.layout = resolve(string_value(j["layout"], "\"layout\""));
    if (j.contains("container") || j.contains("footprint"))
      throw SceneError{ErrorKind::kInvalidArgument, "\"layout\"",
                       "cannot be given with \"container\" or \"footprint\" (the layout names its container)"};
  } else if (j.contains("footprint")) {
    scene.footprint = footprint_value(j["footprint"]);
    if (j.contains("container"))
      throw SceneError{ErrorKind::kInvalidArgument, "\"container\"",
                       "cannot be given with \"footprint\" (the footprint's box is the container)"};
  } else if (!j.contains("container")) {
    throw SceneError{ErrorKind::kParse, "\"container\"",
                     "is missing (\"container\": \"MESH\", or \"footprint\": [W, D] for strip packing)"};
  } else {
    scene.container = resolve(string_value(j["container"], "\"container\""));
  }
  if (j.contains("max_height")) {
    if (!j.contains("footprint"))
      throw SceneError{ErrorKind::kInvalidArgument, "\"max_height\"", "needs \"footprint\" (strip packing)"};
    scene.max_height = positive_number(j["max_height"], "\"max_height\"");
  }
  if (!j.contains("objects") || !j["objects"].is_array() || j["objects"].empty())
    throw SceneError{ErrorKind::kParse, "\"objects\"",
                     "must be a non-empty array [{\"mesh\": ..., \"count\": N}, ...]"};
  for (std::size_t i = 0; i < j["objects"].size(); ++i)
    scene.objects.push_back(object_entry(j["objects"][i], i, resolve));
  // Values are checked even when a flag overrides them: a bad file is bad either way.
  if (j.contains("seed")) {
    const std::uint64_t seed = seed_value(j["seed"]);
    if (!given("--seed")) params.seed = seed;
  }
  if (j.contains("time_limit")) {
    const double limit =
        number_in(j["time_limit"], {0.0, std::numeric_limits<double>::infinity(), false}, "\"time_limit\"");
    if (!given("--time-limit")) *time_limit = limit;
  }
  if (j.contains("work_limit")) {  // whole units, as --work-limit
    const double limit = number_in(j["work_limit"], {0.0, 9.0e15, true}, "\"work_limit\"");
    if (!given("--work-limit")) *work_limit = static_cast<long long>(limit);
  }
  if (j.contains("params")) apply_params(j["params"], params, given);
  return scene;
}

}  // namespace

Result<Scene> scene_from_arguments(const std::string& container, const std::vector<std::string>& objects,
                                   bool strip) {
  if (container.empty() && !strip)
    return make_error(ErrorKind::kInvalidArgument, "--container is required (or give a scene file)");
  if (!container.empty() && strip)
    return make_error(ErrorKind::kInvalidArgument,
                      "--container cannot be given with --minimize-height (the --footprint box is the container)");
  if (objects.empty()) return make_error(ErrorKind::kInvalidArgument, "at least one --object is required");
  Scene scene;
  scene.container = container;
  for (const std::string& given : objects) {
    SceneObject o;
    std::string arg = given;
    // A trailing ":rot=MODE" first, then ":COUNT".
    if (const size_t rot = arg.rfind(":rot="); rot != std::string::npos && rot > 1) {
      const std::optional<engine::RotationMode> mode = engine::rotation_mode_of(arg.substr(rot + 5));
      if (!mode)
        return make_error(ErrorKind::kInvalidArgument,
                          "--object " + given + ": rotation after ':rot=' must be free, z or none");
      o.rotation = *mode;
      arg.erase(rot);
    }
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
                          "--object " + given + ": count after ':' must be a whole number from 1 to 1000000");
      o.mesh = arg.substr(0, colon);
      o.count = int(n);
    } else {
      o.mesh = arg;
    }
    scene.objects.push_back(o);
  }
  return scene;
}

Result<Scene> read_scene(const std::string& path, engine::Params& params, double* time_limit, long long* work_limit,
                         const std::function<bool(const std::string&)>& given) {
  Result<std::string> text = geometry::read_input_file(path, geometry::kMaxJsonFileBytes, "scene file");
  if (!text) return text.error();
  json j;
  try {
    j = json::parse(*text);
  } catch (const json::exception& e) {
    return make_error(ErrorKind::kParse, path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  try {
    return parse_scene(j, fs::path(path).parent_path(), params, time_limit, work_limit, given);
  } catch (const SceneError& e) {
    return make_error(e.kind, path + ": " + e.key + " " + e.what);
  } catch (const json::exception& e) {
    return make_error(ErrorKind::kParse, path + ": " + std::string(e.what()));
  }
}

}  // namespace ipack::apps
