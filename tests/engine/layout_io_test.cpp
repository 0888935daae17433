#include "engine/layout_io.h"
#include "geometry/random.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

using namespace ipack;
using namespace ipack::engine;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() / ("ipack_layout_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

const char* kItem = R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0.1, 0.2, 0.3]})";

std::string layout_with_item(const std::string& item) {
  return std::string(R"({"format": "ipack.layout/1", "container": {"mesh": "box.off"}, "items": [)") + item + "]}";
}

}  // namespace

TEST_CASE("layout round trip is bit-identical", "[layout_io]") {
  TempDir dir;
  geometry::Rng rng(42);
  auto u = [&] { return geometry::uniform(rng, -1.0, 1.0); };
  Layout layout;
  layout.container_mesh = "container dir/box \"quoted\".off";
  for (int i = 0; i < 50; ++i) {
    LayoutItem it;
    it.id = i * 7 - 3;
    it.mesh = i % 2 ? "a.off" : "sub/b.stl";
    Eigen::Quaterniond q(u(), u(), u(), u());
    it.pose.rotation = q.normalized().toRotationMatrix();
    it.pose.translation = geometry::Vec3(u() * 1e-300, u() * 1e300, std::nextafter(0.1, 1.0));
    if (i == 3) it.pose.translation.x() = 5e-324;  // smallest subnormal
    layout.items.push_back(it);
  }
  layout.unplaced = {{"a.off", 3}, {"c.obj", 0}};
  layout.stats = {0.45, 1.0 / 3.0, 0.15, 12.3, 18446744073709551615ull};
  const std::string path = dir.file("layout.json");
  REQUIRE(write_layout(path, layout).ok());
  auto back = read_layout(path);
  REQUIRE(back.ok());
  CHECK(back->container_mesh == layout.container_mesh);
  REQUIRE(back->items.size() == layout.items.size());
  for (std::size_t i = 0; i < layout.items.size(); ++i) {
    CHECK(back->items[i].id == layout.items[i].id);
    CHECK(back->items[i].mesh == layout.items[i].mesh);
    for (int k = 0; k < 9; ++k)
      CHECK(same_bits(back->items[i].pose.rotation(k / 3, k % 3), layout.items[i].pose.rotation(k / 3, k % 3)));
    for (int k = 0; k < 3; ++k) CHECK(same_bits(back->items[i].pose.translation[k], layout.items[i].pose.translation[k]));
  }
  REQUIRE(back->unplaced.size() == 2);
  CHECK(back->unplaced[0].mesh == "a.off");
  CHECK(back->unplaced[0].count == 3);
  CHECK(same_bits(back->stats.container_volume, 1.0 / 3.0));
  CHECK(back->stats.seed == 18446744073709551615ull);
  // Atomic write leaves no temporary behind.
  int files = 0;
  for (auto& e : fs::directory_iterator(dir.path)) files += e.is_regular_file();
  CHECK(files == 1);
  // Rotation rows are rows: R(0,1) is the second number of the first row.
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("\"format\": \"ipack.layout/1\"") != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  const geometry::Mat3& r = layout.items[0].pose.rotation;
  REQUIRE(r(0, 1) != r(1, 0));
  CHECK(same_bits(j["items"][0]["rotation"][0][1].get<double>(), r(0, 1)));
  CHECK(same_bits(j["items"][0]["rotation"][1][0].get<double>(), r(1, 0)));
}

TEST_CASE("layout reader: rows of the rotation and optional sections", "[layout_io]") {
  TempDir dir;
  const std::string path = dir.file("l.json");
  write_text(path, layout_with_item(
                       R"({"id": 4, "mesh": "m.off", "rotation": [[0,-1,0],[1,0,0],[0,0,1]], "translation": [1, 2, 3]})"));
  auto l = read_layout(path);
  REQUIRE(l.ok());
  CHECK(l->items[0].pose.rotation(0, 1) == -1.0);
  CHECK(l->items[0].pose.rotation(1, 0) == 1.0);
  CHECK(l->items[0].pose.apply(geometry::Vec3(1, 0, 0)).isApprox(geometry::Vec3(1, 3, 3)));
  CHECK(l->unplaced.empty());
}

