// The shipped polyhedra scene (data/scenes/polyhedra, issue 11, the paper's
// Fig. 13 setting): what bench/make_polyhedra_scene.py promises about it.

#include "geometry/convex_hull.h"
#include "geometry/mesh.h"
#include "geometry/mesh_check.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace {

const std::string kDir = ipack::test::kScenes + "polyhedra/";

struct SceneObject {
  std::string mesh;  ///< path
  int count = 0;
};
struct Scene {
  std::string container;  ///< path
  std::vector<SceneObject> objects;
};

/// The scene file as `ipack pack` reads it (paths relative to the file).
Scene read_polyhedra_scene() {
  std::ifstream in(kDir + "polyhedra.json");
  REQUIRE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  Scene scene{kDir + j.at("container").get<std::string>(), {}};
  for (const nlohmann::json& o : j.at("objects"))
    scene.objects.push_back({kDir + o.at("mesh").get<std::string>(), o.at("count").get<int>()});
  return scene;
}

ipack::geometry::Mesh load_closed(const std::string& path, ipack::geometry::MeshReport& report) {
  auto mesh = ipack::geometry::load_checked_mesh(path, nullptr, &report);
  INFO(path << ": " << (mesh ? std::string("ok") : mesh.error().message));
  REQUIRE(mesh.ok());
  CHECK(report.closed);
  CHECK(report.manifold);
  CHECK(report.oriented);
  return *mesh;
}

}  // namespace

TEST_CASE("polyhedra scene: 5 convex types x 16, closed, one volume each", "[polyhedra_scene]") {
  const Scene scene = read_polyhedra_scene();
  REQUIRE(scene.objects.size() == 5);
  std::set<std::string> meshes;
  for (const SceneObject& object : scene.objects) {
    CHECK(object.count == 16);
    meshes.insert(object.mesh);
    ipack::geometry::MeshReport report;
    const ipack::geometry::Mesh mesh = load_closed(object.mesh, report);
    INFO(object.mesh);
    // Convex: the solid fills its own convex hull (a concave one leaves room).
    CHECK(report.volume / ipack::geometry::convex_hull_volume(mesh) == Approx(1.0).epsilon(1e-9));
    CHECK(report.volume == Approx(1.0).epsilon(1e-9));  // one size class: unit volume
  }
  CHECK(meshes.size() == 5);
}

TEST_CASE("polyhedra scene: the 80 candidates are exactly 53.9 % of the container", "[polyhedra_scene]") {
  const Scene scene = read_polyhedra_scene();
  double candidates = 0;
  for (const SceneObject& object : scene.objects) {
    ipack::geometry::MeshReport report;
    load_closed(object.mesh, report);
    candidates += object.count * report.volume;
  }
  ipack::geometry::MeshReport container;
  load_closed(scene.container, container);
  CHECK(candidates / container.volume == Approx(0.539).epsilon(1e-9));
}
