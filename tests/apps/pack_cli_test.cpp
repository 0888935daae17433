#include "geometry/mesh_io.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;

TEST_CASE("ipack pack writes a certified layout, meshes and a report", "[pack_cli]") {
  TempDir dir("pack_cli");
  const std::string out = dir.file("out");
  const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes +
                             "cube.off:12 --pipeline 1 --iterations 2 --regrow-rounds 1 --quiet --seed 3 --out " + out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  for (const char* name : {"layout.json", "packed.ply", "packed.3mf", "report.json", "grown.ply"})
    CHECK(std::filesystem::exists(out + "/" + name));
  const auto report = nlohmann::json::parse(ipack::test::read_text(out + "/report.json"));
  CHECK(report["certified"] == true);
  CHECK(report["counts"]["placed"].get<int>() > 0);
  CHECK(report["counts"]["placed"].get<int>() + report["counts"]["unplaced"].get<int>() == 12);
  // The layout stands on its own: the separate certifier agrees.
  const auto validate = run_ipack("validate " + out + "/layout.json");
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
  // What gets printed is what was certified: the 3MF certifies as written.
  const auto printed = run_ipack("validate " + out + "/packed.3mf --container " + kScenes + "box.off");
  INFO(printed.output);
  CHECK(printed.exit_code == 0);
  CHECK(report["clearance"].get<double>() > 0.0);
  // Every stage says what it cost and added; the finish ends with what was placed.
  const auto& stages = report["stages"];
  REQUIRE(stages.size() >= 8);
  for (const auto& stage : stages) {
    INFO(stage.dump());
    CHECK(stage["seconds"].get<double>() >= 0.0);
    if (stage["stage"] == "checkpoints") continue;
    CHECK(stage["full_size"].size() == 2);
    CHECK(stage["full_size_coverage"].size() == 2);
    CHECK(stage["coverage"].size() == 2);
    CHECK(stage["work"].get<long long>() >= 0);
  }
  const auto& finish = *std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s["stage"] == "finish"; });
  CHECK(finish["full_size"][1] == report["counts"]["placed"]);
  CHECK(finish["full_size_coverage"][1].get<double>() == Approx(report["coverage"].get<double>()));
}

TEST_CASE("ipack pack's report.json carries the feasibility screen's counts of every hole filling stage",
          "[pack_cli]") {
  // More cubes than fit: hole filling runs with unplaced candidates (and
  // without relaxation, which would take the budget).
  TempDir dir("pack_cli_screen");
  const std::string big = dir.file("big.off");
  REQUIRE(run_ipack("shapes box --size 0.6 0.6 0.6 --out " + big).exit_code == 0);
  const std::string out = dir.file("out");
  const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes + "cube.off:60 --object " + big +
                             ":2 --pipeline 1 --threads 1 --relax-attempts 0 --iterations 2 --work-limit 2000 --seed 1 --out " + out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(ipack::test::read_text(out + "/report.json"));
  const auto& screen = report["screen"];
  REQUIRE(screen.is_object());
  CHECK(screen["on"] == true);
  // Each hole filling stage prints its own counts; the report has their sum.
  int rejected = 0, checked = 0, saved = 0, made = 0, lines = 0;
  std::istringstream log(run.output);
  for (std::string line; std::getline(log, line);) {
    int r, c, s, m;
    if (std::sscanf(line.c_str(),
                    "hole filling: feasibility screen rejected %d of %d shape-hole pairs checked, saved %d trials, %d "
                    "trials made",
                    &r, &c, &s, &m) != 4)
      continue;
    rejected += r, checked += c, saved += s, made += m, ++lines;
  }
  REQUIRE(lines >= 1);
  CHECK(made > 0);
  CHECK(screen["pairs_rejected"].get<int>() == rejected);
  CHECK(screen["pairs_checked"].get<int>() == checked);
  CHECK(screen["trials_saved"].get<int>() == saved);
  CHECK(screen["trials_made"].get<int>() == made);
  CHECK(rejected <= checked);
}

TEST_CASE("ipack pack writes packed.3mf as a build: one object per shape, one item per placed object",
          "[pack_cli]") {
  TempDir dir("pack_cli_build");
  const std::string out = dir.file("out");
  const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes + "cube.off:10 --object " +
                             kScenes + "sphere.off:4 --iterations 2 --regrow-rounds 1 --quiet --seed 3 --unit in --stl "
                             "--out " + out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(ipack::test::read_text(out + "/report.json"));
  const int placed = report["counts"]["placed"].get<int>();
  REQUIRE(placed > 0);
  auto build = ipack::geometry::read_3mf_build(out + "/packed.3mf");
  REQUIRE(build.ok());
  CHECK(int(build->items.size()) == placed);
  CHECK(build->objects.size() <= 2);
  CHECK(build->unit == "inch");
  for (const std::string& name : build->names) CHECK((name == "cube" || name == "sphere"));
  auto stl = ipack::geometry::read_mesh(out + "/packed.stl");
  REQUIRE(stl.ok());
  std::size_t faces = 0;
  for (const auto& item : build->items) faces += build->objects[std::size_t(item.object)].faces.size();
  CHECK(stl->faces.size() == faces);
  const auto printed = run_ipack("validate " + out + "/packed.3mf --container " + kScenes + "box.off");
  INFO(printed.output);
  CHECK(printed.exit_code == 0);

  const auto bad_unit = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes +
                                  "cube.off:2 --unit furlong --quiet --out " + dir.file("bad"));
  CHECK(bad_unit.exit_code == 2);
  CHECK(bad_unit.output.find("furlong") != std::string::npos);
}

