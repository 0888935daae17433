// `ipack view` pages opened in a real browser: headless Chromium (Debian's
// chromium, WebGL by SwiftShader) loads the page and dumps the DOM, whose
// <html> attributes say what the page built and drew (apps/view_html.h).
// CTest label "browser" (ctest -L browser).

#include "engine/layout_io.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <numeric>
#include <regex>

using ipack::test::run_ipack;
using ipack::test::TempDir;
using ipack::test::kScenes;

namespace {

std::string chromium() {
  const char* path = std::getenv("IPACK_CHROMIUM");
  return path && *path ? path : "chromium";
}

// Runs headless Chromium on `page` and returns the attributes data-ipack-*
// of the dumped <html> element ("dump" holds the whole output when none).
// `fragment` ("#cut=0") is passed on in the URL.
std::map<std::string, std::string> page_report(const std::string& page, const TempDir& dir,
                                               const std::string& fragment = "") {
  const std::string cmd = "timeout 120 " + chromium() +
                          " --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader"
                          " --window-size=1000,700 --user-data-dir='" + dir.file("profile") + "' --dump-dom 'file://" +
                          page + fragment + "' 2>/dev/null";
  std::string dom;
  if (FILE* pipe = ::popen(cmd.c_str(), "r")) {
    char buffer[65536];
    for (size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) dom.append(buffer, n);
    ::pclose(pipe);
  }
  std::map<std::string, std::string> report;
  std::smatch html;
  const std::string head = dom.substr(0, 4096);
  if (!std::regex_search(head, html, std::regex("<html[^>]*>"))) {
    report["dump"] = dom.empty() ? "no output from: " + cmd + " (chromium missing? scripts/install-deps.sh)" : head;
    return report;
  }
  const std::string tag = html.str();
  const std::regex attribute("data-ipack-([a-z]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attribute); it != std::sregex_iterator(); ++it)
    report[(*it)[1]] = (*it)[2];
  return report;
}

}  // namespace

TEST_CASE("a view of a packed layout loads in headless Chromium without script errors and draws every item",
          "[view][browser]") {
  TempDir dir("view_browser");
  const std::string out = dir.file("out");
  const auto packed = run_ipack("pack --container " + kScenes + "box.off --object " + kScenes + "cube.off:10 --object " +
                                kScenes + "torus.off:3 --iterations 2 --regrow-rounds 1 --quiet --seed 3 --out " + out);
  INFO(packed.output);
  REQUIRE(packed.exit_code == 0);
  const auto layout = ipack::engine::read_layout(out + "/layout.json");
  REQUIRE(layout);
  REQUIRE(layout->items.size() >= 4);
  const int unplaced = std::accumulate(layout->unplaced.begin(), layout->unplaced.end(), 0,
                                       [](int s, const ipack::engine::UnplacedEntry& u) { return s + u.count; });

  const std::string page = dir.file("view.html");
  const auto viewed = run_ipack("view " + out + "/layout.json -o " + page);
  INFO(viewed.output);
  REQUIRE(viewed.exit_code == 0);
  auto report = page_report(page, dir);
  INFO("page report: dump=" << report["dump"] << " errors=" << report["errors"]);
  CHECK(report["errors"].empty());
  REQUIRE(report["state"] == "done");
  CHECK(report["webgl"] == "ok");
  CHECK(report["items"] == std::to_string(layout->items.size()));
  CHECK(report["drawn"] == std::to_string(layout->items.size()));
  CHECK(report["unplaced"] == std::to_string(unplaced));
  // Of the 64 x 64 sample of the first frame, some hundreds show items (600 on this scene).
  CHECK(std::stoi(report["pixels"]) > 100);

  // The cut slider at the bottom of the container (view.html#cut=0) clips
  // every item away: the items are still drawn, no pixel shows one.
  auto cut = page_report(page, dir, "#cut=0");
  INFO("cut page: errors=" << cut["errors"]);
  CHECK(cut["errors"].empty());
  REQUIRE(cut["state"] == "done");
  CHECK(cut["drawn"] == std::to_string(layout->items.size()));
  CHECK(cut["pixels"] == "0");
}

TEST_CASE("the browser check sees a script error of the page", "[view][browser]") {
  // The same check on a page whose mesh data is broken (atob throws):
  // without the error capture the check above could not fail on one.
  TempDir dir("view_browser_error");
  const std::string cube = dir.write("cube.off", ipack::test::read_text(kScenes + "cube.off"));
  dir.write("box.off", ipack::test::read_text(kScenes + "box.off"));
  ipack::engine::Layout layout;
  layout.container_mesh = "box.off";
  layout.items.push_back({0, "cube.off", {}});
  REQUIRE(ipack::engine::write_layout(dir.file("layout.json"), layout));
  const std::string page = dir.file("view.html");
  REQUIRE(run_ipack("view " + dir.file("layout.json") + " --out " + page).exit_code == 0);
  std::string html = ipack::test::read_text(page);
  const size_t at = html.find("\"positions\":\"");
  REQUIRE(at != std::string::npos);
  html.insert(at + 13, "!!");
  const std::string broken = dir.write("broken.html", html);
  auto report = page_report(broken, dir);
  INFO("dump=" << report["dump"]);
  CHECK(report["errors"].find("InvalidCharacterError") != std::string::npos);
  CHECK(report["state"] != "done");
}
