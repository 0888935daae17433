// packed.3mf in a common slicer (issue 13 §4): PrusaSlicer's command line
// loads the build headless (`prusa-slicer --info`) and lists one manifold
// part per placed item, scaled by the unit written. Runs when prusa-slicer is
// on PATH (IPACK_WITH_SLICER=1 scripts/install-deps.sh installs it: 25
// packages, 335 MB, about 1.5 min); otherwise it warns and passes.

#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <sstream>
#include <string>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;

namespace {

bool slicer_installed() { return std::system("command -v prusa-slicer > /dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("packed.3mf loads in PrusaSlicer: one manifold part per placed item, in the unit written", "[slicer]") {
  if (!slicer_installed()) {
    WARN("prusa-slicer is not installed: the slicer check is skipped (IPACK_WITH_SLICER=1 scripts/install-deps.sh)");
    return;
  }
  TempDir dir("slicer");
  const std::string out = dir.file("out");
  const auto run = run_ipack("pack --minimize-height --footprint 0.5 0.5 --object " + kScenes + "cube.off:6 --object " + kScenes +
                             "tetrahedron.off:3 --work-limit 50 --unit cm --quiet --out " + out);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(ipack::test::read_text(out + "/report.json"));
  const int placed = report["counts"]["placed"].get<int>();
  REQUIRE(placed == 9);
  const std::string info = dir.file("info.txt");
  REQUIRE(std::system(("prusa-slicer --info " + out + "/packed.3mf > " + info + " 2> /dev/null").c_str()) == 0);
  std::istringstream lines(ipack::test::read_text(info));
  int parts = 0, manifold = 0;
  double volume = 0.0;
  for (std::string line; std::getline(lines, line);) {
    if (line == "[packed.3mf]") ++parts;
    if (line == "manifold = yes") ++manifold;
    if (line.rfind("volume = ", 0) == 0) volume += std::stod(line.substr(9));
  }
  INFO(ipack::test::read_text(info));
  CHECK(parts == placed);
  CHECK(manifold == placed);
  // Centimetres: the slicer works in millimetres, 1000 mm³ per cm³.
  CHECK(volume == Approx(1000.0 * report["packed_volume"].get<double>()).epsilon(1e-4));
}
