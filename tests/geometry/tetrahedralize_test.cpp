#include "geometry/tetrahedralize.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>

using namespace ipack::geometry;

namespace {

// Points exactly on a sphere (co-spherical: the slow case for Delaunay).
void add_sphere(std::vector<Vec3>& pts, std::vector<int>& labels, const Vec3& c, double r, int n, int label) {
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, rho = std::sqrt(1.0 - z * z);
    pts.push_back(c + r * Vec3(rho * std::cos(golden * i), rho * std::sin(golden * i), z));
    labels.push_back(label);
  }
}

// A grid on the surface of the box [0, 1]^3 (co-planar and co-spherical quartets).
void add_box_grid(std::vector<Vec3>& pts, std::vector<int>& labels, int m) {
  for (int i = 0; i <= m; ++i)
    for (int j = 0; j <= m; ++j)
      for (int k = 0; k <= m; ++k)
        if (i == 0 || j == 0 || k == 0 || i == m || j == m || k == m) {
          pts.emplace_back(double(i) / m, double(j) / m, double(k) / m);
          labels.push_back(0);
        }
}

double tet_volume(const LabelledTets& lt, const std::array<int, 4>& t) {
  const auto& p = lt.points;
  return (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]])) / 6.0;
}

// 25 spheres on a 5×5 layer plus a box: the scene size of PLATFORM.md.
void scene(std::vector<Vec3>& pts, std::vector<int>& labels, int per_sphere, int box_m) {
  add_box_grid(pts, labels, box_m);
  int label = 1;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) add_sphere(pts, labels, Vec3(0.1 + 0.2 * i, 0.1 + 0.2 * j, 0.5), 0.08, per_sphere, label++);
}

}  // namespace

TEST_CASE("tetrahedralize rejects bad input", "[tetrahedralize]") {
  using P = std::vector<Vec3>;
  auto r = tetrahedralize(P{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, {0, 0, 0});
  REQUIRE(!r.ok());
  CHECK(r.error().kind == ipack::ErrorKind::kInvalidArgument);

  r = tetrahedralize(P{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, NAN)}, {0, 0, 0, 0});
  REQUIRE(!r.ok());
  CHECK(r.error().message.find("not finite") != std::string::npos);

  r = tetrahedralize(P{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, {0, 0, 0});
  REQUIRE(!r.ok());

  P flat;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) flat.emplace_back(i, j, 3.0);
  r = tetrahedralize(flat, std::vector<int>(flat.size(), 1));
  REQUIRE(!r.ok());
  CHECK(r.error().kind == ipack::ErrorKind::kInvalidArgument);
  CHECK(r.error().message.find("coplanar") != std::string::npos);
}

TEST_CASE("tetrahedralize a cube with centre: fills the hull, keeps order and labels", "[tetrahedralize]") {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);
  std::vector<int> labels = {0, 0, 0, 0, 0, 0, 0, 0, 1};
  auto r = tetrahedralize(pts, labels);
  REQUIRE(r.ok());
  const LabelledTets& lt = *r;
  CHECK(lt.points == pts);
  CHECK(lt.labels == labels);
  REQUIRE(lt.tets.size() >= 12);
  double vol = 0.0;
  for (const auto& t : lt.tets) {
    vol += tet_volume(lt, t);
    CHECK(t[0] < t[1]);
    CHECK(t[0] < t[2]);
    CHECK(t[0] < t[3]);
  }
  CHECK(vol == Approx(1.0).epsilon(1e-6));
  CHECK(std::is_sorted(lt.tets.begin(), lt.tets.end()));
}

TEST_CASE("tetrahedralize: sequential and parallel give the same tets, jittered spheres", "[tetrahedralize]") {
  std::vector<Vec3> pts;
  std::vector<int> labels;
  scene(pts, labels, 120, 12);
  TetrahedralizeParams seq;
  seq.parallel = false;
  auto a = tetrahedralize(pts, labels, seq);
  auto b = tetrahedralize(pts, labels);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a->tets == b->tets);
  double vol = 0.0;
  for (const auto& t : a->tets) vol += tet_volume(*a, t);
  CHECK(vol == Approx(1.0).epsilon(1e-6));  // the box hull
  // Every point is used (no duplicates merged), and the CAT constraints of
  // every sphere point hold at the point itself.
  std::vector<int> used(pts.size(), 0);
  for (const auto& t : a->tets)
    for (int v : t) used[v] = 1;
  CHECK(std::count(used.begin(), used.end(), 0) == 0);
  const PointConstraints pc = cat_point_constraints(*a);
  for (size_t v = 0; v < pts.size(); ++v) {
    const int rows = pc.offsets[v + 1] - pc.offsets[v];
    if (labels[v] == 0) CHECK(rows == 0);
    else CHECK(rows > 0);  // a convex object's vertex always touches outside tets
    for (int k = pc.offsets[v]; k < pc.offsets[v + 1]; ++k) CHECK((pts[v] - pc.planes[k].q).dot(pc.planes[k].n) > 0);
  }
}

TEST_CASE("tetrahedralize timing: 55k points, sequential vs parallel, with and without jitter", "[.slow][tetrahedralize]") {
  std::vector<Vec3> pts;
  std::vector<int> labels;
  scene(pts, labels, 1650, 48);
  std::printf("points: %zu\n", pts.size());
  for (double jitter : {0.0, 1e-7})
    for (bool parallel : {false, true}) {
      TetrahedralizeParams p;
      p.jitter = jitter;
      p.parallel = parallel;
      const auto t0 = std::chrono::steady_clock::now();
      auto r = tetrahedralize(pts, labels, p);
      const auto t1 = std::chrono::steady_clock::now();
      REQUIRE(r.ok());
      const auto pc = cat_point_constraints(*r);
      const auto t2 = std::chrono::steady_clock::now();
      std::printf("jitter %g %s: %zu tets in %.3f s; constraints %zu planes in %.3f s\n", jitter,
                  parallel ? "parallel" : "sequential", r->tets.size(), std::chrono::duration<double>(t1 - t0).count(),
                  pc.planes.size(), std::chrono::duration<double>(t2 - t1).count());
    }
}
