#include "engine/combinatorial/widening_rounds.h"

#include <algorithm>

namespace ipack::engine {
namespace {

// Rounds and the factor by which each asks more (session 11, insertion by
// relaxation): on the mixed torus (work 15,000, seed 1) 54 of 94 attempts
// settled with a crossing, against 21 kept; with the rounds 29 kept, 23 of
// them rescued. 6 rounds instead of 3 gained on the polyhedra (session 12:
// median 72 -> 76 of 80). Session 16, late in a mixed scene an attempt's
// first exact test finds 7-27 pairs crossing (sharp parts crossing between
// samples 10 margins apart) and three rounds left 1-3 of them (300 s,
// seed 1: 5 of 52 box attempts, 6 of 55 torus ones refused so; with six
// rounds none in six runs of 300 s). Six rounds, paired at a work
// limit (seeds 1-3, --threads 1; torus 12,000, box 10,000): torus median
// 28.02 -> 29.01 %, box 30.62 -> 31.27 % (BENCHMARKS.md "Session 16").
constexpr int kWidenRounds = 6;
constexpr double kWidenFactor = 2.5;

// `widened` with every pair of `crossing` asking kWidenFactor times more.
void widen(std::vector<WidenedPair>& widened, const std::vector<std::pair<int, int>>& crossing) {
  for (const auto& [a, b] : crossing) {
    auto it = std::find_if(widened.begin(), widened.end(),
                           [&](const WidenedPair& w) { return w.a == a && w.b == b; });
    if (it == widened.end()) widened.push_back({a, b, kWidenFactor});
    else it->factor *= kWidenFactor;
  }
}

}  // namespace

WideningOutcome relax_with_widening(const OverlapRelaxation& relaxation, const State& start,
                                    const std::vector<char>& movable, int max_evaluations, Observer& observer,
                                    double margin, const std::function<ExactFindings(const State&)>& exact) {
  WideningOutcome out;
  std::vector<WidenedPair> widened;
  out.relaxed.state = start;
  for (;;) {
    out.relaxed = relaxation.relax(out.relaxed.state, movable, max_evaluations, &observer,
                                   OverlapRelaxation::kNoCeiling, margin, widened);
    out.evaluations += out.relaxed.evaluations;
    if (!out.relaxed.settled || observer.interrupted()) break;
    const ExactFindings found = exact(out.relaxed.state);
    out.crossing_per_round.push_back(static_cast<int>(found.crossing.size()));
    out.kept = found.clear();
    if (out.kept || found.beyond_reach || out.rounds == kWidenRounds) break;
    widen(widened, found.crossing);
    ++out.rounds;
  }
  out.widened_pairs = widened.size();
  return out;
}

}  // namespace ipack::engine
