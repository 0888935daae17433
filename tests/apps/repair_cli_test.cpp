// ipack repair and pack --repair through the binary: exit codes, the report,
// the byte-for-byte copy of a clean mesh, and a layout of a repaired mesh that
// ipack validate certifies.

#include "geometry/mesh_check.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace fs = std::filesystem;
using ipack::test::CliRun;
using ipack::test::run_ipack;
using ipack::test::TempDir;

namespace {

/// A cube of `side` centred at the origin without its two top faces (z = side/2).
ipack::geometry::Mesh open_cube(double side) {
  ipack::geometry::Mesh cube = ipack::geometry::make_cube(side);
  std::vector<ipack::geometry::Face> kept;
  for (const ipack::geometry::Face& f : cube.faces) {
    bool top = true;
    for (int v : f) top = top && cube.vertices[size_t(v)][2] > 0.0;
    if (!top) kept.push_back(f);
  }
  cube.faces = kept;
  return cube;
}

}  // namespace

TEST_CASE("ipack repair closes a small hole, copies a clean mesh byte for byte, refuses a large hole", "[repair_cli]") {
  const TempDir dir("repair_cli");
  const std::string open = dir.file("open.off");
  REQUIRE(ipack::geometry::write_mesh(open, open_cube(1.0)));
  REQUIRE_FALSE(ipack::geometry::load_checked_mesh(open).ok());

  const CliRun run = run_ipack("repair " + open + " " + dir.file("fixed.off"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("closed 1 hole with 2 faces (16.7 % of the surface)"));
  CHECK_THAT(run.output, Catch::Contains("faces 10 -> 12 (10 kept, 0 removed, 2 added)"));
  CHECK_THAT(run.output, Catch::Contains("-> 1\n"));  // the volume after
  CHECK(run_ipack("info " + dir.file("fixed.off")).exit_code == 0);

  // Clean: the output file is the input file.
  const std::string clean = dir.file("torus.off");
  REQUIRE(ipack::geometry::write_mesh(clean, ipack::geometry::make_torus(1.0, 0.3)));
  const std::string clean_text = ipack::test::read_text(clean) + "# a comment only a byte copy keeps\n";
  dir.write("torus.off", clean_text);
  const CliRun same = run_ipack("repair " + clean + " " + dir.file("copy.off"));
  INFO(same.output);
  CHECK(same.exit_code == 0);
  CHECK_THAT(same.output, Catch::Contains("already clean"));
  CHECK_THAT(same.output, Catch::Contains("unchanged copy"));
  CHECK(ipack::test::read_text(dir.file("copy.off")) == clean_text);

  // Too large: a cube that lost two sides. Nothing is written.
  ipack::geometry::Mesh gone = open_cube(1.0);
  gone.faces.resize(gone.faces.size() - 2);
  const std::string half = dir.file("half.off");
  REQUIRE(ipack::geometry::write_mesh(half, gone));
  const CliRun refused = run_ipack("repair " + half + " " + dir.file("never.off"));
  CHECK(refused.exit_code == 2);
  CHECK_THAT(refused.output, Catch::Contains(half + ": cannot be repaired: closing its 1 hole"));
  CHECK_FALSE(fs::exists(dir.file("never.off")));

  CHECK(run_ipack("repair " + dir.file("missing.off") + " " + dir.file("x.off")).exit_code == 2);
  CHECK(run_ipack("repair " + open + " " + dir.file("x.off") + " --max-hole-area 2").exit_code == 2);
  CHECK(run_ipack("repair --help").exit_code == 0);
}

TEST_CASE("pack --repair packs the repaired mesh, writes it beside the layout, and validate certifies it",
          "[repair_cli]") {
  const TempDir dir("repair_pack");
  const std::string open = dir.file("open_cube.off");
  REQUIRE(ipack::geometry::write_mesh(open, open_cube(0.2)));
  const std::string box = dir.file("box.off");
  REQUIRE(ipack::geometry::write_mesh(box, ipack::geometry::make_box({0, 0, 0}, {1, 1, 1})));
  const std::string out = dir.file("out");
  const std::string args = "pack --container " + box + " --object " + open +
                           ":6 --iterations 2 --regrow-rounds 1 --seed 3 --out " + out;

  const CliRun without = run_ipack(args + " --quiet");
  CHECK(without.exit_code == 2);
  CHECK_THAT(without.output, Catch::Contains("open_cube.off: 4 open boundary edges"));

  const CliRun run = run_ipack(args + " --repair");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.output, Catch::Contains("repaired " + open + ": closed 1 hole"));
  const std::string repaired = out + "/open_cube.repaired.off";
  REQUIRE(fs::exists(repaired));
  CHECK(ipack::geometry::load_checked_mesh(repaired).ok());

  const auto layout = nlohmann::json::parse(ipack::test::read_text(out + "/layout.json"));
  REQUIRE(layout["items"].size() > 0);
  for (const auto& item : layout["items"]) CHECK(item["mesh"] == "open_cube.repaired.off");
  CHECK(layout["container"]["mesh"] == "../box.off");

  const CliRun validate = run_ipack("validate " + out + "/layout.json");
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
}
