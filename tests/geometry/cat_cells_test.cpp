#include "geometry/cat_cells.h"
#include "geometry/random.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <algorithm>
#include <map>

using namespace ipack::geometry;

namespace {

const std::array<Vec3, 4> kCorner = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};

Vec3 mid(const std::array<Vec3, 4>& c, int a, int b) { return 0.5 * (c[a] + c[b]); }
Vec3 cen(const std::array<Vec3, 4>& c, int a, int b, int d) { return (c[a] + c[b] + c[d]) / 3.0; }

std::vector<CatTriangle> owned(const std::vector<CatTriangle>& all, int owner, int other = -1) {
  std::vector<CatTriangle> out;
  for (const auto& t : all)
    if (t.owner == owner && (other < 0 || t.other == other)) out.push_back(t);
  return out;
}

// The distinct corner points of the triangles equal `expected` (as sets).
bool same_corner_set(const std::vector<CatTriangle>& tris, std::vector<Vec3> expected) {
  std::vector<Vec3> got;
  for (const auto& t : tris)
    for (const Vec3& p : t.corners)
      if (std::none_of(got.begin(), got.end(), [&](const Vec3& g) { return (g - p).norm() < 1e-12; })) got.push_back(p);
  if (got.size() != expected.size()) return false;
  for (const Vec3& e : expected)
    if (std::none_of(got.begin(), got.end(), [&](const Vec3& g) { return (g - e).norm() < 1e-12; })) return false;
  return true;
}

bool normal_is(const std::vector<CatTriangle>& tris, const Vec3& n) {
  return std::all_of(tris.begin(), tris.end(), [&](const CatTriangle& t) { return (t.normal - n.normalized()).norm() < 1e-12; });
}

}  // namespace

TEST_CASE("CAT 1+3: one triangle through the three edge midpoints", "[cat]") {
  const auto tris = cat_triangles_of_tet(kCorner, {1, 2, 2, 2});
  REQUIRE(tris.size() == 2);
  const auto a = owned(tris, 1, 2), b = owned(tris, 2, 1);
  REQUIRE(a.size() == 1);
  REQUIRE(b.size() == 1);
  CHECK(same_corner_set(a, {mid(kCorner, 0, 1), mid(kCorner, 0, 2), mid(kCorner, 0, 3)}));
  CHECK(normal_is(a, Vec3(-1, -1, -1)));  // toward the lone vertex at the origin
  CHECK(normal_is(b, Vec3(1, 1, 1)));
}

TEST_CASE("CAT 2+2: the midpoint quad, two triangles per owner", "[cat]") {
  const auto tris = cat_triangles_of_tet(kCorner, {3, 3, 0, 0});
  const auto a = owned(tris, 3, 0), b = owned(tris, 0, 3);
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 2);
  CHECK(tris.size() == 4);
  CHECK(same_corner_set(a, {mid(kCorner, 0, 2), mid(kCorner, 0, 3), mid(kCorner, 1, 3), mid(kCorner, 1, 2)}));
  CHECK(same_corner_set(b, {mid(kCorner, 0, 2), mid(kCorner, 0, 3), mid(kCorner, 1, 3), mid(kCorner, 1, 2)}));
  CHECK(normal_is(a, Vec3(0, -1, -1)));  // plane y + z = 1/2, label 3 owns the corners with y = z = 0
  CHECK(normal_is(b, Vec3(0, 1, 1)));
}

