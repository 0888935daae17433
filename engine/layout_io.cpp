#include "engine/layout_io.h"

#include "engine/json_keys.h"
#include "geometry/file_io.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <optional>

namespace ipack::engine {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Reading stops at the first defect; the field path makes the message point
// at it ("items[3].rotation[1][2]").
struct FieldError {
  ErrorKind kind;
  std::string field;
  std::string what;
};

const json& require(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object()) throw FieldError{ErrorKind::kParse, where, "is not an object"};
  auto it = obj.find(key);
  if (it == obj.end()) throw FieldError{ErrorKind::kParse, where.empty() ? key : where + "." + key, "is missing"};
  return *it;
}

// A misspelt key is refused, not ignored: "translaton" would otherwise be
// reported as a missing "translation", "seeed" not at all.
void only_keys(const json& obj, std::initializer_list<const char*> keys, const std::string& where) {
  const std::optional<std::string> key = unknown_key(obj, keys);
  if (!key) return;
  throw FieldError{ErrorKind::kParse, where.empty() ? *key : where + "." + *key,
                   "is not a known key (expected " + key_list(keys, "") + ")"};
}

double number(const json& j, const std::string& field) {
  if (!j.is_number()) throw FieldError{ErrorKind::kParse, field, "is not a number"};
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw FieldError{ErrorKind::kNonFinite, field, "is not finite"};
  return v;
}

std::string string(const json& j, const std::string& field) {
  if (!j.is_string()) throw FieldError{ErrorKind::kParse, field, "is not a string"};
  return j.get<std::string>();
}

double non_negative(const json& j, const std::string& field) {
  const double v = number(j, field);
  if (v < 0.0) throw FieldError{ErrorKind::kParse, field, "is negative"};
  return v;
}

// An integer within [lo, hi]; JSON's unsigned integers above INT64_MAX are
// out of range rather than wrapped.
std::int64_t integer(const json& j, const std::string& field, std::int64_t lo, std::int64_t hi) {
  if (!j.is_number_integer()) throw FieldError{ErrorKind::kParse, field, "is not an integer"};
  const bool too_large = j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t(hi);
  if (too_large || j.get<std::int64_t>() < lo || j.get<std::int64_t>() > hi)
    throw FieldError{ErrorKind::kParse, field,
                     "is out of range (" + std::to_string(lo) + " to " + std::to_string(hi) + ")"};
  return j.get<std::int64_t>();
}

geometry::Mat3 rotation(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) throw FieldError{ErrorKind::kParse, field, "is not a 3x3 array"};
  geometry::Mat3 r;
  for (int i = 0; i < 3; ++i) {
    const json& row = j[i];
    const std::string rf = field + "[" + std::to_string(i) + "]";
    if (!row.is_array() || row.size() != 3) throw FieldError{ErrorKind::kParse, rf, "is not an array of 3 numbers"};
    for (int k = 0; k < 3; ++k) r(i, k) = number(row[k], rf + "[" + std::to_string(k) + "]");
  }
  return r;
}

geometry::Vec3 vec3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) throw FieldError{ErrorKind::kParse, field, "is not an array of 3 numbers"};
  geometry::Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = number(j[k], field + "[" + std::to_string(k) + "]");
  return v;
}

Layout parse_layout(const json& root) {
  if (!root.is_object()) throw FieldError{ErrorKind::kParse, "(root)", "is not an object"};
  only_keys(root, {"format", "container", "items", "unplaced", "stats"}, "");
  const std::string format = string(require(root, "format", ""), "format");
  if (format != kLayoutFormat)
    throw FieldError{ErrorKind::kUnsupportedFormat, "format",
                     "is \"" + format + "\", expected \"" + std::string(kLayoutFormat) + "\""};
  Layout layout;
  const json& container = require(root, "container", "");
  if (container.is_object()) only_keys(container, {"mesh"}, "container");
  layout.container_mesh = string(require(container, "mesh", "container"), "container.mesh");
  const json& items = require(root, "items", "");
  if (!items.is_array()) throw FieldError{ErrorKind::kParse, "items", "is not an array"};
  layout.items.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string f = "items[" + std::to_string(i) + "]";
    const json& it = items[i];
    if (it.is_object()) only_keys(it, {"id", "mesh", "rotation", "translation", "rotation_mode"}, f);
    LayoutItem item;
    item.id = int(integer(require(it, "id", f), f + ".id", INT32_MIN, INT32_MAX));
    item.mesh = string(require(it, "mesh", f), f + ".mesh");
    item.pose.rotation = rotation(require(it, "rotation", f), f + ".rotation");
    item.pose.translation = vec3(require(it, "translation", f), f + ".translation");
    if (auto mode = it.find("rotation_mode"); mode != it.end()) {
      const std::optional<RotationMode> m = mode->is_string() ? rotation_mode_of(mode->get<std::string>()) : std::nullopt;
      if (!m) throw FieldError{ErrorKind::kParse, f + ".rotation_mode", "is not \"free\", \"z\" or \"none\""};
      item.rotation_mode = *m;
    }
    layout.items.push_back(std::move(item));
  }
  if (auto u = root.find("unplaced"); u != root.end()) {
    if (!u->is_array()) throw FieldError{ErrorKind::kParse, "unplaced", "is not an array"};
    for (std::size_t i = 0; i < u->size(); ++i) {
      const std::string f = "unplaced[" + std::to_string(i) + "]";
      const json& entry = (*u)[i];
      if (entry.is_object()) only_keys(entry, {"mesh", "count"}, f);
      UnplacedEntry e;
      e.mesh = string(require(entry, "mesh", f), f + ".mesh");
      e.count = int(integer(require(entry, "count", f), f + ".count", 0, INT32_MAX));
      layout.unplaced.push_back(std::move(e));
    }
  }
  if (auto s = root.find("stats"); s != root.end()) {
    if (!s->is_object()) throw FieldError{ErrorKind::kParse, "stats", "is not an object"};
    only_keys(*s, {"coverage", "container_volume", "packed_volume", "seconds", "seed"}, "stats");
    auto opt = [&](const char* key, double& out) {
      if (auto v = s->find(key); v != s->end()) out = non_negative(*v, std::string("stats.") + key);
    };
    opt("coverage", layout.stats.coverage);
    opt("container_volume", layout.stats.container_volume);
    opt("packed_volume", layout.stats.packed_volume);
    opt("seconds", layout.stats.seconds);
    if (auto v = s->find("seed"); v != s->end()) {
      if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<std::int64_t>() >= 0))
        throw FieldError{ErrorKind::kParse, "stats.seed", "is not a non-negative integer"};
      layout.stats.seed = v->get<std::uint64_t>();
    }
  }
  return layout;
}

