// Bad input on the command line and in scene files: exit code 2 and a
// message that names the option or key and the defect, never a hang.

#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sys/stat.h>
#include <sys/wait.h>

using ipack::test::CliRun;
using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;

namespace {

bool mentions(const CliRun& run, const std::string& text) { return run.output.find(text) != std::string::npos; }

// The longest run of digits in the output: CLI11's own range check once printed 300.
std::size_t longest_number(const std::string& text) {
  std::size_t best = 0, run = 0;
  for (char c : text) {
    run = std::isdigit(static_cast<unsigned char>(c)) ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

// A scene with one object entry whose JSON body is `object`, plus `extra` top-level members.
std::string scene(const TempDir& dir, const std::string& object, const std::string& extra = "") {
  return dir.write("scene.json",
                   "{\"container\": \"" + kScenes + "box.off\", \"objects\": [" + object + "]" + extra + "}");
}

}  // namespace

TEST_CASE("pack refuses non-finite, negative and out-of-range options readably", "[input_cli]") {
  TempDir dir("options_cli");
  const std::string base =
      "pack --container " + kScenes + "box.off --object " + kScenes + "cube.off --out " + dir.file("out");
  struct Case {
    std::string args, option, expected;
  };
  const std::vector<Case> cases = {
      {"--initial-coverage nan", "--initial-coverage", "a number in [0, 1]"},
      {"--initial-coverage inf", "--initial-coverage", "a number in [0, 1]"},
      {"--time-limit nan", "--time-limit", "a number >= 0"},
      {"--time-limit -1", "--time-limit", "a number >= 0"},
      {"--time-limit 1e999", "--time-limit", "a number >= 0"},
      {"--seed -1", "--seed", "a whole number from 0 to 18446744073709551615"},
      {"--seed 18446744073709551616", "--seed", "a whole number from 0"},
      {"--iterations 0", "--iterations", "a whole number from 1 to 1000"},
      {"--relax-time-share -0.5", "--relax-time-share", "a number in [0, 1]"},
      {"--threads -2", "--threads", "a whole number from 0 to 4096"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_ipack(base + " " + c.args);
    INFO(c.args << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK(mentions(run, c.option));
    CHECK(mentions(run, c.expected));
    CHECK(longest_number(run.output) <= 20);
  }
  CHECK_FALSE(std::filesystem::exists(dir.file("out")));
}

TEST_CASE("grow, validate, render and shapes refuse bad numbers", "[input_cli]") {
  TempDir dir("options_cli_other");
  const std::string grow = "grow --container " + kScenes + "box.off --object " + kScenes + "cube.off ";
  struct Case {
    std::string args, option;
  };
  const std::vector<Case> cases = {
      {grow + "--tolerance -1", "--tolerance"},
      {grow + "--tolerance nan", "--tolerance"},
      {grow + "--sample-spacing 0", "--sample-spacing"},
      {grow + "--max-rotation inf", "--max-rotation"},
      {grow + "--seed -3", "--seed"},
      {"validate " + dir.file("l.json") + " --clearance nan", "--clearance"},
      {"validate " + dir.file("l.json") + " --clearance -1", "--clearance"},
      {"render " + dir.file("l.json") + " --out " + dir.file("x.png") + " --view nan,0,1", "--view"},
      {"shapes cube --out " + dir.file("c.off") + " --radius inf", "--radius"},
      {"shapes box --out " + dir.file("b.off") + " --size 1 nan 1", "--size"},
      {"simplify a.off b.off --ratio nan", "--ratio"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_ipack(c.args);
    INFO(c.args << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK(mentions(run, c.option));
    CHECK(longest_number(run.output) <= 20);
  }
}

TEST_CASE("scene files: counts, types and misspelt keys are refused naming the key", "[input_cli]") {
  TempDir dir("scene_cli");
  const std::string cube = "\"mesh\": \"" + kScenes + "cube.off\"";
  struct Case {
    std::string object, extra, expected;
  };
  const std::vector<Case> cases = {
      {"{" + cube + ", \"count\": 2000000000}", "", "objects[0].count must be a whole number from 1 to 1000000"},
      {"{" + cube + ", \"count\": 1.5}", "", "objects[0].count must be a whole number from 1 to 1000000, not 1.5"},
      {"{" + cube + ", \"count\": \"3\"}", "", "objects[0].count must be a whole number from 1 to 1000000, not \"3\""},
      {"{" + cube + ", \"count\": 0}", "", "objects[0].count"},
      {"{" + cube + ", \"cuont\": 3}", "", "unknown key \"cuont\" in objects[0]"},
      {"{" + cube + "}", ", \"seeed\": 4", "unknown top-level key \"seeed\""},
      {"{" + cube + "}", ", \"seed\": -1", "\"seed\" must be a whole number"},
      {"{" + cube + "}", ", \"time_limit\": -5", "\"time_limit\" must be a number >= 0"},
      {"{" + cube + "}", ", \"time_limit\": \"soon\"", "\"time_limit\" must be a number >= 0"},
      {"{" + cube + "}", ", \"params\": {\"iterations\": 2.5}",
       "parameter \"iterations\" must be a whole number from 1 to 1000"},
      {"{" + cube + "}", ", \"params\": {\"initial_coverage\": 2}",
       "parameter \"initial_coverage\" must be a number in [0, 1]"},
      {"{\"mesh\": 7}", "", "objects[0].mesh must be a string"},
  };
  for (const Case& c : cases) {
    const std::string path = scene(dir, c.object, c.extra);
    const CliRun run = run_ipack("pack " + path + " --out " + dir.file("out") + " --quiet");
    INFO(c.object << c.extra << "\n" << run.output);
    CHECK(run.exit_code == 2);
    CHECK(mentions(run, path));
    CHECK(mentions(run, c.expected));
  }
  // A flag given on the command line does not excuse a bad value in the file.
  const CliRun overridden = run_ipack("pack " + scene(dir, "{" + cube + "}", ", \"seed\": -1") + " --seed 3 --out " +
                                      dir.file("out") + " --quiet");
  CHECK(overridden.exit_code == 2);
  CHECK_FALSE(std::filesystem::exists(dir.file("out")));
}

TEST_CASE("a named pipe as a scene, layout or mesh path is refused at once", "[input_cli]") {
  TempDir dir("fifo_cli");
  for (const char* name : {"scene.json", "layout.json", "mesh.off", "build.3mf"})
    REQUIRE(::mkfifo(dir.file(name).c_str(), 0600) == 0);
  // `timeout` turns a regression (a blocking open) into a failure instead of a hung suite.
  const std::string t = "timeout 60 '" IPACK_BINARY "' ";
  auto run = [&](const std::string& args) {
    CliRun r;
    FILE* pipe = ::popen((t + args + " 2>&1").c_str(), "r");
    REQUIRE(pipe != nullptr);
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) r.output.append(buffer, n);
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
  };
  const std::vector<std::string> commands = {
      "pack " + dir.file("scene.json") + " --out " + dir.file("out"),
      "pack --container " + dir.file("mesh.off") + " --object " + kScenes + "cube.off --out " + dir.file("out"),
      "validate " + dir.file("layout.json"),
      "validate " + dir.file("build.3mf") + " --container " + kScenes + "box.off",
      "info " + dir.file("mesh.off"),
      "render " + dir.file("layout.json") + " --out " + dir.file("x.png"),
  };
  for (const std::string& c : commands) {
    const CliRun r = run(c);
    INFO(c << "\n" << r.output);
    CHECK(r.exit_code == 2);
    CHECK(mentions(r, "named pipe"));
  }
}