TEST_CASE("CAT 1+1+2: triangle A-B, quads A-C and B-C", "[cat]") {
  // A = corner 2, B = corner 0, C = corners 1 and 3 (labels deliberately not in corner order).
  const auto tris = cat_triangles_of_tet(kCorner, {5, 7, 2, 7});
  const int A = 2, B = 5, C = 7;
  CHECK(owned(tris, A).size() == 3);
  CHECK(owned(tris, B).size() == 3);
  CHECK(owned(tris, C).size() == 4);
  CHECK(tris.size() == 10);
  const auto ab = owned(tris, A, B), ac = owned(tris, A, C), bc = owned(tris, B, C);
  REQUIRE(ab.size() == 1);
  REQUIRE(ac.size() == 2);
  REQUIRE(bc.size() == 2);
  // corner indices: A=2, B=0, C={1,3}
  CHECK(same_corner_set(ab, {mid(kCorner, 2, 0), cen(kCorner, 2, 0, 1), cen(kCorner, 2, 0, 3)}));
  CHECK(same_corner_set(ac, {mid(kCorner, 2, 1), cen(kCorner, 2, 0, 1), cen(kCorner, 2, 0, 3), mid(kCorner, 2, 3)}));
  CHECK(same_corner_set(bc, {mid(kCorner, 0, 1), cen(kCorner, 2, 0, 1), cen(kCorner, 2, 0, 3), mid(kCorner, 0, 3)}));
  CHECK(same_corner_set(owned(tris, B, A), {mid(kCorner, 2, 0), cen(kCorner, 2, 0, 1), cen(kCorner, 2, 0, 3)}));
  // A-B lies on λ_A = λ_B, i.e. y = 1 − x − y − z: normal toward A (at y = 1).
  CHECK(normal_is(ab, Vec3(1, 2, 1)));
  CHECK(normal_is(owned(tris, B, A), -Vec3(1, 2, 1)));
}

TEST_CASE("CAT 1+1+1+1: six kite quads through the centroid", "[cat]") {
  const auto tris = cat_triangles_of_tet(kCorner, {4, 3, 2, 1});
  CHECK(tris.size() == 24);
  for (int l = 1; l <= 4; ++l) CHECK(owned(tris, l).size() == 6);
  const Vec3 g = 0.25 * (kCorner[0] + kCorner[1] + kCorner[2] + kCorner[3]);
  // labels 4 and 3 sit at corners 0 and 1
  const auto xy = owned(tris, 4, 3);
  REQUIRE(xy.size() == 2);
  CHECK(same_corner_set(xy, {mid(kCorner, 0, 1), cen(kCorner, 0, 1, 2), g, cen(kCorner, 0, 1, 3)}));
  CHECK(normal_is(xy, Vec3(-2, -1, -1)));  // plane λ0 = λ1: 1 − 2x − y − z = 0
  CHECK(normal_is(owned(tris, 3, 4), Vec3(2, 1, 1)));
}

TEST_CASE("CAT of a single-label tetrahedron is empty", "[cat]") {
  CHECK(cat_triangles_of_tet(kCorner, {2, 2, 2, 2}).empty());
}

TEST_CASE("CAT facets of random tets separate the labels and partition the tet", "[cat]") {
  Rng rng(7);
  auto u = [&] { return uniform(rng, -1.0, 1.0); };
  const std::vector<std::array<int, 4>> patterns = {{1, 2, 2, 2}, {1, 1, 2, 2}, {1, 2, 3, 3}, {1, 2, 3, 4}};
  int checked_points = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::array<Vec3, 4> c;
    for (auto& p : c) p = Vec3(u(), u(), u());
    const double vol = (c[1] - c[0]).dot((c[2] - c[0]).cross(c[3] - c[0])) / 6.0;
    if (std::abs(vol) < 1e-3) continue;
    std::array<int, 4> labels = patterns[trial % 4];
    ipack::geometry::shuffle(labels.begin(), labels.end(), rng);
    for (int& l : labels) l *= 10;  // labels need not be small or contiguous
    const auto tris = cat_triangles_of_tet(c, labels);
    for (const auto& t : tris) {
      for (int k = 0; k < 4; ++k) {
        const double d = (c[k] - t.corners[0]).dot(t.normal);
        if (labels[k] == t.owner) CHECK(d > 1e-9);
        else if (labels[k] == t.other) CHECK(d < -1e-9);
        else CHECK(std::abs(d) < 1e-9);  // third labels sit on the facet's plane
      }
      CHECK(std::abs(t.normal.norm() - 1.0) < 1e-12);
    }
    // Every point of the tet is claimed by exactly one label: the one whose
    // owned half-spaces all contain it (the cells close and do not overlap).
    auto w = [&] { return uniform01(rng); };
    for (int s = 0; s < 50; ++s) {
      double b[4], sum = 0;
      for (double& x : b) sum += (x = -std::log(w() + 1e-300));
      Vec3 x = Vec3::Zero();
      for (int k = 0; k < 4; ++k) x += b[k] / sum * c[k];
      std::map<int, bool> inside;
      double closest = 1e300;
      for (const auto& t : tris) {
        const double d = (x - t.corners[0]).dot(t.normal);
        closest = std::min(closest, std::abs(d));
        auto it = inside.emplace(t.owner, true).first;
        it->second = it->second && d >= 0;
      }
      if (closest < 1e-9) continue;
      int claims = 0;
      for (const auto& [l, in] : inside) claims += in;
      CHECK(claims == 1);
      ++checked_points;
    }
  }
  CHECK(checked_points > 10000);
}

