#include "geometry/mesh_check.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

int run(const std::string& args, const fs::path& out) {
  const std::string cmd = std::string(IPACK_BINARY) + " " + args + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("ipack shapes writes checked meshes, ipack info reports them; exit codes", "[info_cli]") {
  const fs::path dir = fs::temp_directory_path() / ("ipack_info_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path log = dir / "log.txt";
  const std::string d = dir.string() + "/";

  for (const std::string& args : {"cube --size 0.5", "box --size 2 1 1", "sphere --radius 0.3", "ellipsoid --radii 1 2 3",
                                  "torus --major 1 --minor 0.3", "cylinder --radius 1 --height 2", "tetrahedron",
                                  "l-piece --index 1"}) {
    const std::string file = d + args.substr(0, args.find(' ')) + ".off";
    INFO(args << "\n" << slurp(log));
    CHECK(run("shapes " + args + " --out " + file, log) == 0);
    CHECK(ipack::geometry::load_checked_mesh(file).ok());
  }
  CHECK(run("shapes cube-pieces --n 3 --out " + d + "pieces", log) == 0);
  CHECK(fs::exists(dir / "pieces" / "piece_026.off"));
  CHECK_FALSE(fs::exists(dir / "pieces" / "piece_027.off"));

  CHECK(run("shapes l-piece --index 2 --out " + d + "x.off", log) == 2);
  CHECK(run("shapes torus --major 1 --minor 1 --out " + d + "x.off", log) == 2);
  CHECK(run("shapes cube --size -1 --out " + d + "x.off", log) == 2);
  CHECK(run("shapes nonsense --out " + d + "x.off", log) == 2);
  CHECK(run("shapes cube", log) == 2);
  CHECK_FALSE(fs::exists(dir / "x.off"));
  CHECK(run("shapes --help", log) == 0);
  CHECK(slurp(log).find("example") != std::string::npos);

  REQUIRE(run("info " + d + "cube.off " + d + "torus.off", log) == 0);
  const std::string out = slurp(log);
  CHECK(out.find("volume        0.125") != std::string::npos);
  CHECK(out.find("self-intersections no") != std::string::npos);

  std::ofstream(dir / "open.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  CHECK(run("info " + d + "cube.off " + d + "open.off", log) == 2);
  CHECK(slurp(log).find("open.off: 3 open boundary edges") != std::string::npos);
  CHECK(run("info " + d + "missing.off", log) == 2);
  CHECK(run("info", log) == 2);
  CHECK(run("info --help", log) == 0);
  CHECK(slurp(log).find("example") != std::string::npos);
  fs::remove_all(dir);
}
