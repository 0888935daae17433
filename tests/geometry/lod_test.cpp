#include "geometry/lod.h"
#include "support/fixtures.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using namespace ipack::geometry;
using ipack::test::unit_cube;

namespace {

// UV sphere, outward, closed: segments*(rings-1)+2 vertices.
Mesh uv_sphere(double r, int segments, int rings) {
  Mesh m;
  m.vertices.emplace_back(0, 0, r);
  for (int i = 1; i < rings; ++i) {
    const double th = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * M_PI * j / segments;
      m.vertices.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
    }
  }
  m.vertices.emplace_back(0, 0, -r);
  const int south = int(m.vertices.size()) - 1;
  auto at = [&](int ring, int j) { return 1 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.faces.push_back({0, at(1, j), at(1, j + 1)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  for (int j = 0; j < segments; ++j) m.faces.push_back({south, at(rings - 1, j + 1), at(rings - 1, j)});
  return m;
}

// Every directed edge appears once and its reverse once: closed and consistently oriented.
bool closed_oriented(const Mesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const Face& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      if (f[k] == f[(k + 1) % 3]) return false;
      if (++directed[{f[k], f[(k + 1) % 3]}] > 1) return false;
    }
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) return false;
  return true;
}

}  // namespace

TEST_CASE("lod_edge_ratio follows the paper's curve", "[lod]") {
  CHECK(lod_edge_ratio(0.1, 0.05, 0.5) == Approx(0.0526).margin(5e-4));
  CHECK(lod_edge_ratio(0.5, 0.05, 0.5) == Approx(0.0705).margin(5e-4));
  CHECK(lod_edge_ratio(0.9, 0.05, 0.5) == Approx(0.1562).margin(5e-4));
  CHECK(lod_edge_ratio(0.95, 0.05, 0.5) == Approx(0.2182).margin(5e-4));
  CHECK(lod_edge_ratio(1.0, 0.05, 0.5) == Approx(1.0).epsilon(1e-12));
  CHECK(lod_edge_ratio(0.3, 0.05, 0.5) < lod_edge_ratio(0.31, 0.05, 0.5));
}

TEST_CASE("LOD chain of a 2000-vertex sphere: coarser levels, closed, volume kept", "[lod]") {
  const Mesh sphere = uv_sphere(1.0, 64, 32);
  REQUIRE(sphere.vertices.size() == 1986);
  REQUIRE(closed_oriented(sphere));
  const double v0 = signed_volume(sphere);
  const std::vector<double> ratios = {0.75, 0.05, 0.25, 0.1, 0.5};
  auto r = build_lod_chain(sphere, ratios);
  REQUIRE(r.ok());
  const auto& chain = *r;
  REQUIRE(chain.size() == 6);
  CHECK(chain.back().edge_ratio == 1.0);
  CHECK(chain.back().mesh.vertices == sphere.vertices);
  const double wanted[] = {0.05, 0.1, 0.25, 0.5, 0.75};
  for (int i = 0; i < 5; ++i) {
    const Mesh& m = chain[i].mesh;
    INFO("level " << i << ": " << m.vertices.size() << " vertices");
    CHECK(int(m.vertices.size()) < int(chain[i + 1].mesh.vertices.size()));
    CHECK(chain[i].edge_ratio < chain[i + 1].edge_ratio);
    CHECK(chain[i].edge_ratio == Approx(wanted[i]).epsilon(0.05));
    CHECK(double(m.vertices.size()) == Approx(wanted[i] * sphere.vertices.size()).epsilon(0.05));
    CHECK(closed_oriented(m));
    CHECK(signed_volume(m) == Approx(v0).epsilon(0.03));
  }
  CHECK(choose_lod_level(chain, 0.0) == 0);
  CHECK(choose_lod_level(chain, 0.07) == 1);
  CHECK(choose_lod_level(chain, 0.6) == 4);
  CHECK(choose_lod_level(chain, 1.0) == 5);
  CHECK(choose_lod_level(chain, 2.0) == 5);
}

TEST_CASE("LOD chain of a 12-triangle cube is just the cube", "[lod]") {
  auto r = build_lod_chain(unit_cube(), {0.05, 0.2, 0.5});
  REQUIRE(r.ok());
  REQUIRE(r->size() == 1);
  CHECK(r->front().mesh.faces.size() == 12);
}

TEST_CASE("LOD and simplify reject bad input", "[lod]") {
  CHECK(build_lod_chain(unit_cube(), {0.0}).error().kind == ipack::ErrorKind::kInvalidArgument);
  CHECK(build_lod_chain(unit_cube(), {1.5}).error().kind == ipack::ErrorKind::kInvalidArgument);
  Mesh bad = unit_cube();
  bad.faces.push_back(bad.faces.front());  // a third face on three edges
  CHECK(!build_lod_chain(bad, {0.5}).ok());
  CHECK(simplify_mesh(unit_cube(), 3).error().kind == ipack::ErrorKind::kInvalidArgument);
  CHECK(!simplify_mesh(Mesh{}, 10).ok());
}

TEST_CASE("simplify_mesh reaches the vertex target exactly", "[lod]") {
  const Mesh sphere = uv_sphere(2.0, 40, 20);
  auto r = simplify_mesh(sphere, 300);
  REQUIRE(r.ok());
  CHECK(r->vertices.size() == 300);
  CHECK(closed_oriented(*r));
  CHECK(signed_volume(*r) == Approx(signed_volume(sphere)).epsilon(0.03));
  CHECK(simplify_mesh(sphere, 100000)->vertices.size() == sphere.vertices.size());
}
