#pragma once
// The key check shared by the JSON readers (engine/layout_io.cpp,
// apps/scene_file.cpp): a misspelt key ("seeed", "translaton") is refused,
// not silently ignored. Each reader words its own message from these.

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>

namespace ipack::engine {

/// The first key of a JSON object that is not one of `known`.
/// @param object a nlohmann::json object (a template so that this header does
///        not include nlohmann/json.hpp; its iterators must have key())
/// @param known the keys the reader accepts
/// @return that key, or nullopt when every key of `object` is known
template <class Json>
std::optional<std::string> unknown_key(const Json& object, std::initializer_list<const char*> known) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool found = false;
    for (const char* k : known) found |= it.key() == k;
    if (!found) return it.key();
  }
  return std::nullopt;
}

/// `known` listed for a message: `"mesh", "count"` with quote "\"",
/// `mesh, count` with quote "".
inline std::string key_list(std::initializer_list<const char*> known, std::string_view quote) {
  std::string list;
  for (const char* k : known) {
    if (!list.empty()) list += ", ";
    list.append(quote).append(k).append(quote);
  }
  return list;
}

}  // namespace ipack::engine
