#include "engine/layout_io.h"
#include "geometry/mesh_io.h"
#include "geometry/shapes.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using ipack::geometry::Mat3;
using ipack::geometry::Vec3;
using ipack::test::read_text;

namespace {

// Box [0,3]x[0,1]x[0,1] with cubes of 0.6 in the first and last cell, the
// first one turned about z by 0.3 rad: the middle cell is an obvious hole.
struct FillScene {
  ipack::test::TempDir tmp{"fill_cli"};
  fs::path layout_path;
  ipack::engine::Layout layout;

  FillScene() {
    const fs::path& dir = tmp.path;
    REQUIRE(ipack::geometry::write_mesh((dir / "box.off").string(), ipack::geometry::make_box(Vec3(0, 0, 0), Vec3(3, 1, 1))).ok());
    REQUIRE(ipack::geometry::write_mesh((dir / "cube.off").string(), ipack::geometry::make_cube(0.6)).ok());
    REQUIRE(ipack::geometry::write_mesh((dir / "small.off").string(), ipack::geometry::make_cube(0.25)).ok());
    layout.container_mesh = "box.off";
    const double a = 0.3;
    Mat3 r;
    r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    layout.items.push_back({7, "cube.off", {r, Vec3(0.1 + 0.4, 0.5 + 1e-9, 0.5)}});
    layout.items.push_back({9, "cube.off", {Mat3::Identity(), Vec3(2.5, 0.5, 1.0 / 3.0 + 0.2)}});
    layout_path = dir / "in" / "layout.json";
    fs::create_directories(layout_path.parent_path());
    layout.container_mesh = "../box.off";
    for (auto& item : layout.items) item.mesh = "../cube.off";
    REQUIRE(ipack::engine::write_layout(layout_path.string(), layout).ok());
  }
  fs::path dir() const { return tmp.path; }
};

}  // namespace

TEST_CASE("ipack fill: the layout's items come back bit for bit, newcomers go into the hole, certified", "[fill_cli]") {
  FillScene scene;
  const fs::path out = scene.dir() / "out";
  const auto run = ipack::test::run_ipack("fill " + scene.layout_path.string() + " --object " +
                                          (scene.dir() / "small.off").string() + ":6 -o " + out.string() + " --seed 2");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  for (const char* name : {"layout.json", "packed.ply", "packed.3mf", "report.json"}) CHECK(fs::exists(out / name));

  auto written = ipack::engine::read_layout((out / "layout.json").string());
  REQUIRE(written.ok());
  const ipack::engine::Layout& filled = written.value();
  REQUIRE(filled.items.size() > scene.layout.items.size());
  for (std::size_t i = 0; i < scene.layout.items.size(); ++i) {
    const auto& before = scene.layout.items[i];
    const auto& after = filled.items[i];
    CHECK(after.id == before.id);
    CHECK(after.pose.rotation == before.pose.rotation);        // every double equal
    CHECK(after.pose.translation == before.pose.translation);
    CHECK(fs::equivalent(out / after.mesh, scene.dir() / "cube.off"));
  }
  for (std::size_t i = scene.layout.items.size(); i < filled.items.size(); ++i) {
    const Vec3& t = filled.items[i].pose.translation;
    CHECK(t.x() > 0.0);
    CHECK(t.x() < 3.0);
  }

  const auto report = nlohmann::json::parse(read_text(out / "report.json"));
  CHECK(report["certified"] == true);
  CHECK(report["objects_inserted"].get<int>() >= 1);
  CHECK(report["objects_inserted"].get<int>() == int(filled.items.size() - scene.layout.items.size()));
  CHECK(report["holes_found"].get<int>() >= 1);
  CHECK(report["volume_added"].get<double>() == Approx(report["objects_inserted"].get<int>() * 0.25 * 0.25 * 0.25));
  CHECK(report["insertions"].size() == report["objects_inserted"].get<std::size_t>());
  CHECK(report.contains("seconds_per_insertion"));

  // An independent exact check of what was written.
  const auto validated = ipack::test::run_ipack("validate " + (out / "layout.json").string());
  INFO(validated.output);
  CHECK(validated.exit_code == 0);
}

