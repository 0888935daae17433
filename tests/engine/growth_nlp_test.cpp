#include "engine/continuous/growth_nlp.h"

#include <catch2/catch.hpp>

#include <cmath>

using ipack::engine::GrowthNlpProblem;
using ipack::engine::SampleConstraint;
using ipack::engine::solve_growth_nlp;
using ipack::geometry::Mat3;
using ipack::geometry::Vec3;

namespace {

// Every sample gets the six inward planes of the box [lo, hi].
void add_box_planes(GrowthNlpProblem& pr, const Vec3& lo, const Vec3& hi) {
  for (int i = 0; i < static_cast<int>(pr.samples.size()); ++i) {
    for (int a = 0; a < 3; ++a) {
      Vec3 n = Vec3::Zero();
      n[a] = 1.0;
      pr.constraints.push_back({i, lo, n});
      pr.constraints.push_back({i, hi, -n});
    }
  }
}

std::vector<Vec3> cube_corners(double half, const Mat3& r) {
  std::vector<Vec3> out;
  for (int k = 0; k < 8; ++k) out.push_back(r * Vec3(k & 1 ? half : -half, k & 2 ? half : -half, k & 4 ? half : -half));
  return out;
}

// A cube of half-size 0.5, turned 10° about z, at scale 1 in the box [-1, 1]^3.
GrowthNlpProblem turned_cube_in_box(const Vec3& position) {
  const double a = 10.0 * M_PI / 180.0;
  Mat3 rz;
  rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  GrowthNlpProblem pr;
  pr.samples = cube_corners(0.5, rz);
  pr.rotation = rz;
  pr.scale = 1.0;
  pr.position = position;
  pr.f_max = 10.0;
  pr.length_scale = 0.5;
  add_box_planes(pr, Vec3(-1, -1, -1), Vec3(1, 1, 1));
  return pr;
}

}  // namespace

TEST_CASE("growth NLP: cube corners in a box of six planes reach the analytic scale", "[growth_nlp]") {
  GrowthNlpProblem pr;
  pr.samples = cube_corners(1.0, Mat3::Identity());
  pr.scale = 0.5;
  pr.position = Vec3(0.2, -0.1, 0.3);
  pr.f_max = 10.0;
  pr.length_scale = 0.5 * std::sqrt(3.0);
  // Box 4 x 3 x 3: the largest cube has half-size 1.5, so f = 1.5 / 0.5 = 3, centred at (1, 0.5, 0.5).
  add_box_planes(pr, Vec3(-1, -1, -1), Vec3(3, 2, 2));
  REQUIRE(ipack::engine::min_growth_constraint(pr, 1.0, Vec3::Zero(), Vec3::Zero()) > 0.0);
  const auto res = solve_growth_nlp(pr);
  CHECK(res.solver_ok);
  CHECK(res.f == Approx(3.0).epsilon(1e-5));
  CHECK(res.f <= 3.0);
  CHECK(res.pose.scale == Approx(1.5).epsilon(1e-5));
  CHECK(res.pose.position.y() == Approx(0.5).margin(1e-4));
  CHECK(res.pose.position.z() == Approx(0.5).margin(1e-4));
  CHECK(ipack::engine::min_growth_constraint(pr, res.f, res.theta, res.t) >= 0.0);
}

TEST_CASE("growth NLP: the barrier caps f", "[growth_nlp]") {
  GrowthNlpProblem pr;
  pr.samples = cube_corners(1.0, Mat3::Identity());
  pr.scale = 0.5;
  pr.f_max = 1.6;
  pr.length_scale = 0.5;
  add_box_planes(pr, Vec3(-2, -2, -2), Vec3(2, 2, 2));
  const auto res = solve_growth_nlp(pr);
  CHECK(res.f == Approx(1.6).epsilon(1e-9));
  CHECK(res.f <= 1.6);
}

