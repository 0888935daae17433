// ipack grow chooses its orientation globally before the local steps
// (engine/continuous/orientation_choice.h).

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <sstream>
#include <string>

using ipack::test::run_ipack;
using ipack::test::TempDir;

namespace {

// The number after "scale" in ipack grow's output (-1 when absent).
double grown_scale(const std::string& output) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("scale ", 0) == 0) return std::stod(line.substr(6));
  return -1.0;
}

}  // namespace

TEST_CASE("ipack grow: a 4 x 0.1 x 0.1 rod in a box of side 2 grows along the diagonal, past 0.75 (0.5 along an axis)",
          "[grow]") {
  const TempDir dir("grow_rod");
  REQUIRE(run_ipack("shapes box --size 4 0.1 0.1 -o " + dir.file("rod.off")).exit_code == 0);
  REQUIRE(run_ipack("shapes box --size 2 2 2 -o " + dir.file("box.off")).exit_code == 0);
  const auto grow = run_ipack("grow -c " + dir.file("box.off") + " --object " + dir.file("rod.off") + " -o " +
                              dir.file("g"));
  INFO(grow.output);
  REQUIRE(grow.exit_code == 0);
  CHECK(grown_scale(grow.output) >= 0.75);
  const auto validate = run_ipack("validate " + dir.file("g/layout.json"));
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
}