TEST_CASE("ipack fill: a scene file names the layout and the objects", "[fill_cli]") {
  FillScene scene;
  const fs::path scene_file = scene.dir() / "fill.json";
  std::ofstream(scene_file) << R"({"layout": "in/layout.json", "objects": [{"mesh": "small.off", "count": 2}], "seed": 3})";
  const fs::path out = scene.dir() / "out_scene";
  const auto run = ipack::test::run_ipack("fill " + scene_file.string() + " -o " + out.string() + " -q");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(read_text(out / "report.json"));
  CHECK(report["objects_inserted"] == 2);
  CHECK(report["seed"] == 3);
  // pack refuses a fill scene instead of misreading it
  const auto pack = ipack::test::run_ipack("pack " + scene_file.string() + " -o " + (scene.dir() / "p").string());
  CHECK(pack.exit_code == 2);
  CHECK(pack.output.find("ipack fill") != std::string::npos);
}

TEST_CASE("ipack fill: an overlapping layout is refused with its violations, exit 1, nothing written", "[fill_cli]") {
  FillScene scene;
  scene.layout.items[1].pose.translation = Vec3(0.9, 0.5, 0.5);  // into item 0
  REQUIRE(ipack::engine::write_layout(scene.layout_path.string(), scene.layout).ok());
  const fs::path out = scene.dir() / "out_bad";
  const auto run = ipack::test::run_ipack("fill " + scene.layout_path.string() + " --object " +
                                          (scene.dir() / "small.off").string() + " -o " + out.string());
  INFO(run.output);
  CHECK(run.exit_code == 1);
  CHECK(run.output.find("surface-intersection") != std::string::npos);
  CHECK(run.output.find("nothing written") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("ipack fill: a missing mesh exits 2 naming it", "[fill_cli]") {
  FillScene scene;
  const fs::path out = scene.dir() / "out_missing";
  const auto missing_object = ipack::test::run_ipack("fill " + scene.layout_path.string() + " --object " +
                                                     (scene.dir() / "nowhere.off").string() + " -o " + out.string());
  CHECK(missing_object.exit_code == 2);
  CHECK(missing_object.output.find("nowhere.off") != std::string::npos);

  scene.layout.items[0].mesh = "../gone.off";
  REQUIRE(ipack::engine::write_layout(scene.layout_path.string(), scene.layout).ok());
  const auto missing_item_mesh = ipack::test::run_ipack("fill " + scene.layout_path.string() + " --object " +
                                                        (scene.dir() / "small.off").string() + " -o " + out.string());
  CHECK(missing_item_mesh.exit_code == 2);
  CHECK(missing_item_mesh.output.find("gone.off") != std::string::npos);
  CHECK_FALSE(fs::exists(out / "layout.json"));

  const auto missing_layout = ipack::test::run_ipack("fill " + (scene.dir() / "no_layout.json").string() +
                                                     " --object small.off -o " + out.string());
  CHECK(missing_layout.exit_code == 2);
  CHECK(missing_layout.output.find("no_layout.json") != std::string::npos);
}

TEST_CASE("ipack fill --work-limit: the insertions stop at the budget, reported", "[fill_cli]") {
  FillScene scene;
  const fs::path out = scene.dir() / "out_work";
  // One exact check is one unit: the first newcomer's first turn fits, then the budget is spent.
  const auto run = ipack::test::run_ipack("fill " + scene.layout_path.string() + " --object " +
                                          (scene.dir() / "small.off").string() + ":6 -o " + out.string() +
                                          " --work-limit 1 -q");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(read_text(out / "report.json"));
  CHECK(report["work_limit"] == 1);
  CHECK(report["stopped"] == "work-limit");
  CHECK(report["objects_inserted"] == 1);
  CHECK(report["work_units"].get<long long>() >= 1);
}

TEST_CASE("ipack fill: a scene file's \"work_limit\" is the budget, a --work-limit flag wins", "[fill_cli]") {
  FillScene scene;
  const fs::path scene_file = scene.dir() / "fill_work.json";
  std::ofstream(scene_file) << R"({"layout": "in/layout.json", "objects": [{"mesh": "small.off", "count": 6}], "work_limit": 1})";
  // As --work-limit 1 above: the first newcomer's first turn fits, then the budget is spent.
  const fs::path out = scene.dir() / "out_scene_work";
  const auto run = ipack::test::run_ipack("fill " + scene_file.string() + " -o " + out.string() + " -q");
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const auto report = nlohmann::json::parse(read_text(out / "report.json"));
  CHECK(report["work_limit"] == 1);
  CHECK(report["stopped"] == "work-limit");
  CHECK(report["objects_inserted"] == 1);
  const fs::path flagged = scene.dir() / "out_scene_flag";
  const auto wins = ipack::test::run_ipack("fill " + scene_file.string() + " -o " + flagged.string() + " --work-limit 0 -q");
  INFO(wins.output);
  REQUIRE(wins.exit_code == 0);
  const auto unlimited = nlohmann::json::parse(read_text(flagged / "report.json"));
  CHECK(unlimited["work_limit"] == 0);
  CHECK(unlimited["stopped"].is_null());
  CHECK(unlimited["objects_inserted"].get<int>() > 1);
  // Whole units only, named in the message.
  const fs::path bad_file = scene.dir() / "fill_bad.json";
  std::ofstream(bad_file) << R"({"layout": "in/layout.json", "objects": [{"mesh": "small.off"}], "work_limit": 2.5})";
  const auto bad = ipack::test::run_ipack("fill " + bad_file.string() + " -o " + (scene.dir() / "out_bad").string());
  CHECK(bad.exit_code == 2);
  CHECK(bad.output.find("\"work_limit\"") != std::string::npos);
}

namespace {

// Box [0,4]x[0,1]x[0,1], a row of cubes of 0.8 (ids 10..13) leaving a slab
// 0.34 wide in the middle: a sphere of radius 0.2 fits only if the two
// middle cubes (ids 11, 12) move apart.
struct RowScene {
  ipack::test::TempDir tmp{"fill_near_cli"};
  fs::path layout_path;
  ipack::engine::Layout layout;

  RowScene() {
    const fs::path& dir = tmp.path;
    REQUIRE(ipack::geometry::write_mesh((dir / "box.off").string(), ipack::geometry::make_box(Vec3(0, 0, 0), Vec3(4, 1, 1))).ok());
    REQUIRE(ipack::geometry::write_mesh((dir / "cube.off").string(), ipack::geometry::make_cube(0.8)).ok());
    REQUIRE(ipack::geometry::write_mesh((dir / "ball.off").string(), ipack::geometry::make_sphere(0.2)).ok());
    layout.container_mesh = "box.off";
    const double xs[] = {0.5, 1.43, 2.57, 3.5};
    for (int i = 0; i < 4; ++i) layout.items.push_back({10 + i, "cube.off", {Mat3::Identity(), Vec3(xs[i], 0.5, 0.5 + 1e-9 * i)}});
    layout_path = dir / "layout.json";
    REQUIRE(ipack::engine::write_layout(layout_path.string(), layout).ok());
  }
  ipack::test::CliRun fill(const std::string& move, const std::string& out) const {
    return ipack::test::run_ipack("fill " + layout_path.string() + " --object " + (tmp.path / "ball.off").string() +
                                  " -o " + (tmp.path / out).string() + " --move " + move + " --threads 1 -q");
  }
};

}  // namespace

TEST_CASE("ipack fill --move near: the middle cubes move apart for a sphere, the end ones stay bit for bit", "[fill_cli]") {
  RowScene scene;
  const auto none = scene.fill("none", "none");
  INFO(none.output);
  REQUIRE(none.exit_code == 0);
  CHECK(nlohmann::json::parse(read_text(scene.tmp.path / "none" / "report.json"))["objects_inserted"] == 0);

  const auto near = scene.fill("near", "near");
  INFO(near.output);
  REQUIRE(near.exit_code == 0);
  const auto report = nlohmann::json::parse(read_text(scene.tmp.path / "near" / "report.json"));
  CHECK(report["certified"] == true);
  CHECK(report["move"] == "near");
  CHECK(report["objects_inserted"] == 1);
  CHECK(report["inserted_by_moving_items"] == 1);
  CHECK(report["items_moved"] == 2);
  CHECK(report["moved_item_ids"] == nlohmann::json::array({11, 12}));
  auto written = ipack::engine::read_layout((scene.tmp.path / "near" / "layout.json").string());
  REQUIRE(written.ok());
  REQUIRE(written.value().items.size() == 5);
  for (int i : {0, 3}) {
    CHECK(written.value().items[i].pose.rotation == scene.layout.items[i].pose.rotation);
    CHECK(written.value().items[i].pose.translation == scene.layout.items[i].pose.translation);
  }
  for (int i : {1, 2}) CHECK(written.value().items[i].id == scene.layout.items[i].id);
  CHECK(written.value().items[1].pose.translation.x() < 1.43);
  CHECK(written.value().items[2].pose.translation.x() > 2.57);
  const auto validated = ipack::test::run_ipack("validate " + (scene.tmp.path / "near" / "layout.json").string());
  INFO(validated.output);
  CHECK(validated.exit_code == 0);
}
