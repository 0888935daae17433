#include "engine/combinatorial/assignment.h"

#include <lemon/list_graph.h>
#include <lemon/network_simplex.h>

#include <algorithm>
#include <cmath>

namespace ipack::engine {
namespace {

// Integer resolution of the weights: LEMON's network simplex is exact on
// integers, and 1e9 steps of the largest weight keep totals of thousands of
// pairs far from overflow.
constexpr double kSteps = 1e9;

bool allowed(double w) { return std::isfinite(w); }

}  // namespace

std::vector<int> max_weight_assignment(const std::vector<std::vector<double>>& weight) {
  const int n = static_cast<int>(weight.size());
  for (const auto& row : weight)
    if (static_cast<int>(row.size()) != n) return {};
  if (n == 0) return {};
  double largest = 0.0;
  for (const auto& row : weight)
    for (double w : row)
      if (allowed(w)) largest = std::max(largest, std::abs(w));
  const double unit = largest > 0.0 ? kSteps / largest : 1.0;

  // Rows are sources of one unit, columns sinks of one; an arc per allowed
  // pair costs minus its weight, so the min-cost flow is the max-weight assignment.
  using Graph = lemon::ListDigraph;
  Graph g;
  std::vector<Graph::Node> rows(n), cols(n);
  for (int i = 0; i < n; ++i) rows[i] = g.addNode();
  for (int i = 0; i < n; ++i) cols[i] = g.addNode();
  Graph::ArcMap<long long> cost(g), capacity(g);
  Graph::NodeMap<long long> supply(g);
  std::vector<std::pair<Graph::Arc, std::pair<int, int>>> arcs;
  for (int r = 0; r < n; ++r) {
    supply[rows[r]] = 1;
    supply[cols[r]] = -1;
    for (int c = 0; c < n; ++c) {
      if (!allowed(weight[r][c]) && r != c) continue;
      const double w = allowed(weight[r][c]) ? weight[r][c] : 0.0;
      const Graph::Arc arc = g.addArc(rows[r], cols[c]);
      cost[arc] = -std::llround(w * unit);
      capacity[arc] = 1;
      arcs.push_back({arc, {r, c}});
    }
  }
  lemon::NetworkSimplex<Graph, long long, long long> simplex(g);
  simplex.costMap(cost).upperMap(capacity).supplyMap(supply);
  std::vector<int> assignment(n);
  for (int r = 0; r < n; ++r) assignment[r] = r;
  if (simplex.run() != decltype(simplex)::OPTIMAL) return assignment;  // cannot happen: the identity is feasible
  for (const auto& [arc, rc] : arcs)
    if (simplex.flow(arc) > 0) assignment[rc.first] = rc.second;
  return assignment;
}

}  // namespace ipack::engine
