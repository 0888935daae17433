// ipack pack --minimize-height: every object placed in the footprint,
// certified, the reported height that of the layout as written, and the
// outcomes of a height bound that cannot hold the objects and of bad
// arguments.

#include "engine/layout_io.h"
#include "geometry/mesh_io.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>
#include <string>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;

namespace {

// 6 cubes of side 0.2 and 3 tetrahedra in a 0.5 x 0.5 footprint; a small
// work limit keeps the run to a few seconds.
const std::string kStripObjects = "--object " + kScenes + "cube.off:6 --object " + kScenes + "tetrahedron.off:3";
const std::string kStripRun = "pack --minimize-height --footprint 0.5 0.5 " + kStripObjects + " --work-limit 1000 --quiet";

// Highest z of the layout's vertices, each item placed as the file writes it.
double measured_height(const std::string& layout_path) {
  auto layout = ipack::engine::read_layout(layout_path);
  REQUIRE(layout.ok());
  double top = -std::numeric_limits<double>::infinity();
  for (const ipack::engine::LayoutItem& item : layout->items) {
    auto mesh = ipack::geometry::read_mesh(ipack::engine::resolve_relative(layout_path, item.mesh));
    REQUIRE(mesh.ok());
    for (const auto& v : mesh->vertices) top = std::max(top, item.pose.apply(v).z());
  }
  return top;
}

}  // namespace

TEST_CASE("pack --minimize-height places every object, certified, at the height it reports", "[strip_cli]") {
  TempDir dir("strip_cli");
  const std::string out = dir.file("out");
  const auto run = run_ipack(kStripRun + " --out " + out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(run.output.find("all 9 objects at full size") != std::string::npos);
  const auto report = nlohmann::json::parse(ipack::test::read_text(out + "/report.json"));
  CHECK(report["mode"] == "minimize-height");
  CHECK(report["certified"] == true);
  CHECK(report["counts"]["placed"] == 9);
  CHECK(report["counts"]["unplaced"] == 0);
  // The height is the layout's: max z of its vertices as written (the floor is z = 0).
  const double height = report["height"].get<double>();
  CHECK(height == measured_height(out + "/layout.json"));
  const double volume = report["packed_volume"].get<double>();
  CHECK(report["density"].get<double>() == Approx(volume / (0.5 * 0.5 * height)).epsilon(1e-12));
  // The curve starts at the shelves, falls, and ends at the height reported.
  const auto& curve = report["height_curve"];
  REQUIRE(curve.size() >= 2);
  for (std::size_t k = 1; k < curve.size(); ++k) CHECK(curve[k]["height"] < curve[k - 1]["height"]);
  CHECK(curve.back()["height"] == report["height"]);
  // The separate certifier agrees, in the box of that height (strip_box.off).
  const auto validate = run_ipack("validate " + out + "/layout.json");
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
  auto box = ipack::geometry::read_mesh(out + "/strip_box.off");
  REQUIRE(box.ok());
  const auto bounds = ipack::geometry::bounding_box(*box);
  CHECK(bounds.lo.z() == 0.0);
  CHECK(bounds.hi.x() == 0.5);
  CHECK(bounds.hi.y() == 0.5);
  CHECK(bounds.hi.z() == report["container_top"].get<double>());
  CHECK(bounds.hi.z() > height);
  CHECK(bounds.hi.z() < height + 1e-3);
  // What gets printed certifies too: the 3MF as written in that box.
  const auto printed = run_ipack("validate " + out + "/packed.3mf --container " + out + "/strip_box.off");
  INFO(printed.output);
  CHECK(printed.exit_code == 0);
}

TEST_CASE("pack --minimize-height takes the footprint and the bound from a scene file", "[strip_cli]") {
  TempDir dir("strip_scene");
  const std::string scene = dir.write("strip.json", "{\"footprint\": [0.5, 0.5], \"max_height\": 2, \"objects\": "
                                                    "[{\"mesh\": \"" + kScenes + "cube.off\", \"count\": 4, "
                                                    "\"rotation\": \"z\"}]}");
  const auto run = run_ipack("pack " + scene + " --work-limit 100 --quiet --out " + dir.file("out"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(ipack::test::read_text(dir.file("out") + "/report.json"));
  CHECK(report["certified"] == true);
  CHECK(report["counts"]["placed"] == 4);
  CHECK(report["max_height"] == 2.0);
  CHECK(report["fits_max_height"] == true);
  const auto validate = run_ipack("validate " + dir.file("out") + "/layout.json --check-rotation");
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
}

TEST_CASE("pack --minimize-height under a --max-height that cannot hold the objects: did not fit, exit 1",
          "[strip_cli]") {
  TempDir dir("strip_too_low");
  const std::string out = dir.file("out");
  // 6 cubes of 0.008 and 3 tetrahedra: more than 0.5 x 0.5 x 0.05 holds.
  const auto run = run_ipack(kStripRun + " --max-height 0.05 --out " + out);
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK(run.output.find("did not fit under --max-height 0.05") != std::string::npos);
  // The lowest layout found is written all the same, and certified.
  const auto report = nlohmann::json::parse(ipack::test::read_text(out + "/report.json"));
  CHECK(report["fits_max_height"] == false);
  CHECK(report["certified"] == true);
  CHECK(report["height"].get<double>() > 0.05);
  CHECK(run_ipack("validate " + out + "/layout.json").exit_code == 0);
}

TEST_CASE("pack --minimize-height refuses bad arguments with exit 2 and a message", "[strip_cli]") {
  TempDir dir("strip_bad");
  const std::string out = " --quiet --out " + dir.file("out");
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"pack --minimize-height --footprint -1 4 " + kStripObjects, "--footprint"},
      {"pack --minimize-height --footprint 0 4 " + kStripObjects, "both sides must be > 0"},
      {"pack --minimize-height --footprint 4 " + kStripObjects, "--footprint"},
      {"pack --minimize-height " + kStripObjects, "needs --footprint W D"},
      {"pack --footprint 4 4 " + kStripObjects, "--footprint needs --minimize-height"},
      {"pack --container " + kScenes + "box.off --max-height 3 " + kStripObjects, "--max-height needs --minimize-height"},
      {"pack --minimize-height --footprint 4 4 --max-height 0 " + kStripObjects, "--max-height must be > 0"},
      {"pack --minimize-height --footprint 4 4 --container " + kScenes + "box.off " + kStripObjects,
       "--container cannot be given with --minimize-height"},
      {"pack --minimize-height --footprint 0.1 0.1 " + kStripObjects, "fits the footprint 0.1 x 0.1 in none of its turns"},
  };
  for (const Case& c : cases) {
    const auto run = run_ipack(c.args + out);
    INFO(c.args << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK(run.output.find(c.message) != std::string::npos);
  }
  const std::string both = dir.write("both.json", "{\"footprint\": [4, 4], \"container\": \"" + kScenes +
                                                      "box.off\", \"objects\": [{\"mesh\": \"" + kScenes + "cube.off\"}]}");
  const auto run = run_ipack("pack " + both + out);
  INFO(run.output);
  CHECK(run.exit_code == 2);
  CHECK(run.output.find("cannot be given with \"footprint\"") != std::string::npos);
}
