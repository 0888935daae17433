// `ipack view` without a browser: what the page holds and what the command
// refuses (tests/view/ opens pages in headless Chromium).

#include "engine/layout_io.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;
namespace fs = std::filesystem;

namespace {

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

// A layout of `count` copies of the cube on a grid (a view need not be certified).
std::string grid_layout(const TempDir& dir, int count) {
  dir.write("cube.off", ipack::test::read_text(kScenes + "cube.off"));
  dir.write("box.off", ipack::test::read_text(kScenes + "box.off"));
  ipack::engine::Layout layout;
  layout.container_mesh = "box.off";
  for (int i = 0; i < count; ++i) {
    ipack::engine::LayoutItem item;
    item.id = i;
    item.mesh = "cube.off";
    item.pose.translation = {0.01 * (i % 10), 0.01 * (i / 10 % 10), 0.01 * (i / 100)};
    layout.items.push_back(item);
  }
  layout.unplaced.push_back({"cube.off", 7});
  const std::string path = dir.file("layout.json");
  REQUIRE(ipack::engine::write_layout(path, layout));
  return path;
}

}  // namespace

TEST_CASE("ipack view stores each mesh once: a 1,000-item page is the library plus its poses", "[view_cli]") {
  TempDir dir("view_cli_size");
  const std::string page = dir.file("view.html");
  const auto run = run_ipack("view " + grid_layout(dir, 1000) + " --out " + page);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  CHECK(run.output.find("1000 items, 1 distinct meshes") != std::string::npos);
  const std::string html = ipack::test::read_text(page);
  CHECK(occurrences(html, "\"positions\":") == 2);  // the container and the one cube
  // three.js and OrbitControls are inlined: no script is fetched when the page opens.
  CHECK(html.find("<script src") == std::string::npos);
  CHECK(html.find("REVISION") != std::string::npos);
  const auto library = fs::file_size("/usr/share/javascript/three/three.min.js") +
                       fs::file_size("/usr/share/javascript/three/examples/js/controls/OrbitControls.js");
  // 1,000 poses of 12 floats in base64 are 64 kB; the page and the legend a few more.
  CHECK(html.size() < library + 100000);
  CHECK(html.find("\"unplaced\":[{\"count\":7,\"mesh\":\"cube.off\"}]") != std::string::npos);
}

TEST_CASE("ipack view refuses a missing layout and a missing three.js with exit 2", "[view_cli]") {
  TempDir dir("view_cli_errors");
  const auto missing = run_ipack("view " + dir.file("none.json") + " -o " + dir.file("v.html"));
  CHECK(missing.exit_code == 2);
  CHECK(missing.output.find("none.json") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.file("v.html")));
  const std::string layout = grid_layout(dir, 2);
  ::setenv("IPACK_THREE_DIR", dir.file("nothree").c_str(), 1);
  const auto no_library = run_ipack("view " + layout + " -o " + dir.file("v.html"));
  ::unsetenv("IPACK_THREE_DIR");
  CHECK(no_library.exit_code == 2);
  CHECK(no_library.output.find("libjs-three") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.file("v.html")));
}
