#include "engine/combinatorial/assignment.h"
#include "geometry/random.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

using namespace ipack;
using namespace ipack::engine;

namespace {

constexpr double kForbidden = -std::numeric_limits<double>::infinity();

double total(const std::vector<std::vector<double>>& w, const std::vector<int>& a) {
  double sum = 0.0;
  for (std::size_t r = 0; r < a.size(); ++r) sum += w[r][a[r]];
  return sum;
}

// Every permutation: the ground truth for small n.
double brute_force_best(const std::vector<std::vector<double>>& w) {
  std::vector<int> p(w.size());
  std::iota(p.begin(), p.end(), 0);
  double best = kForbidden;
  do best = std::max(best, total(w, p));
  while (std::next_permutation(p.begin(), p.end()));
  return best;
}

}  // namespace

TEST_CASE("assignment: the best permutation of random weights, with forbidden pairs", "[assignment]") {
  geometry::Rng rng(GENERATE(1, 2, 3, 4, 5, 6, 7, 8));
  const int n = 2 + int(rng() % 6);
  std::vector<std::vector<double>> w(n, std::vector<double>(n));
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      w[r][c] = r != c && geometry::uniform(rng, 0.0, 1.0) < 0.3 ? kForbidden : geometry::uniform(rng, 0.0, 2.0);
  const std::vector<int> a = max_weight_assignment(w);
  REQUIRE(int(a.size()) == n);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) CHECK(sorted[i] == i);  // a permutation
  for (int r = 0; r < n; ++r) CHECK(std::isfinite(w[r][a[r]]));
  CHECK(total(w, a) == Approx(brute_force_best(w)).epsilon(1e-8));
}

TEST_CASE("assignment: the identity when nothing else is allowed, and a known swap", "[assignment]") {
  std::vector<std::vector<double>> w = {{0.2, kForbidden}, {kForbidden, 0.9}};
  CHECK(max_weight_assignment(w) == std::vector<int>{0, 1});
  w = {{0.2, 1.0}, {1.0, 0.3}};
  CHECK(max_weight_assignment(w) == std::vector<int>{1, 0});
  CHECK(max_weight_assignment({{1.0, 2.0}}).empty());  // not square
}