TEST_CASE("ipack pack MESH:COUNT:rot=none and a scene's \"rotation\": \"z\" are kept and checked", "[pack_cli]") {
  TempDir dir("pack_cli_rotation");
  const std::string out = dir.file("out");
  const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes + "cube.off:8:rot=none " +
                             "--iterations 2 --regrow-rounds 1 --quiet --seed 3 --clearance 0.01 --out " + out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto layout = nlohmann::json::parse(ipack::test::read_text(out + "/layout.json"));
  REQUIRE(!layout["items"].empty());
  for (const auto& item : layout["items"]) {
    CHECK(item["rotation_mode"] == "none");
    CHECK(item["rotation"] == nlohmann::json::parse("[[1,0,0],[0,1,0],[0,0,1]]"));
  }
  const auto checked = run_ipack("validate " + out + "/layout.json --check-rotation --clearance 0.01");
  INFO(checked.output);
  CHECK(checked.exit_code == 0);
  const auto too_close = run_ipack("validate " + out + "/layout.json --clearance 0.5");
  CHECK(too_close.exit_code == 1);

  const std::string scene = dir.write("z.json", "{\"container\": \"" + kScenes + "box.off\", \"objects\": [{\"mesh\": \"" +
                                                    kScenes + "cube.off\", \"count\": 6, \"rotation\": \"z\"}], "
                                                    "\"params\": {\"iterations\": 2, \"regrow_rounds\": 1}}");
  const auto z_run = run_ipack("pack " + scene + " --quiet --out " + dir.file("z"));
  INFO(z_run.output);
  REQUIRE(z_run.exit_code == 0);
  const auto z_layout = nlohmann::json::parse(ipack::test::read_text(dir.file("z") + "/layout.json"));
  for (const auto& item : z_layout["items"]) {
    CHECK(item["rotation_mode"] == "z");
    CHECK(item["rotation"][2] == nlohmann::json::parse("[0,0,1]"));
  }
  CHECK(run_ipack("validate " + dir.file("z") + "/layout.json --check-rotation").exit_code == 0);

  const auto bad_mode = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes +
                                  "cube.off:2:rot=xy --quiet --out " + dir.file("bad"));
  CHECK(bad_mode.exit_code == 2);
  CHECK(bad_mode.output.find("rot=") != std::string::npos);
  const std::string bad_scene = dir.write("bad.json", "{\"container\": \"box.off\", \"objects\": [{\"mesh\": "
                                                      "\"cube.off\", \"rotation\": \"sideways\"}]}");
  const auto bad_scene_run = run_ipack("pack " + bad_scene + " --quiet --out " + dir.file("bad2"));
  CHECK(bad_scene_run.exit_code == 2);
  CHECK(bad_scene_run.output.find("objects[0].rotation") != std::string::npos);
}

TEST_CASE("ipack pack rejects bad input with exit code 2 and names the problem", "[pack_cli]") {
  TempDir dir("pack_cli_bad");
  const std::string out = dir.file("out");
  SECTION("missing container") {
    const auto run = run_ipack("pack --container " + dir.file("nope.off") + " --object " + kScenes +
                               "cube.off --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("nope.off") != std::string::npos);
  }
  SECTION("object larger than the container") {
    const auto run = run_ipack("pack --container " + kScenes + "cube.off --object " + kScenes + "box.off --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("box.off") != std::string::npos);
  }
  SECTION("bad copy count") {
    const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes + "cube.off:zero --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("count") != std::string::npos);
  }
  SECTION("scene file with an unknown parameter") {
    const std::string scene = dir.write(
        "scene.json", "{\"container\": \"" + kScenes + "box.off\", \"objects\": [{\"mesh\": \"" + kScenes +
                          "cube.off\"}], \"params\": {\"itn_max\": 3}}");
    const auto run = run_ipack("pack " + scene + " --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("itn_max") != std::string::npos);
  }
  SECTION("defective mesh") {
    const std::string open_mesh = dir.write("open.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + open_mesh + " --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find("open.off") != std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(out + "/layout.json"));
}
