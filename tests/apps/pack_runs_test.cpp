// Runs of `ipack pack` that are stopped, limited or repeated: signals, the
// time and work limits, stale outputs of an earlier run.

#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <regex>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// ipack started directly (fork + exec, no shell), output to `log`.
pid_t spawn_ipack(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all{IPACK_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The exit code (128 + signal when killed by one), or -1 when the process
// has not ended within `timeout` seconds (it is then killed).
int wait_for_exit(pid_t pid, double timeout) {
  const auto start = Clock::now();
  for (;;) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
    if (seconds_since(start) > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Waits until `path` exists (the first checkpoint), up to `timeout` seconds.
bool wait_for_file(const std::string& path, double timeout) {
  const auto start = Clock::now();
  while (!fs::exists(path)) {
    if (seconds_since(start) > timeout) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Six cubes grow to full size within a second or two; then insertion by
// relaxation places the other 24 one by one for ten seconds or more.
// More cubes than the box holds (200 of side 0.2 in the unit box, where at
// most 125 fit), with a time limit: insertion goes on until the limit, so the
// run is still busy when the signal comes, however fast the machine. (30
// cubes without a limit, the scene before, finished in 1.7 s once growth and
// relaxation got faster, before the signal was sent.)
std::vector<std::string> long_scene(const std::string& out) {
  return {"pack", "--container", kScenes + "box.off", "--object", kScenes + "cube.off:200", "--initial-coverage",
          "0.05", "--time-limit", "120", "--seed", "1", "--out", out};
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(ipack::test::read_text(path)); }

struct Stopped {
  int exit_code = -1;
  double seconds_to_exit = 0.0;  ///< from the (last) signal to the exit
  std::string log;
};

// Starts the long scene, waits for its first checkpoint and a second more,
// then sends `signal` `count` times.
Stopped stop_long_run(const TempDir& dir, int signal, int count) {
  const std::string out = dir.file("out");
  const pid_t pid = spawn_ipack(long_scene(out), dir.file("log.txt"));
  REQUIRE(pid > 0);
  const bool checkpoint = wait_for_file(out + "/layout.json", 60.0);
  if (checkpoint) std::this_thread::sleep_for(std::chrono::seconds(1));
  Stopped s;
  auto signalled = Clock::now();
  for (int k = 0; k < count; ++k) {
    if (k > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    kill(pid, signal);
    signalled = Clock::now();
  }
  s.exit_code = wait_for_exit(pid, 60.0);
  s.seconds_to_exit = seconds_since(signalled);
  s.log = ipack::test::read_text(dir.file("log.txt"));
  INFO(s.log);
  REQUIRE(checkpoint);
  return s;
}

// The layout certifies as written, by the separate command.
void check_certified(const std::string& layout) {
  const auto validate = run_ipack("validate " + layout);
  INFO(validate.output);
  CHECK(validate.exit_code == 0);
}

}  // namespace

TEST_CASE("SIGINT stops pack within seconds with a certified layout, exit 130", "[pack_cli][signal]") {
  TempDir dir("pack_sigint");
  const Stopped s = stop_long_run(dir, SIGINT, 1);
  INFO(s.log);
  CHECK(s.exit_code == 130);
  CHECK(s.seconds_to_exit < 5.0);
  const std::string out = dir.file("out");
  check_certified(out + "/layout.json");
  const auto report = read_json(out + "/report.json");
  CHECK(report["stopped"] == "signal");
  CHECK(report["certified"] == true);
  CHECK(report["counts"]["placed"].get<int>() > 0);  // the cubes grown before the signal
  CHECK(report["counts"]["placed"].get<int>() == static_cast<int>(read_json(out + "/layout.json")["items"].size()));
  CHECK(fs::exists(out + "/packed.3mf"));
}

TEST_CASE("SIGTERM stops pack the same way, exit 143", "[pack_cli][signal]") {
  TempDir dir("pack_sigterm");
  const Stopped s = stop_long_run(dir, SIGTERM, 1);
  INFO(s.log);
  CHECK(s.exit_code == 143);
  CHECK(s.seconds_to_exit < 5.0);
  check_certified(dir.file("out") + "/layout.json");
  CHECK(read_json(dir.file("out") + "/report.json")["stopped"] == "signal");
}

TEST_CASE("a second SIGINT exits at once, the last checkpoint certified on disk", "[pack_cli][signal]") {
  TempDir dir("pack_sigint2");
  const Stopped s = stop_long_run(dir, SIGINT, 2);
  INFO(s.log);
  CHECK(s.exit_code == 130);
  CHECK(s.seconds_to_exit < 1.0);
  const std::string layout = dir.file("out") + "/layout.json";
  check_certified(layout);
  CHECK(read_json(layout)["items"].size() > 0);
}

TEST_CASE("a part that can never fit is refused at once, not tried until the time limit", "[pack_cli]") {
  TempDir dir("pack_rod");
  // A 4 x 0.1 x 0.1 rod cannot fit a box of side 2 (diagonal 3.46) in any pose.
  REQUIRE(run_ipack("shapes box --size 2 2 2 --out " + dir.file("box.off")).exit_code == 0);
  REQUIRE(run_ipack("shapes box --size 4 0.1 0.1 --out " + dir.file("rod.off")).exit_code == 0);
  REQUIRE(run_ipack("shapes cube --size 0.5 --out " + dir.file("cube.off")).exit_code == 0);
  // Refused while loading, before the output directory is made: a run that
  // tried the rod would make it and go on to the time limit. The wall-clock
  // bound is half that limit (a refusal takes ~0.3 s on an idle machine), so
  // that a loaded machine cannot fail it, and trying until the limit still does.
  const auto start = Clock::now();
  const auto alone = run_ipack("pack --container " + dir.file("box.off") + " --object " + dir.file("rod.off") +
                               " --time-limit 60 --quiet --out " + dir.file("out"));
  INFO(alone.output);
  CHECK(alone.exit_code == 2);  // nothing to pack
  CHECK(alone.output.find("rod.off: it is 4 long") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.file("out")));
  CHECK(seconds_since(start) < 30.0);
  // Beside a part that fits, the rod is left out and the stages run to their
  // end ("stopped": null), not to the time limit (~1.5 s idle against 60).
  const auto run = run_ipack("pack --container " + dir.file("box.off") + " --object " + dir.file("rod.off") +
                             " --object " + dir.file("cube.off") + " --time-limit 60 --quiet --out " + dir.file("out"));
  INFO(run.output);
  CHECK(run.exit_code == 0);
  const auto report = read_json(dir.file("out") + "/report.json");
  CHECK(report["stopped"].is_null());
  CHECK(report["counts"]["placed"] == 1);
  CHECK(report["counts"]["cannot_fit"] == 1);
}

TEST_CASE("a work limit gives the same layout.json twice, byte for byte but the seconds", "[pack_cli]") {
  TempDir dir("pack_work");
  std::vector<std::string> layouts;
  for (int k = 0; k < 2; ++k) {
    const std::string out = dir.file("out" + std::to_string(k));
    const auto run = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes +
                               "cube.off:30 --initial-coverage 0.05 --seed 4 --threads 2 --work-limit 400 --quiet "
                               "--out " + out);
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    const auto report = read_json(out + "/report.json");
    CHECK(report["stopped"] == "work-limit");
    CHECK(report["work"].get<long long>() >= 400);
    CHECK(report["counts"]["placed"].get<int>() > 0);
    layouts.push_back(ipack::test::read_text(out + "/layout.json"));
  }
  // Paths are relative to each output directory, so the texts are comparable as they are.
  const std::regex seconds("\"seconds\": [-0-9.eE+]+");
  REQUIRE(std::regex_search(layouts[0], seconds));
  CHECK(std::regex_replace(layouts[0], seconds, "\"seconds\": S") ==
        std::regex_replace(layouts[1], seconds, "\"seconds\": S"));
}

TEST_CASE("pack removes an earlier run's outputs from --out and leaves other files", "[pack_cli]") {
  TempDir dir("pack_stale");
  const std::string out = dir.file("out");
  const std::string first = "pack --container " + kScenes + "box.off --object " + kScenes +
                            "cube.off:12 --pipeline 1 --iterations 2 --regrow-rounds 1 --quiet --seed 3 --out " + out;
  const auto run = run_ipack(first);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = read_json(out + "/report.json");
  CHECK(report["stopped"].is_null());
  CHECK(report["peak_rss_bytes"].get<long long>() > (10ll << 20));
  CHECK(report["peak_rss_bytes"].get<long long>() < (64ll << 30));
  REQUIRE(run_ipack("validate " + out + "/layout.json --json " + out + "/certificate.json").exit_code == 0);
  dir.write("out/notes.txt", "mine\n");
  dir.write("out/.packed.ply.tmp123_0", "half a mesh");  // as a killed writer leaves it
  REQUIRE(fs::exists(out + "/packed.ply"));

  // The second run stops after one growth step: nothing at full size, so it
  // writes no packed.ply / packed.3mf of its own.
  const auto again = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes +
                               "cube.off:12 --pipeline 1 --work-limit 1 --quiet --seed 3 --out " + out);
  INFO(again.output);
  REQUIRE(again.exit_code == 0);
  CHECK(read_json(out + "/layout.json")["items"].empty());
  CHECK_FALSE(fs::exists(out + "/packed.ply"));
  CHECK_FALSE(fs::exists(out + "/packed.3mf"));
  CHECK_FALSE(fs::exists(out + "/certificate.json"));
  CHECK_FALSE(fs::exists(out + "/.packed.ply.tmp123_0"));
  CHECK(fs::exists(out + "/notes.txt"));
  CHECK(read_json(out + "/report.json")["stopped"] == "work-limit");
}