TEST_CASE("CAT skips zero-area pieces of a flat tetrahedron", "[cat]") {
  const std::array<Vec3, 4> flat = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  CHECK(cat_triangles_of_tet(flat, {1, 2, 3, 4}).empty());  // no piece can be oriented
}

TEST_CASE("point constraints: per-point planes of the incident tets", "[cat]") {
  // Two tets sharing face (1,2,3): tet 0 is 1+3 (apex label 1), tet 1 mixes
  // labels 2 and 3 with the container; a third tet is all label 2.
  LabelledTets lt;
  lt.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1), Vec3(2, 0, 0),
               Vec3(2, 1, 0), Vec3(2, 0, 1), Vec3(3, 1, 1)};
  lt.labels = {1, 2, 2, 3, 0, 2, 2, 2, 2};
  lt.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}, {5, 6, 7, 8}};
  const PointConstraints pc = cat_point_constraints(lt);
  REQUIRE(pc.offsets.size() == lt.points.size() + 1);
  auto rows = [&](int v) { return pc.offsets[v + 1] - pc.offsets[v]; };
  CHECK(rows(0) == 2);  // tet 0 is 1+2+... labels {1,2,2,3}: case 1+1+2, A=1 gets A-B and A-C
  CHECK(rows(4) == 0);  // container
  for (int v = 5; v < 9; ++v) CHECK(rows(v) == 0);  // single-label tet
  // Point 1 (label 2) sees tet 0 (1+1+2 as the pair C: C-A, C-B) and tet 1
  // ({2,2,3,0}: 1+1+2 with C = label 2: C-A, C-B).
  CHECK(rows(1) == 4);
  CHECK(rows(3) == 4);  // label 3: singleton in both tets
  for (int v = 0; v < 9; ++v)
    for (int k = pc.offsets[v]; k < pc.offsets[v + 1]; ++k) {
      const HalfSpace& h = pc.planes[k];
      CHECK((lt.points[v] - h.q).dot(h.n) > 1e-9);
      CHECK(std::abs(h.n.norm() - 1.0) < 1e-12);
    }
  const PointConstraints again = cat_point_constraints(lt);
  REQUIRE(again.planes.size() == pc.planes.size());
  for (size_t k = 0; k < pc.planes.size(); ++k) CHECK(again.planes[k].n == pc.planes[k].n);
}

TEST_CASE("CDT cells list the tets touching each label", "[cat]") {
  LabelledTets lt;
  lt.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)};
  lt.labels = {0, 2, 2, 0, 0};
  lt.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}, {0, 3, 4, 4}};
  const auto cells = cdt_cells(lt);
  REQUIRE(cells.size() == 3);
  CHECK(cells[0] == std::vector<int>{0, 1, 2});
  CHECK(cells[1].empty());
  CHECK(cells[2] == std::vector<int>{0, 1});
}
