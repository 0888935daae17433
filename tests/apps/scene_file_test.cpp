// Scene-file values that fuzz_scene showed reaching undefined behaviour
// (a double outside int / uint64 range converted by nlohmann::json::get) or
// being silently changed (1.5 copies taken as 1, seed -1 wrapped to 2^64 - 1):
// `pack` must refuse each with exit 2, naming the key, before reading meshes.

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <filesystem>

using ipack::test::run_ipack;
using ipack::test::TempDir;
namespace fs = std::filesystem;

TEST_CASE("scene counts and seeds must be whole numbers in range", "[scene_file][fuzz]") {
  const TempDir dir("scene_values");
  // The scene names meshes that do not exist: an accepted value would fail later, at the container, instead.
  const fs::path regressions = fs::path(IPACK_SOURCE_DIR) / "tests/fuzz/regressions/scene";
  const std::pair<const char*, const char*> cases[] = {{"count_1e30.json", "count"},
                                                       {"count_fraction.json", "count"},
                                                       {"count_2e9.json", "count"},
                                                       {"seed_1e30.json", "seed"},
                                                       {"seed_negative.json", "seed"}};
  for (const auto& [file, key] : cases) {
    const std::string scene = dir.write(file, ipack::test::read_text(regressions / file));
    const auto run = run_ipack("pack " + scene + " --out " + dir.file("out"));
    INFO(file << ": " << run.output);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find(file) != std::string::npos);
    CHECK(run.output.find(key) != std::string::npos);
    CHECK(run.output.find("whole number") != std::string::npos);
  }
}
