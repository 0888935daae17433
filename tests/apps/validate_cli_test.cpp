#include "engine/layout_io.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using ipack::geometry::Vec3;
using ipack::test::read_text;

namespace {

ipack::test::CliRun run_validate(const std::string& args) { return ipack::test::run_ipack("validate " + args); }

}  // namespace

TEST_CASE("ipack validate: exit codes 0, 1, 2 and the JSON report", "[validate_cli]") {
  const ipack::test::TempDir tmp("validate_cli");
  const fs::path& dir = tmp.path;
  REQUIRE(ipack::geometry::write_mesh((dir / "box.off").string(), ipack::geometry::make_box(Vec3(0, 0, 0), Vec3(4, 3, 3))).ok());
  REQUIRE(ipack::geometry::write_mesh((dir / "cube.off").string(), ipack::geometry::make_cube(1.0)).ok());
  ipack::engine::Layout layout;
  layout.container_mesh = "box.off";
  layout.items.push_back({10, "cube.off", {}});
  layout.items.push_back({11, "cube.off", {}});
  layout.items[0].pose.translation = Vec3(1.25, 1.5, 1.5);
  layout.items[1].pose.translation = Vec3(2.75, 1.5, 1.5);  // 0.5 apart, 0.75 from the walls
  const fs::path good = dir / "good.json", report = dir / "report.json";
  REQUIRE(ipack::engine::write_layout(good.string(), layout).ok());

  const auto certified = run_validate(good.string() + " --json " + report.string());
  CHECK(certified.exit_code == 0);
  CHECK(certified.output.find("CERTIFIED") != std::string::npos);
  const auto j = nlohmann::json::parse(read_text(report));
  CHECK(j["certified"] == true);
  CHECK(j["items"] == 2);
  CHECK(j["coverage"].get<double>() == Approx(2.0 / 36.0));

  const auto too_close = run_validate(good.string() + " --clearance 0.6 --threads 1 --json " + report.string());
  CHECK(too_close.exit_code == 1);
  CHECK(too_close.output.find("NOT CERTIFIED") != std::string::npos);
  const auto k = nlohmann::json::parse(read_text(report));
  CHECK(k["certified"] == false);
  REQUIRE(k["violations"].size() == 1);
  CHECK(k["violations"][0]["kind"] == "clearance");
  CHECK(k["violations"][0]["id_a"] == 10);
  CHECK(k["violations"][0]["id_b"] == 11);

  layout.items[1].pose.translation = Vec3(2.0, 1.5, 1.5);
  const fs::path bad = dir / "bad.json";
  REQUIRE(ipack::engine::write_layout(bad.string(), layout).ok());
  const auto overlapping = run_validate(bad.string());
  CHECK(overlapping.exit_code == 1);
  CHECK(overlapping.output.find("surface-intersection") != std::string::npos);

  layout.items[1].mesh = "missing.off";
  const fs::path missing = dir / "missing.json";
  REQUIRE(ipack::engine::write_layout(missing.string(), layout).ok());
  const auto no_mesh = run_validate(missing.string());
  CHECK(no_mesh.exit_code == 2);
  CHECK(no_mesh.output.find("missing.off") != std::string::npos);

  std::ofstream(dir / "garbage.json") << "{\"format\": \"ipack.layout/1\"";
  CHECK(run_validate((dir / "garbage.json").string()).exit_code == 2);
  CHECK(run_validate((dir / "nope.json").string()).exit_code == 2);
  CHECK(run_validate("").exit_code == 2);
  const auto help = run_validate("--help");
  CHECK(help.exit_code == 0);
  CHECK(help.output.find("example") != std::string::npos);
}

TEST_CASE("ipack validate FILE.3mf --container: a build certified as written", "[validate_cli]") {
  const ipack::test::TempDir tmp("validate_cli_3mf");
  const fs::path& dir = tmp.path;
  const std::string box = (dir / "box.off").string();
  REQUIRE(ipack::geometry::write_mesh(box, ipack::geometry::make_box(Vec3(0, 0, 0), Vec3(4, 3, 3))).ok());
  auto cube_at = [](const Vec3& t) {
    ipack::geometry::Mesh m = ipack::geometry::make_cube(1.0);
    for (Vec3& v : m.vertices) v += t;
    return m;
  };
  const std::string good = (dir / "good.3mf").string(), bad = (dir / "bad.3mf").string();
  REQUIRE(ipack::geometry::write_3mf(good, {cube_at(Vec3(1.25, 1.5, 1.5)), cube_at(Vec3(2.75, 1.5, 1.5))}).ok());
  REQUIRE(ipack::geometry::write_3mf(bad, {cube_at(Vec3(1.25, 1.5, 1.5)), cube_at(Vec3(2.0, 1.5, 1.5))}).ok());
  const std::string report = (dir / "report.json").string();

  const auto certified = run_validate(good + " --container " + box + " --json " + report);
  INFO(certified.output);
  CHECK(certified.exit_code == 0);
  CHECK(certified.output.find("build:") != std::string::npos);
  CHECK(certified.output.find("CERTIFIED") != std::string::npos);
  const auto j = nlohmann::json::parse(read_text(report));
  CHECK(j["build"] == good);
  CHECK(j["container"] == box);
  CHECK(j["items"] == 2);

  const auto fused = run_validate(bad + " --container " + box + " --json " + report);
  CHECK(fused.exit_code == 1);
  CHECK(fused.output.find("surface-intersection") != std::string::npos);
  CHECK(fused.output.find("item 0 (object 0) - item 1 (object 1)") != std::string::npos);
  const auto k = nlohmann::json::parse(read_text(report));
  REQUIRE(k["violations"].size() == 1);
  CHECK(k["violations"][0]["object_b"] == 1);

  const auto no_container = run_validate(good);
  CHECK(no_container.exit_code == 2);
  CHECK(no_container.output.find("--container") != std::string::npos);
  ipack::engine::Layout layout;
  layout.container_mesh = "box.off";
  const std::string layout_path = (dir / "layout.json").string();
  REQUIRE(ipack::engine::write_layout(layout_path, layout).ok());
  CHECK(run_validate(layout_path + " --container " + box).exit_code == 2);
  const auto help = run_validate("--help");
  CHECK(help.output.find("3MF") != std::string::npos);
}

TEST_CASE("ipack pack's packed.3mf can be validated as written", "[validate_cli]") {
  const ipack::test::TempDir tmp("validate_cli_packed");
  const std::string& scenes = ipack::test::kScenes;
  const std::string out = tmp.file("out");
  const auto pack = ipack::test::run_ipack("pack --container " + scenes + "box.off --object " + scenes +
                                           "cube.off:6 --iterations 2 --regrow-rounds 1 --quiet --seed 3 --out " + out);
  INFO(pack.output);
  REQUIRE(pack.exit_code == 0);
  const auto build = run_validate(out + "/packed.3mf --container " + scenes + "box.off");
  INFO(build.output);
  // pack keeps a clearance that survives the file's rounding: certified as written.
  CHECK(build.exit_code == 0);
  const auto report = nlohmann::json::parse(read_text(out + "/report.json"));
  const int placed = report["counts"]["placed"].get<int>();
  CHECK(build.output.find("items:           " + std::to_string(placed) + "\n") != std::string::npos);
}
