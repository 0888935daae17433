#include "engine/layout_io.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace fs = std::filesystem;
using ipack::geometry::Vec3;

namespace {

int run(const std::string& args, const fs::path& out) {
  const std::string cmd = std::string(IPACK_BINARY) + " validate " + args + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("ipack validate: exit codes 0, 1, 2 and the JSON report", "[validate_cli]") {
  const fs::path dir = fs::temp_directory_path() / ("ipack_validate_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  REQUIRE(ipack::geometry::write_mesh((dir / "box.off").string(), ipack::geometry::make_box(Vec3(0, 0, 0), Vec3(4, 3, 3))).ok());
  REQUIRE(ipack::geometry::write_mesh((dir / "cube.off").string(), ipack::geometry::make_cube(1.0)).ok());
  ipack::engine::Layout layout;
  layout.container_mesh = "box.off";
  layout.items.push_back({10, "cube.off", {}});
  layout.items.push_back({11, "cube.off", {}});
  layout.items[0].pose.translation = Vec3(1.25, 1.5, 1.5);
  layout.items[1].pose.translation = Vec3(2.75, 1.5, 1.5);  // 0.5 apart, 0.75 from the walls
  const fs::path good = dir / "good.json", out = dir / "out.txt", report = dir / "report.json";
  REQUIRE(ipack::engine::write_layout(good.string(), layout).ok());

  CHECK(run(good.string() + " --json " + report.string(), out) == 0);
  CHECK(slurp(out).find("CERTIFIED") != std::string::npos);
  const auto j = nlohmann::json::parse(slurp(report));
  CHECK(j["certified"] == true);
  CHECK(j["items"] == 2);
  CHECK(j["coverage"].get<double>() == Approx(2.0 / 36.0));

  CHECK(run(good.string() + " --clearance 0.6 --threads 1 --json " + report.string(), out) == 1);
  CHECK(slurp(out).find("NOT CERTIFIED") != std::string::npos);
  const auto k = nlohmann::json::parse(slurp(report));
  CHECK(k["certified"] == false);
  REQUIRE(k["violations"].size() == 1);
  CHECK(k["violations"][0]["kind"] == "clearance");
  CHECK(k["violations"][0]["id_a"] == 10);
  CHECK(k["violations"][0]["id_b"] == 11);

  layout.items[1].pose.translation = Vec3(2.0, 1.5, 1.5);
  const fs::path bad = dir / "bad.json";
  REQUIRE(ipack::engine::write_layout(bad.string(), layout).ok());
  CHECK(run(bad.string(), out) == 1);
  CHECK(slurp(out).find("surface-intersection") != std::string::npos);

  layout.items[1].mesh = "missing.off";
  const fs::path missing = dir / "missing.json";
  REQUIRE(ipack::engine::write_layout(missing.string(), layout).ok());
  CHECK(run(missing.string(), out) == 2);
  CHECK(slurp(out).find("missing.off") != std::string::npos);

  std::ofstream(dir / "garbage.json") << "{\"format\": \"ipack.layout/1\"";
  CHECK(run((dir / "garbage.json").string(), out) == 2);
  CHECK(run((dir / "nope.json").string(), out) == 2);
  CHECK(run("", out) == 2);
  CHECK(run("--help", out) == 0);
  CHECK(slurp(out).find("example") != std::string::npos);
  fs::remove_all(dir);
}
