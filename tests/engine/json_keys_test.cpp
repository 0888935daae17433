#include "engine/json_keys.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using ipack::engine::key_list;
using ipack::engine::unknown_key;
using nlohmann::json;

TEST_CASE("unknown_key names the first key not accepted, and only that", "[json_keys]") {
  CHECK_FALSE(unknown_key(json::object(), {"mesh", "count"}));
  CHECK_FALSE(unknown_key(json{{"count", 2}, {"mesh", "a.off"}}, {"mesh", "count"}));
  CHECK(unknown_key(json{{"mesh", "a.off"}, {"cuont", 2}}, {"mesh", "count"}) == "cuont");
  // An empty key is a key like any other: refused, not taken for "none".
  CHECK(unknown_key(json{{"", 1}}, {"mesh"}) == "");
}

TEST_CASE("key_list lists the accepted keys for a message, quoted or not", "[json_keys]") {
  CHECK(key_list({"mesh", "count"}, "\"") == "\"mesh\", \"count\"");
  CHECK(key_list({"mesh", "count"}, "") == "mesh, count");
  CHECK(key_list({"mesh"}, "") == "mesh");
}
