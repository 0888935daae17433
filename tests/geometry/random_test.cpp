#include "geometry/random.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

using namespace ipack::geometry;

// The first values for seed 1 are pinned: a layout depends on every draw, so
// a change here (another distribution, another order of draws) changes every
// layout for a given seed. The engine's first output is the standard's.
TEST_CASE("the distributions give pinned values for a seed", "[random]") {
  Rng raw(1);
  CHECK(raw() == 2469588189546311528ull);

  Rng rng(1);
  CHECK(uniform01(rng) == 0x1.122deafddb434p-3);
  CHECK(uniform01(rng) == 0x1.175c928118c7cp-3);
  CHECK(uniform01(rng) == 0x1.ce0b479deb99p-2);

  rng.seed(1);
  CHECK(uniform(rng, -2.0, 3.0) == -0x1.54a34d2156f6p+0);
  CHECK(uniform(rng, -2.0, 3.0) == -0x1.5166246f50832p+0);
  CHECK(uniform(rng, -2.0, 3.0) == 0x1.0638661599fdp-2);

  rng.seed(1);
  std::vector<std::uint64_t> index;
  for (int k = 0; k < 6; ++k) index.push_back(uniform_index(rng, 10));
  CHECK(index == std::vector<std::uint64_t>{1, 1, 4, 0, 3, 9});

  rng.seed(1);
  std::vector<int> order(10);
  std::iota(order.begin(), order.end(), 0);
  shuffle(order.begin(), order.end(), rng);
  CHECK(order == std::vector<int>{5, 7, 6, 8, 4, 2, 0, 3, 9, 1});

  // The normal goes through the platform's std::log: pinned to a few ulps.
  rng.seed(1);
  const double normal[] = {-0x1.42c3b2b722171p-5, -0x1.fdd85e535a47ap-3, -0x1.bfaac17196978p-5, 0x1.003e6b2410a3cp+0};
  for (double expected : normal) CHECK(standard_normal(rng) == Approx(expected).epsilon(1e-14));
}

TEST_CASE("uniform01 is in [0, 1) and uses the top 53 bits", "[random]") {
  Rng a(7), b(7);
  for (int k = 0; k < 1000; ++k) {
    const double u = uniform01(a);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    CHECK(u == static_cast<double>(b() >> 11) / 9007199254740992.0);
  }
}

TEST_CASE("uniform_index covers [0, n) evenly", "[random]") {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  const int draws = 70000;
  for (int k = 0; k < draws; ++k) {
    const std::uint64_t i = uniform_index(rng, 7);
    REQUIRE(i < 7);
    ++counts[i];
  }
  for (int c : counts) CHECK(std::abs(c - draws / 7) < 400);  // ~4 standard deviations
  CHECK(uniform_index(rng, 1) == 0);
  CHECK(uniform_index(rng, 0) == 0);
}

TEST_CASE("standard_normal has mean 0 and variance 1", "[random]") {
  Rng rng(11);
  double sum = 0.0, squares = 0.0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    const double x = standard_normal(rng);
    sum += x;
    squares += x * x;
  }
  CHECK(std::abs(sum / n) < 0.02);
  CHECK(std::abs(squares / n - 1.0) < 0.02);
}

TEST_CASE("shuffle permutes and reaches every position", "[random]") {
  Rng rng(5);
  std::vector<int> first_of(5, 0);
  for (int k = 0; k < 5000; ++k) {
    std::vector<int> v{0, 1, 2, 3, 4};
    shuffle(v.begin(), v.end(), rng);
    std::vector<int> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    REQUIRE(sorted == std::vector<int>{0, 1, 2, 3, 4});
    ++first_of[v[0]];
  }
  for (int c : first_of) CHECK(std::abs(c - 1000) < 150);
}