TEST_CASE("layout reader: malformed files are errors naming file and field", "[layout_io]") {
  TempDir dir;
  const std::string path = dir.file("bad.json");
  struct Case {
    std::string text;
    ErrorKind kind;
    std::string field;
  };
  const std::vector<Case> cases = {
      {R"({"format": "ipack.layout/2", "container": {"mesh": "b.off"}, "items": []})", ErrorKind::kUnsupportedFormat,
       "format"},
      {R"({"container": {"mesh": "b.off"}, "items": []})", ErrorKind::kParse, "format"},
      {R"({"format": "ipack.layout/1", "items": []})", ErrorKind::kParse, "container"},
      {R"({"format": "ipack.layout/1", "container": {}, "items": []})", ErrorKind::kParse, "container.mesh"},
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off"}})", ErrorKind::kParse, "items"},
      {layout_with_item(R"({"id": 0, "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].mesh"},
      {layout_with_item(R"({"id": 0, "mesh": "m.off", "translation": [0,0,0]})"), ErrorKind::kParse,
       "items[0].rotation"},
      {layout_with_item(R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]]})"), ErrorKind::kParse,
       "items[0].translation"},
      {layout_with_item(R"({"mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].id"},
      {layout_with_item(R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].rotation"},
      {layout_with_item(R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].rotation[1]"},
      {layout_with_item(
           R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,"x"],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].rotation[1][2]"},
      {layout_with_item(R"({"id": 0, "mesh": "m.off", "rotation": [1,0,0,0,1,0,0,0,1], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].rotation"},
      {layout_with_item(
           R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,1e999,0]})"),
       ErrorKind::kNonFinite, "1e999"},
      {layout_with_item(
           R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,NaN,0]})"),
       ErrorKind::kParse, "JSON"},
      {layout_with_item(std::string(kItem) + ", " + kItem).substr(0, 120), ErrorKind::kParse, "JSON"},
      {"[1, 2]", ErrorKind::kParse, "(root)"},
      // Misspelt keys are named, at every level, rather than ignored or reported as a missing key.
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off"}, "items": [], "stat": {}})", ErrorKind::kParse,
       "field stat is not a known key"},
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off", "colour": 1}, "items": []})", ErrorKind::kParse,
       "container.colour"},
      {layout_with_item(R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translaton": [0,0,0]})"),
       ErrorKind::kParse, "items[0].translaton is not a known key"},
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off"}, "items": [], "unplaced": [{"mesh": "a", "cnt": 1}]})",
       ErrorKind::kParse, "unplaced[0].cnt"},
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off"}, "items": [], "stats": {"seeed": 1}})",
       ErrorKind::kParse, "stats.seeed"},
      // Integers out of range are refused, not wrapped (2^64 - 1 once read as id -1).
      {layout_with_item(
           R"({"id": 18446744073709551615, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].id is out of range"},
      {layout_with_item(
           R"({"id": 1.5, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].id is not an integer"},
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off"}, "items": [], "unplaced": [{"mesh": "a", "count": -2}]})",
       ErrorKind::kParse, "unplaced[0].count is out of range"},
      {R"({"format": "ipack.layout/1", "container": {"mesh": "b.off"}, "items": [], "stats": {"seconds": -1}})",
       ErrorKind::kParse, "stats.seconds is negative"},
      {layout_with_item(R"({"id": 0, "mesh": 3, "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,0,0]})"),
       ErrorKind::kParse, "items[0].mesh is not a string"},
      {layout_with_item(
           R"({"id": 0, "mesh": "m.off", "rotation": [[1,0,0],[0,1,0],[0,0,1]], "translation": [0,"1",0]})"),
       ErrorKind::kParse, "items[0].translation[1] is not a number"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    write_text(path, c.text);
    auto l = read_layout(path);
    REQUIRE_FALSE(l.ok());
    CHECK(l.error().kind == c.kind);
    CHECK(l.error().message.find(path) != std::string::npos);
    CHECK(l.error().message.find(c.field) != std::string::npos);
  }
  auto missing = read_layout(dir.file("nope.json"));
  REQUIRE_FALSE(missing.ok());
  CHECK(missing.error().kind == ErrorKind::kIo);
  CHECK(missing.error().message.find("nope.json") != std::string::npos);
}

TEST_CASE("layout writer refuses non-finite values, atomic write reports unwritable paths", "[layout_io]") {
  TempDir dir;
  Layout layout;
  layout.container_mesh = "b.off";
  layout.items.push_back({});
  layout.items[0].pose.translation.y() = std::nan("");
  auto w = write_layout(dir.file("x.json"), layout);
  REQUIRE_FALSE(w.ok());
  CHECK(w.error().kind == ErrorKind::kNonFinite);
  CHECK_FALSE(fs::exists(dir.file("x.json")));
  auto bad = write_file_atomically(dir.file("no/such/dir/x.json"), "x");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().kind == ErrorKind::kIo);
}

TEST_CASE("mesh paths resolve against the layout's directory", "[layout_io]") {
  CHECK(resolve_relative("out/run/layout.json", "meshes/a.off") == "out/run/meshes/a.off");
  CHECK(resolve_relative("out/run/layout.json", "../b.off") == "out/b.off");
  CHECK(resolve_relative("layout.json", "a.off") == "a.off");
  CHECK(resolve_relative("out/layout.json", "/abs/a.off") == "/abs/a.off");
}

TEST_CASE("layout reader: a named pipe or a directory is refused at once, naming the file", "[layout_io]") {
  TempDir dir;
  const std::string fifo = dir.file("pipe.json");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  auto piped = read_layout(fifo);  // an ifstream would block here until a writer opened the pipe
  REQUIRE_FALSE(piped.ok());
  CHECK(piped.error().kind == ErrorKind::kIo);
  CHECK(piped.error().message.find(fifo) == 0);
  CHECK(piped.error().message.find("named pipe") != std::string::npos);
  auto directory = read_layout(dir.path.string());
  REQUIRE_FALSE(directory.ok());
  CHECK(directory.error().message.find("directory") != std::string::npos);
}
