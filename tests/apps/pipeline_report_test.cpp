// report.json and the progress name the pipeline pack ran (issue 12 §5):
// chosen from the scene by default, or asked for with --pipeline.

#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;
using ipack::test::has;

TEST_CASE("pack reports the pipeline: fill for solid shapes, growth for others or when asked", "[pipeline]") {
  const TempDir dir("pipeline_report");
  const std::string scene = "pack -c " + kScenes + "box.off --object " + kScenes + "cube.off:3 --threads 1 ";
  const auto filled = run_ipack(scene + "-o " + dir.file("f"));
  INFO(filled.output);
  REQUIRE(filled.exit_code == 0);
  CHECK(has(filled.output, "pipeline: fill (scene: 3 objects in growth's selection, fill above 100; least solidity 1.000"));
  CHECK(has(filled.output, "deposition"));
  const auto f = nlohmann::json::parse(ipack::test::read_text(dir.file("f/report.json")));
  CHECK(f["pipeline"]["path"] == "fill");
  CHECK(f["pipeline"]["chosen_by"] == "scene");
  CHECK(f["pipeline"]["least_solidity"] == 1.0);
  CHECK(f["certified"] == true);
  CHECK(f["stages"][0]["stage"] == "deposition");

  // A thin torus keeps less than half its convex hull: growth.
  REQUIRE(run_ipack("shapes torus --major 0.1 --minor 0.02 --out " + dir.file("torus.off")).exit_code == 0);
  const auto grown = run_ipack("pack -c " + kScenes + "box.off --object " + dir.file("torus.off") +
                               ":3 --threads 1 --iterations 2 -o " + dir.file("g"));
  INFO(grown.output);
  REQUIRE(grown.exit_code == 0);
  CHECK(has(grown.output, "pipeline: growth (scene: 3 objects in growth's selection"));
  const auto g = nlohmann::json::parse(ipack::test::read_text(dir.file("g/report.json")));
  CHECK(g["pipeline"]["path"] == "growth");
  CHECK(g["pipeline"]["chosen_by"] == "scene");
  CHECK(g["pipeline"]["growth_selection"] == 3);
  CHECK(g["pipeline"]["least_solidity"] < 0.55);
  CHECK(g["params"]["pipeline"] == 0);

  const auto asked = run_ipack(scene + "--pipeline 1 --iterations 2 -o " + dir.file("a"));
  INFO(asked.output);
  REQUIRE(asked.exit_code == 0);
  CHECK(has(asked.output, "pipeline: growth (--pipeline; scene: 3 objects"));
  const auto a = nlohmann::json::parse(ipack::test::read_text(dir.file("a/report.json")));
  CHECK(a["pipeline"]["path"] == "growth");
  CHECK(a["pipeline"]["chosen_by"] == "--pipeline");
  CHECK(a["selection"]["sparse_convex_scene"] == true);  // 3 cubes of 0.008 in a unit box: r = 0.4
  CHECK(a["selection"]["initial_coverage"] == 0.4);
}
