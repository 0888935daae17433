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

TEST_CASE("pack reports the pipeline: growth for a small scene, fill when asked", "[pipeline]") {
  const TempDir dir("pipeline_report");
  const std::string scene = "pack -c " + kScenes + "box.off --object " + kScenes + "cube.off:3 --threads 1 ";
  const auto grown = run_ipack(scene + "--iterations 2 -o " + dir.file("g"));
  INFO(grown.output);
  REQUIRE(grown.exit_code == 0);
  CHECK(has(grown.output, "pipeline: growth (scene: 3 objects in growth's selection, fill above 100)"));
  const auto g = nlohmann::json::parse(ipack::test::read_text(dir.file("g/report.json")));
  CHECK(g["pipeline"]["path"] == "growth");
  CHECK(g["pipeline"]["chosen_by"] == "scene");
  CHECK(g["pipeline"]["growth_selection"] == 3);
  CHECK(g["params"]["pipeline"] == 0);
  CHECK(g["selection"]["sparse_convex_scene"] == true);  // 3 cubes of 0.008 in a unit box: r = 0.4
  CHECK(g["selection"]["initial_coverage"] == 0.4);

  const auto filled = run_ipack(scene + "--pipeline 2 -o " + dir.file("f"));
  INFO(filled.output);
  REQUIRE(filled.exit_code == 0);
  CHECK(has(filled.output, "pipeline: fill (--pipeline; scene: 3 objects"));
  CHECK(has(filled.output, "deposition"));
  const auto f = nlohmann::json::parse(ipack::test::read_text(dir.file("f/report.json")));
  CHECK(f["pipeline"]["path"] == "fill");
  CHECK(f["pipeline"]["chosen_by"] == "--pipeline");
  CHECK(f["certified"] == true);
  CHECK(f["stages"][0]["stage"] == "deposition");
}