TEST_CASE("growth NLP: a rotated cube turns to align with the box", "[growth_nlp]") {
  const GrowthNlpProblem pr = turned_cube_in_box(Vec3::Zero());
  const auto res = solve_growth_nlp(pr);
  // Unrotated the best is 1 / (0.5 (cos a + sin a)) ≈ 1.70; aligned it is 2.
  CHECK(res.f == Approx(2.0).epsilon(1e-4));
  const Mat3 r = res.pose.rotation;
  // Axis-aligned: every column has one entry of magnitude ~1.
  for (int c = 0; c < 3; ++c) CHECK(r.col(c).cwiseAbs().maxCoeff() == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("growth NLP: an infeasible start gives the identity step", "[growth_nlp]") {
  GrowthNlpProblem pr;
  pr.samples = cube_corners(1.0, Mat3::Identity());
  pr.scale = 1.0;
  pr.f_max = 2.0;
  // The box is smaller than the cube: no step can satisfy the constraints.
  add_box_planes(pr, Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5));
  const auto res = solve_growth_nlp(pr);
  CHECK(res.f == 1.0);
  CHECK(res.step_fraction == 0.0);
  CHECK(res.pose.position == pr.position);
}

TEST_CASE("growth NLP: at its cap an object keeps its size but centres and turns (Algorithm 1)", "[growth_nlp]") {
  GrowthNlpProblem pr = turned_cube_in_box(Vec3(0.2, 0.0, 0.0));  // off centre
  pr.f_cap = 1.0;  // already at the barrier
  const auto res = solve_growth_nlp(pr);
  CHECK(res.f == 1.0);
  CHECK(res.pose.scale == 1.0);
  // The largest copy is axis-aligned and centred: the capped step still turns and moves there.
  for (int c = 0; c < 3; ++c) CHECK(res.pose.rotation.col(c).cwiseAbs().maxCoeff() == Approx(1.0).epsilon(1e-6));
  CHECK(res.pose.position.norm() < 1e-4);
  CHECK(ipack::engine::min_growth_constraint(pr, res.f, res.theta, res.t) >= 0.0);
}

TEST_CASE("growth NLP: with a drift the object keeps its size and moves along it to the wall", "[growth_nlp]") {
  GrowthNlpProblem pr;
  pr.samples = cube_corners(0.5, Mat3::Identity());
  pr.scale = 1.0;
  pr.position = Vec3(0.1, 0, 0.2);
  pr.f_max = 10.0;
  pr.f_cap = 1.0;
  pr.length_scale = 0.5;
  pr.drift = Vec3(0, 0, -1);
  add_box_planes(pr, Vec3(-1, -1, -1), Vec3(1, 1, 1));
  const auto res = solve_growth_nlp(pr);
  CHECK(res.pose.scale == 1.0);
  // At most one length scale (0.5) per step: from z = 0.2 toward the floor at z = -0.5.
  CHECK(res.pose.position.z() == Approx(0.2 - 0.5).margin(1e-6));
  CHECK(res.pose.position.x() == Approx(0.1).margin(1e-6));
  pr.position = res.pose.position;
  const auto again = solve_growth_nlp(pr);
  CHECK(again.pose.position.z() == Approx(-0.5).margin(1e-6));  // on the floor, not through it
}

TEST_CASE("growth NLP: the working set reaches the optimum of the whole constraint set", "[growth_nlp]") {
  // 600 samples of a unit sphere (Fibonacci points), off centre in the box
  // [-2, 2]^3 at scale 0.5: 3,600 constraints, most far from active at the
  // start. The largest sphere has radius 2: f = 4, centred at the origin.
  GrowthNlpProblem pr;
  const int k = 600;
  for (int i = 0; i < k; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / k, r = std::sqrt(1.0 - z * z), phi = i * M_PI * (3.0 - std::sqrt(5.0));
    pr.samples.push_back(Vec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  pr.scale = 0.5;
  pr.position = Vec3(0.9, -0.6, 0.4);
  pr.f_max = 100.0;
  pr.length_scale = 0.5;
  pr.max_evaluations = 400;
  add_box_planes(pr, Vec3(-2, -2, -2), Vec3(2, 2, 2));
  REQUIRE(pr.constraints.size() > 3000);
  GrowthNlpProblem full = pr;
  full.working_set = false;
  const auto a = solve_growth_nlp(pr);
  const auto b = solve_growth_nlp(full);
  REQUIRE(a.solver_ok);
  REQUIRE(b.solver_ok);
  // The sphere's samples are a polytope inscribed in it: f is a hair above 4.
  CHECK(a.f == Approx(4.0).epsilon(2e-3));
  CHECK(a.f == Approx(b.f).epsilon(1e-6));
  CHECK(a.pose.position.norm() < 5e-3);
  CHECK(ipack::engine::min_growth_constraint(pr, a.f, a.theta, a.t) >= 0.0);
}
