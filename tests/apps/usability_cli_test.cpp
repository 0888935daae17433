// What a new user runs into first (issue 14, section 1): options that do not
// apply are refused by name, --help gives types, ranges, defaults and units,
// -o is --out everywhere, formats are what their names say.

#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;
using ipack::test::has;

TEST_CASE("ipack shapes refuses an option its kind does not take, naming both", "[usability]") {
  const TempDir dir("shapes_options");
  const std::string out = dir.file("x.off");
  const std::pair<const char*, const char*> cases[] = {{"cube --radius 3", "--radius"},
                                                       {"sphere --size 1", "--size"},
                                                       {"torus --height 2", "--height"},
                                                       {"box --index 1", "--index"},
                                                       {"cylinder --rings 5", "--rings"}};
  for (const auto& [args, option] : cases) {
    const auto run = run_ipack(std::string("shapes ") + args + " --out " + out);
    INFO(args << "\n" << run.output);
    CHECK(run.exit_code == 2);
    const std::string kind = std::string(args).substr(0, std::string(args).find(' '));
    CHECK(has(run.output, std::string(option) + " does not apply to a " + kind));
    CHECK_FALSE(fs::exists(out));
  }
  // What does apply still works, with -o as --out.
  CHECK(run_ipack("shapes cylinder --radius 0.2 --height 1 --segments 12 -o " + out).exit_code == 0);
  CHECK(fs::exists(out));
}

TEST_CASE("--help shows integer options as integers with their range and default, and the units", "[usability]") {
  const auto pack = run_ipack("pack --help");
  REQUIRE(pack.exit_code == 0);
  CHECK(has(pack.output, "--iterations INT "));
  CHECK(has(pack.output, "(a whole number from 1 to 1000; default 6)"));
  CHECK(has(pack.output, "--work-limit INT "));
  CHECK(has(pack.output, "(a whole number >= 0; default 0)"));
  CHECK(has(pack.output, "--threads INT "));
  CHECK(has(pack.output, "(a whole number from 0 to 4096; default 0)"));
  CHECK(has(pack.output, "--time-limit FLOAT "));
  CHECK(has(pack.output, "seconds after which"));
  CHECK(has(pack.output, "(a number >= 0; default 0)"));
  CHECK(has(pack.output, "COUNT default 1"));
  CHECK(has(pack.output, "in the meshes' own units"));
  // CLI11's own rendering ("INT:a whole number ...=6") is gone everywhere.
  for (const char* command : {"pack", "shapes", "grow", "render", "validate", "info", "simplify"}) {
    const auto help = run_ipack(std::string(command) + " --help");
    INFO(command << "\n" << help.output);
    CHECK(help.exit_code == 0);
    CHECK_FALSE(has(help.output, "INT:"));
    CHECK_FALSE(has(help.output, "FLOAT:"));
    CHECK_FALSE(has(help.output, "->check"));
  }
  const auto shapes = run_ipack("shapes --help");
  CHECK(has(shapes.output, "--segments INT "));
  CHECK(has(shapes.output, "(a whole number from 3 to 4096)"));
  CHECK(has(shapes.output, "Lengths are in mesh units"));
}

TEST_CASE("every command takes -o for --out, and pack's old -o MESH points to --object", "[usability]") {
  const TempDir dir("o_is_out");
  const auto old = run_ipack("pack -c " + kScenes + "box.off -o " + kScenes + "cube.off:3 --out " + dir.file("p"));
  INFO(old.output);
  CHECK(old.exit_code == 2);
  CHECK(has(old.output, "-o is --out"));
  CHECK(has(old.output, "--object " + kScenes + "cube.off:3"));
  CHECK_FALSE(fs::exists(dir.file("p")));

  const auto pack = run_ipack("pack -c " + kScenes + "box.off --object " + kScenes +
                              "cube.off:2 --iterations 1 --regrow-rounds 0 --relax-attempts 0 --fill-failures 0 "
                              "--quiet -o " + dir.file("p"));
  INFO(pack.output);
  CHECK(pack.exit_code == 0);
  CHECK(fs::exists(dir.file("p/layout.json")));
  const auto render = run_ipack("render " + dir.file("p/layout.json") + " --width 64 --height 48 -o " + dir.file("p.png"));
  CHECK(render.exit_code == 0);
  CHECK(fs::exists(dir.file("p.png")));
  const auto grow = run_ipack("grow -c " + kScenes + "box.off --object " + kScenes + "cube.off --iterations 2 -o " +
                              dir.file("g"));
  INFO(grow.output);
  CHECK(grow.exit_code == 0);
  CHECK(fs::exists(dir.file("g/layout.json")));
}