// %.17g: enough digits for every double to read back bit-identically.
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Replacing invalid UTF-8 keeps a strange path from making the writer throw.
std::string quoted(const std::string& s) { return json(s).dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

Result<Layout> read_layout(const std::string& path) {
  Result<std::string> text = geometry::read_input_file(path, geometry::kMaxJsonFileBytes, "layout file");
  if (!text) return text.error();
  json root;
  try {
    root = json::parse(*text);
  } catch (const json::parse_error& e) {
    return make_error(ErrorKind::kParse, path + ": not valid JSON (" + std::string(e.what()) + ")");
  } catch (const json::out_of_range& e) {
    // The JSON parser rejects 1e999 itself, before any field is known.
    return make_error(ErrorKind::kNonFinite, path + ": number out of double range (" + std::string(e.what()) + ")");
  } catch (const json::exception& e) {
    return make_error(ErrorKind::kParse, path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  try {
    return parse_layout(root);
  } catch (const FieldError& e) {
    return make_error(e.kind, path + ": field " + e.field + " " + e.what);
  } catch (const json::exception& e) {
    return make_error(ErrorKind::kParse, path + ": " + std::string(e.what()));
  }
}

Status write_layout(const std::string& path, const Layout& layout) {
  auto finite = [](const geometry::RigidTransform& p) {
    return p.rotation.allFinite() && p.translation.allFinite();
  };
  std::string out;
  out += "{\n  \"format\": " + quoted(kLayoutFormat) + ",\n";
  out += "  \"container\": {\"mesh\": " + quoted(layout.container_mesh) + "},\n";
  out += "  \"items\": [";
  for (std::size_t i = 0; i < layout.items.size(); ++i) {
    const LayoutItem& it = layout.items[i];
    // JSON has no NaN: refusing here keeps every written file readable.
    if (!finite(it.pose))
      return make_error(ErrorKind::kNonFinite,
                        path + ": items[" + std::to_string(i) + "] has a non-finite rotation or translation");
    const geometry::Mat3& r = it.pose.rotation;
    const geometry::Vec3& t = it.pose.translation;
    out += i ? ",\n    " : "\n    ";
    out += "{\"id\": " + std::to_string(it.id) + ", \"mesh\": " + quoted(it.mesh) + ",\n     \"rotation\": [";
    for (int row = 0; row < 3; ++row)
      out += std::string(row ? ", " : "") + "[" + num(r(row, 0)) + ", " + num(r(row, 1)) + ", " + num(r(row, 2)) + "]";
    out += "],\n     \"translation\": [" + num(t.x()) + ", " + num(t.y()) + ", " + num(t.z()) + "]";
    if (it.rotation_mode != RotationMode::kFree)
      out += ", \"rotation_mode\": " + quoted(rotation_mode_name(it.rotation_mode));
    out += "}";
  }
  out += layout.items.empty() ? "],\n" : "\n  ],\n";
  out += "  \"unplaced\": [";
  for (std::size_t i = 0; i < layout.unplaced.size(); ++i)
    out += std::string(i ? ", " : "") + "{\"mesh\": " + quoted(layout.unplaced[i].mesh) +
           ", \"count\": " + std::to_string(layout.unplaced[i].count) + "}";
  out += "],\n";
  const LayoutStats& s = layout.stats;
  for (double v : {s.coverage, s.container_volume, s.packed_volume, s.seconds})
    if (!std::isfinite(v)) return make_error(ErrorKind::kNonFinite, path + ": stats has a non-finite value");
  out += "  \"stats\": {\"coverage\": " + num(s.coverage) + ", \"container_volume\": " + num(s.container_volume) +
         ", \"packed_volume\": " + num(s.packed_volume) + ", \"seconds\": " + num(s.seconds) +
         ", \"seed\": " + std::to_string(s.seed) + "}\n}\n";
  return write_file_atomically(path, out);
}

std::string resolve_relative(const std::string& layout_path, const std::string& relative) {
  const fs::path rel(relative);
  if (rel.is_absolute()) return relative;
  const fs::path dir = fs::path(layout_path).parent_path();
  if (dir.empty()) return relative;
  return (dir / rel).lexically_normal().string();
}

Status write_file_atomically(const std::string& path, const std::string& text) {
  return geometry::write_file_atomically(path, text);
}

}  // namespace ipack::engine