TEST_CASE("ipack render refuses an output name that is not .png instead of writing PNG bytes under it",
          "[usability]") {
  const TempDir dir("render_ext");
  for (const char* name : {"x.jpg", "x.jpeg", "x", "x.PNG.bmp"}) {
    const auto run = run_ipack("render --container " + kScenes + "box.off --items " + kScenes + "cube.off --out " +
                               dir.file(name));
    INFO(name << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK(has(run.output, "PNG only"));
    CHECK_FALSE(fs::exists(dir.file(name)));
  }
  CHECK(run_ipack("render --container " + kScenes + "box.off --items " + kScenes + "cube.off --width 32 --height 32 "
                  "--out " + dir.file("x.PNG")).exit_code == 0);
}

TEST_CASE("ipack info and pack read the .3mf files shapes and simplify write", "[usability]") {
  const TempDir dir("info_3mf");
  REQUIRE(run_ipack("shapes cube --size 0.5 --out " + dir.file("c.3mf")).exit_code == 0);
  const auto info = run_ipack("info " + dir.file("c.3mf"));
  INFO(info.output);
  CHECK(info.exit_code == 0);
  CHECK(has(info.output, "volume        0.125"));
  CHECK(has(info.output, "self-intersections no"));
  REQUIRE(run_ipack("simplify " + kScenes + "sphere.off " + dir.file("s.3mf") + " --ratio 0.5").exit_code == 0);
  CHECK(run_ipack("info " + dir.file("s.3mf")).exit_code == 0);
  REQUIRE(run_ipack("shapes cube --size 0.2 --out " + dir.file("small.3mf")).exit_code == 0);
  const auto pack = run_ipack("pack -c " + kScenes + "box.off --object " + dir.file("small.3mf") +
                              ":2 --iterations 1 --regrow-rounds 0 --relax-attempts 0 --fill-failures 0 --quiet -o " +
                              dir.file("p"));
  INFO(pack.output);
  CHECK(pack.exit_code == 0);
  CHECK(run_ipack("validate " + dir.file("p/layout.json")).exit_code == 0);
}

TEST_CASE("pack names a part that can never fit, says why and at what scale, and packs the rest", "[usability]") {
  const TempDir dir("misfit_cli");
  REQUIRE(run_ipack("shapes box --size 3 0.1 0.1 --out " + dir.file("rod.off")).exit_code == 0);
  const auto run = run_ipack("pack -c " + kScenes + "box.off --object " + kScenes + "cube.off:3 --object " +
                             dir.file("rod.off") + ":2 --iterations 2 --quiet -o " + dir.file("p"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(has(run.output, "rod.off (2 copies) left out: it cannot fit the container at full size: it is 3 long"));
  CHECK(has(run.output, "scaled below 0.577"));
  CHECK(has(run.output, "of 5 requested placed at full size (2 cannot fit"));
  const auto report = nlohmann::json::parse(ipack::test::read_text(dir.file("p/report.json")));
  REQUIRE(report["cannot_fit"].size() == 1);
  CHECK(report["cannot_fit"][0]["count"] == 2);
  CHECK(report["cannot_fit"][0]["max_scale"].get<double>() == Approx(std::sqrt(3.0) / 3.0));
  CHECK(report["cannot_fit"][0]["fit_scale"].get<double>() > 0.0);
  CHECK(report["counts"]["requested"] == 5);
  CHECK(report["counts"]["cannot_fit"] == 2);
  CHECK(report["counts"]["candidates"] == 3);
  // The layout lists the rod as unplaced, and certifies.
  const auto layout = nlohmann::json::parse(ipack::test::read_text(dir.file("p/layout.json")));
  bool rod_unplaced = false;
  for (const auto& u : layout["unplaced"]) rod_unplaced |= has(u["mesh"].get<std::string>(), "rod.off") && u["count"] == 2;
  CHECK(rod_unplaced);
  CHECK(run_ipack("validate " + dir.file("p/layout.json")).exit_code == 0);

  // Nothing that fits: bad input, naming the part.
  const auto none = run_ipack("pack -c " + kScenes + "box.off --object " + dir.file("rod.off") + " -o " + dir.file("q"));
  INFO(none.output);
  CHECK(none.exit_code == 2);
  CHECK(has(none.output, "no object can fit the container"));
  CHECK(has(none.output, "rod.off: it is 3 long"));
}

TEST_CASE("pack warns when the container is far too large for the objects asked for", "[usability]") {
  const TempDir dir("huge_container");
  REQUIRE(run_ipack("shapes cube --size 1000 --out " + dir.file("hall.off")).exit_code == 0);
  const auto run = run_ipack("pack -c " + dir.file("hall.off") + " --object " + kScenes +
                             "cube.off:2 --iterations 1 --regrow-rounds 0 --relax-attempts 0 --fill-failures 0 --quiet "
                             "-o " + dir.file("p"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(has(run.output, "warning: the 2 objects asked for fill at most 1.6e-09 % of the container"));
  CHECK(has(run.output, "check the units"));
  const auto report = nlohmann::json::parse(ipack::test::read_text(dir.file("p/report.json")));
  CHECK(report["reachable_coverage"].get<double>() == Approx(0.016 / 1e9));
  // An ordinary scene gets no such warning.
  const auto fine = run_ipack("pack -c " + kScenes + "box.off --object " + kScenes +
                              "cube.off:10 --iterations 1 --regrow-rounds 0 --relax-attempts 0 --fill-failures 0 --quiet "
                              "-o " + dir.file("f"));
  CHECK(fine.exit_code == 0);
  CHECK_FALSE(has(fine.output, "warning"));
}

namespace {

// The clock of every progress line ("[   12.3 s, ...]"), in order.
std::vector<double> line_clocks(const std::string& log) {
  std::vector<double> clocks;
  std::size_t at = 0;
  while ((at = log.find("\n[", at)) != std::string::npos) {
    ++at;
    clocks.push_back(std::stod(log.substr(at + 1, 10)));
  }
  return clocks;
}

double longest_silence(const std::vector<double>& clocks) {
  double longest = 0.0;
  for (std::size_t k = 1; k < clocks.size(); ++k) longest = std::max(longest, clocks[k] - clocks[k - 1]);
  return longest;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(text.substr(start, end - start));
  return lines;
}

}  // namespace

TEST_CASE("progress shows the time left, labels regrow rounds, counts out of the requested total", "[usability]") {
  const TempDir dir("progress_cli");
  REQUIRE(run_ipack("shapes cube --size 0.3 --out " + dir.file("c3.off")).exit_code == 0);
  // 16 cubes of 0.3 at 43 % stall in one growth iteration per barrier: regrow rounds follow.
  // The run ends on its own (18 of 18 in 4 s on an idle machine); the time
  // limit is there for the clock's "s left" and far enough never to end a
  // stage (a limit of 6 s cut the run before its regrow rounds under load);
  // no restarts, which would take the time the run leaves if a cube stayed out.
  const auto run = run_ipack("pack -c " + kScenes + "box.off --object " + dir.file("c3.off") +
                             ":18 --pipeline 1 --initial-coverage 0.45 --iterations 1 --final-iterations 2 --time-limit 600 --restarts 0 -o " +
                             dir.file("p"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(has(run.output, " s left] "));
  CHECK(has(run.output, "regrow round 1: growth barrier 1.00 iter 1"));
  CHECK_FALSE(has(run.output, "(stopped: time-limit)"));  // the stages ran as they would without a limit
  int progress_lines = 0;
  for (const std::string& line : lines_of(run.output)) {
    if (line.rfind("[", 0) != 0 || !has(line, "full size")) continue;
    INFO(line);
    ++progress_lines;
    CHECK(has(line, "/18 "));  // out of what was asked for, not of the 16 selected
    // Only growth has barriers.
    if (has(line, "barrier")) CHECK(has(line, "growth barrier"));
    CHECK_FALSE(has(line, "iter 0"));
  }
  CHECK(progress_lines > 10);
  CHECK(longest_silence(line_clocks("\n" + run.output)) < 2.6);
}

TEST_CASE("a long step still prints a line every two seconds", "[usability]") {
  const TempDir dir("heartbeat_cli");
  // A 96,000-face ball takes seconds to check and simplify before any stage
  // reports (48,000 faces took 1.8 s on a quiet machine: no heartbeat due).
  REQUIRE(run_ipack("shapes sphere --radius 0.2 --segments 310 --rings 155 --out " + dir.file("ball.off")).exit_code == 0);
  const auto run = run_ipack("pack -c " + kScenes + "box.off --object " + dir.file("ball.off") +
                             " --iterations 1 --regrow-rounds 0 --relax-attempts 0 --fill-failures 0 -o " + dir.file("p"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const std::vector<double> clocks = line_clocks("\n" + run.output);
  REQUIRE_FALSE(clocks.empty());
  // The first line within the heartbeat's period, and while loading lasts
  // beyond it, the heartbeat is that line.
  CHECK(clocks.front() < 2.6);
  if (clocks.front() > 2.0) CHECK(has(run.output, "loading meshes: still working"));
  CHECK(longest_silence(clocks) < 2.6);
}

TEST_CASE("when the finish drops objects below full size, pack says why the coverage fell", "[usability]") {
  const TempDir dir("finish_note_cli");
  REQUIRE(run_ipack("shapes cube --size 0.3 --out " + dir.file("c3.off")).exit_code == 0);
  // No stage after growth: the stalled cubes stay below full size until the finish drops them.
  const auto run = run_ipack("pack -c " + kScenes + "box.off --object " + dir.file("c3.off") +
                             ":16 --pipeline 1 --initial-coverage 0.45 --iterations 1 --final-iterations 2 --regrow-rounds 0 "
                             "--replace-trials 0 --relax-attempts 0 --fill-failures 0 -o " + dir.file("p"));
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(ipack::test::read_text(dir.file("p/report.json")));
  const int dropped = report["counts"]["dropped_below_full_size"].get<int>();
  REQUIRE(dropped > 0);
  CHECK(has(run.output, "finish: the live coverage "));
  CHECK(has(run.output, "counted " + std::to_string(dropped) + " object"));
  CHECK(has(run.output, "the finish keeps objects at full size only"));
  CHECK(report["live_coverage"].get<double>() > report["coverage"].get<double>());
  // Nothing dropped, nothing to explain.
  const auto plain = run_ipack("pack -c " + kScenes + "box.off --object " + kScenes +
                               "cube.off:3 --iterations 2 -o " + dir.file("q"));
  CHECK(plain.exit_code == 0);
  CHECK_FALSE(has(plain.output, "finish: the live coverage"));
}
